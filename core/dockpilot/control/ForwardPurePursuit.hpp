#pragma once

#include "dockpilot/control/PathFollowingController.hpp"

namespace dockpilot {

/// Gains of the forward controller. Defaults: Table 5.2 (the test truck of Table 5.1).
struct ForwardPurePursuitParams {
  double k_s = 97.5;  ///< (5.4) gain of the area term S / L_d^2 [-]
  double k_v = 0.22;  ///< (5.5) look-ahead per speed [s]
  double k_e = 1.80;  ///< (5.5) look-ahead per lateral error [-]
  double L_l = 3.0;   ///< (5.5) lower look-ahead bound [m]
  double L_u = 10.0;  ///< (5.5) upper look-ahead bound [m]
  /// Bounds of the area factor (1 - k_s S / L_d^2) of (5.4). The thesis leaves it unbounded; a
  /// factor <= 0 would steer away from the goal point, so it is clamped [-].
  double area_factor_min = 0.2;
  double area_factor_max = 2.0;
  /// Hitch guard: forward driving cannot jackknife in steady state only while the commanded
  /// curvature is one the trailer can follow. The curvature is limited so that the hitch angle
  /// approaches +-guard_fraction * gamma_max no faster than guard_rate per metre (a barrier on
  /// gamma_dot / v). Not in the thesis; needed for its 45 deg bound at alpha_max = 0.68 rad.
  double guard_fraction = 0.85;  ///< [-]
  double guard_rate = 0.6;       ///< [1/m]
};

/// Forward adaptive pure pursuit on the truck rear axle, (5.2)-(5.5):
///   alpha = atan((1 - k_s S / L_d^2) L2 2 sin(theta_h) / L_d),
/// where theta_h is the angle of the goal point (at Euclidean distance L_d on the path, searched
/// forward from the projection) from the truck heading beta, and S is the Lombard area between
/// the reference path and the pure-pursuit arc from the projection to the goal point.
///
/// The thesis does not define the sign of S. Here S > 0 when the arc lies on the inner side of
/// the path's bend (the arc cuts the corner), so the factor < 1 straightens the arc; S < 0 when
/// it lies outside, so the factor > 1 tightens it. The side is weighted by the path curvature
/// sign, so a straight reference gives S = 0 and plain pure pursuit.
class ForwardPurePursuit final : public PathFollowingController {
 public:
  /// Throws std::invalid_argument for non-positive look-ahead bounds or L_u < L_l.
  ForwardPurePursuit(const VehicleParams& vehicle, const ForwardPurePursuitParams& params = {});

  Direction direction() const override { return Direction::Forward; }
  const ForwardPurePursuitParams& params() const { return params_; }

  /// Signed Lombard area [m^2] between the path from s_foot to the goal and the arc of curvature
  /// `kappa` from (x, y, heading) to the goal, with the sign convention above. Exposed for tests.
  double lombard_area(double x, double y, double heading, double kappa, double s_foot,
                      const PathSample& goal) const;

 protected:
  Point2 guidance_point(const TruckAxleState& s) const override { return {s.x, s.y}; }
  void compute(const ControlInput& in, const Point2& g, const PathProjection& proj,
               ControlOutput& out) override;

 private:
  ForwardPurePursuitParams params_;
};

}  // namespace dockpilot
