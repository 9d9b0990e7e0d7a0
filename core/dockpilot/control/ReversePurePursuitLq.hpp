#pragma once

#include <optional>

#include "dockpilot/control/HitchLinearization.hpp"
#include "dockpilot/control/PathFollowingController.hpp"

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
  /// never asks for a hitch angle at the jackknife bound [-]; 1 = the thesis cascade, limited by
  /// the jackknife bound only. Not in the thesis.
  double gamma_ref_fraction = 0.8;
  /// Feed-forward of the reference hitch-angle rate (an addition to the thesis): the inner loop
  /// steers alpha_e(gamma_ref) + (d gamma_ref / dt) / (v B) on top of the LQ feedback, which
  /// removes the lag of the hitch behind a changing reference (curvature changes, convergence).
  /// The rate is a first-order filtered finite difference with time constant ff_tau [s].
  double gamma_rate_feedforward = 0.0;  ///< [-] 0 = thesis cascade, 1 = full feed-forward
  double ff_tau = 0.2;                  ///< [s]
  /// Turn-round when the trailer faces the wrong way (the goal point behind it, |theta_h| > 90
  /// deg, while it travels against the path direction, e.g. the wrong-way circle start):
  /// true = a loop at the tightest reverse turn the hitch can hold, centred on the path (first a
  /// swerve the other way until the centre of the loop the trailer would settle on lies on the
  /// path, then the loop), so the excursion is about one turning radius instead of a diameter;
  /// false, and for a goal behind while travelling along the path (an overshoot) = the tightest
  /// pure-pursuit arc towards the goal (latch_turn). An addition to the thesis.
  bool centred_turn_round = true;
  /// Largest reference hitch angle as a share of the steady steering it needs: gamma_ref is also
  /// kept where alpha_e(gamma_ref) <= steering_hold_fraction * alpha_max, so the stabiliser has
  /// steering left to hold it (binds only for vehicles whose alpha_max, not gamma_max, limits) [-].
  double steering_hold_fraction = 0.8;
  /// Steering actuator delay the stabiliser must live with (dead time plus lag time constant of
  /// the steering system) [s]; 0 = ideal actuator. When > 0, Q is capped so that the closed-loop
  /// hitch pole |v| sqrt(A^2 + B^2 Q) of (5.13) stays below bandwidth_delay_product /
  /// actuator_delay: a faster inner loop would lose its phase margin to the delay and, with the
  /// steering-rate limit, jackknife. An addition to the thesis.
  double actuator_delay = 0.0;
  double bandwidth_delay_product = 0.3;  ///< [-] closed-loop hitch bandwidth x delay, see above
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

  /// Largest |gamma_ref| the cascade commands: gamma_ref_fraction * gamma_max, and no more than
  /// the hitch whose steady steering (5.14) is steering_hold_fraction * alpha_max [rad].
  double gamma_ref_max() const { return gamma_ref_max_; }

  /// Phase of the centred turn-round (logged for plots and tests).
  enum class TurnRound { None, Swerve, Loop };
  TurnRound turn_round() const { return turn_phase_; }

 protected:
  Point2 guidance_point(const TruckAxleState& s) const override;
  void compute(const ControlInput& in, const Point2& g, const PathProjection& proj,
               ControlOutput& out) override;
  void on_reset() override;

 private:
  /// Steering of the cascade's inner loop (5.11) for reference gamma_ref at hitch gamma [rad].
  double lq_steering(double gamma, double gamma_ref, double q, double v) const;
  /// q limited by the actuator-delay bandwidth cap at the linearisation (A, B) and speed v.
  double delay_capped_q(double q, double A, double B, double v) const;
  /// Lateral error [m] of the centre of the loop the trailer settles on when the loop reference
  /// -sigma gamma_ref_max is applied now (predicted on the model (3.1) with the inner loop at
  /// weight q and the steering-rate limit); sigma = +1 loop turning left in the travel frame.
  double loop_centre_offset(const TruckAxleState& s, double steering, double v, double q, int sigma,
                            const PathProjection& proj) const;

  ReversePurePursuitLqParams params_;
  HitchLinearization lin_;
  KinematicModel model_;
  double gamma_ref_max_ = 0.0;
  TurnRound turn_phase_ = TurnRound::None;
  int loop_sign_ = 0;
  std::optional<double> prev_gamma_ref_;
  double gamma_ref_rate_ = 0.0;
};

}  // namespace dockpilot
