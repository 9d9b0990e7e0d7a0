#pragma once

#include "daemon/ManeuverPath.hpp"
#include "model/VehicleParams.hpp"

namespace dockpilot::server {

/// Path tracking used by the daemon's control loop UNTIL the controllers of core/control (the
/// adaptive pure pursuit forward and the pure pursuit + LQ hitch stabiliser in reverse, chapter
/// 5) land; then this class is replaced by them. It is deliberately simple:
/// - forward: pure pursuit of the truck rear axle with a fixed look-ahead;
/// - reverse: a hitch-angle reference from the trailer's lateral and heading error (second-order
///   error dynamics in arc length), tracked by exact feedback linearisation of the hitch-angle
///   rate of model (3.1): gamma_dot = v (K (1 - H cos gamma / L1) - sin gamma / L1).
/// Commands are clamped to +-alpha_max; the plant limits the rate.
class InterimTracker {
 public:
  struct Params {
    double lookahead = 4.0;      ///< [m] forward pure-pursuit look-ahead
    double omega = 0.2;          ///< [1/m] natural "frequency" of the reverse lateral error in s
    double zeta = 0.9;           ///< damping of the reverse lateral error
    double k_gamma = 1.5;        ///< [1/m] hitch-angle tracking gain per metre travelled
    double gamma_ref_max = 0.5;  ///< [rad] largest hitch-angle reference
  };

  InterimTracker(const VehicleParams& vehicle, Params p) : vehicle_(vehicle), params_(p) {}
  explicit InterimTracker(const VehicleParams& vehicle) : InterimTracker(vehicle, Params{}) {}

  /// Steering command [rad] for the measured truck-axle state `truck` on `path`, given the
  /// projection of the guidance point.
  double steering(const ManeuverPath& path, const TruckAxleState& truck,
                  const ManeuverPath::Projection& proj) const;

 private:
  VehicleParams vehicle_;
  Params params_;
};

}  // namespace dockpilot::server
