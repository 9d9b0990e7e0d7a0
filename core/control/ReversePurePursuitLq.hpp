#pragma once

#include <optional>

#include "control/HitchLinearization.hpp"
#include "control/PathFollowingController.hpp"

namespace dockpilot {

/// Gains of the reverse cascade. Defaults: Table 5.2 (test truck of Table 5.1); the look-ahead
/// is fixed at 10 m as in the thesis' reverse stability verification (section 5.4.2), which
/// Table 5.2 leaves open.
struct ReversePurePursuitLqParams {
  double k_L = 0.55;      ///< (5.15) Q per metre of look-ahead [1/m]
  double k_gamma = 1.12;  ///< (5.15) weight of |sin(gamma)| against |e_lat| [m]
  double k_p = 1.87;      ///< (5.15) Q per metre of lateral error [1/m]
  double Q_l = 1.0;       ///< (5.15) lower Q bound [-]
  double Q_u = 11.0;      ///< (5.15) upper Q bound [-]
  double k_v = 0.22;      ///< (5.5) look-ahead per speed [s]
  double k_e = 1.0;       ///< (5.5) look-ahead per lateral error [-]
  double L_l = 10.0;      ///< (5.5) lower look-ahead bound [m]
  double L_u = 10.0;      ///< (5.5) upper look-ahead bound [m]
  /// Constant Q instead of (5.15) (the robustness study of Fig. 5.12); unset = scheduled.
  std::optional<double> constant_q;
  /// The reference hitch angle is limited to gamma_ref_fraction * gamma_max, so the stabiliser
  /// never asks for a hitch angle at the jackknife bound [-]. Not in the thesis.
  double gamma_ref_fraction = 0.8;
  /// Feed-forward of the reference hitch-angle rate (an addition to the thesis): the inner loop
  /// steers alpha_e(gamma_ref) + (d gamma_ref / dt) / (v B) on top of the LQ feedback, which
  /// removes the lag of the hitch behind a changing reference (curvature changes, convergence).
  /// The rate is a first-order filtered finite difference with time constant ff_tau [s].
  double gamma_rate_feedforward = 0.0;  ///< [-] 0 = thesis cascade, 1 = full feed-forward
  double ff_tau = 0.2;                  ///< [s]
};

/// Reverse path following, cascade of section 5.2.2: reverse pure pursuit on the trailer axle
/// gives the reference hitch angle gamma_ref (5.7, corrected by slip 3), the LQ stabiliser
/// (5.11)-(5.13) with gain recomputed at the linearisation point (gamma_ref, alpha_e(gamma_ref))
/// and Q scheduled by (5.15) turns it into a steering angle:
///   alpha = alpha_e(gamma_ref) - L(gamma_ref) (gamma - gamma_ref).
/// Travel direction of the trailer is delta + pi; the path heading is the travel direction.
class ReversePurePursuitLq final : public PathFollowingController {
 public:
  /// Throws std::invalid_argument for bad bounds (L_l <= 0, L_u < L_l, Q_l < 0, Q_u < Q_l).
  ReversePurePursuitLq(const VehicleParams& vehicle, const ReversePurePursuitLqParams& params = {});

  Direction direction() const override { return Direction::Reverse; }
  const ReversePurePursuitLqParams& params() const { return params_; }
  const HitchLinearization& linearization() const { return lin_; }

  /// (5.15): Q = clamp(Q_l + k_L L_d - k_p (|e_lat| + k_gamma |sin(gamma)|), Q_l, Q_u).
  double scheduled_q(double lookahead, double lateral_error, double gamma) const;

 protected:
  Point2 guidance_point(const TruckAxleState& s) const override;
  void compute(const ControlInput& in, const Point2& g, const PathProjection& proj,
               ControlOutput& out) override;
  void on_reset() override;

 private:
  ReversePurePursuitLqParams params_;
  HitchLinearization lin_;
  std::optional<double> prev_gamma_ref_;
  double gamma_ref_rate_ = 0.0;
};

}  // namespace dockpilot
