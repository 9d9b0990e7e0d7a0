#include "dockpilot/control/ReversePurePursuitLq.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dockpilot {

ReversePurePursuitLq::ReversePurePursuitLq(const VehicleParams& vehicle,
                                           const ReversePurePursuitLqParams& params)
    : PathFollowingController(vehicle), params_(params), lin_(vehicle), model_(vehicle) {
  if (!(params.L_l > 0.0)) throw std::invalid_argument("ReversePurePursuitLq: L_l must be > 0");
  if (!(params.L_u >= params.L_l)) {
    throw std::invalid_argument("ReversePurePursuitLq: L_u must be >= L_l");
  }
  if (!(params.Q_l >= 0.0) || !(params.Q_u >= params.Q_l)) {
    throw std::invalid_argument("ReversePurePursuitLq: need 0 <= Q_l <= Q_u");
  }
  if (params.constant_q && !(*params.constant_q >= 0.0)) {
    throw std::invalid_argument("ReversePurePursuitLq: constant_q must be >= 0");
  }
  if (!(params.gamma_ref_fraction > 0.0 && params.gamma_ref_fraction <= 1.0)) {
    throw std::invalid_argument("ReversePurePursuitLq: gamma_ref_fraction must be in (0, 1]");
  }
  if (!(params.ff_tau > 0.0))
    throw std::invalid_argument("ReversePurePursuitLq: ff_tau must be > 0");
  if (!(params.actuator_delay >= 0.0) || !(params.bandwidth_delay_product > 0.0)) {
    throw std::invalid_argument(
        "ReversePurePursuitLq: need actuator_delay >= 0 and bandwidth_delay_product > 0");
  }
  if (!(params.steering_hold_fraction > 0.0 && params.steering_hold_fraction <= 1.0)) {
    throw std::invalid_argument("ReversePurePursuitLq: steering_hold_fraction must be in (0, 1]");
  }
  // alpha_e (5.14) grows monotonically with |gamma| up to the critical hitch angle, so the hold
  // limit is found by bisection on [0, gamma_max].
  gamma_ref_max_ = params.gamma_ref_fraction * vehicle.gamma_max;
  const double alpha_hold = params.steering_hold_fraction * vehicle.alpha_max;
  if (lin_.steering_for_hitch(gamma_ref_max_) > alpha_hold) {
    double lo = 0.0, hi = gamma_ref_max_;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (lin_.steering_for_hitch(mid) > alpha_hold ? hi : lo) = mid;
    }
    gamma_ref_max_ = lo;
  }
}

Point2 ReversePurePursuitLq::guidance_point(const TruckAxleState& s) const {
  const TrailerAxleState t = to_trailer_axle(s, vehicle_);
  return {t.x, t.y};
}

double ReversePurePursuitLq::scheduled_q(double lookahead, double lateral_error,
                                         double gamma) const {
  if (params_.constant_q) return *params_.constant_q;
  const double qe =
      params_.k_L * lookahead -
      params_.k_p * (std::abs(lateral_error) + params_.k_gamma * std::abs(std::sin(gamma)));
  return std::clamp(params_.Q_l + qe, params_.Q_l, params_.Q_u);
}

void ReversePurePursuitLq::on_reset() {
  prev_gamma_ref_.reset();
  gamma_ref_rate_ = 0.0;
  turn_phase_ = TurnRound::None;
  loop_sign_ = 0;
}

double ReversePurePursuitLq::lq_steering(double gamma, double gamma_ref, double q, double v) const {
  const double alpha_e = lin_.steering_for_hitch(gamma_ref);
  const double A = lin_.a_bar(gamma_ref, alpha_e);
  const double B = lin_.b_bar(gamma_ref, alpha_e);
  return alpha_e -
         HitchLinearization::lq_gain(A, B, delay_capped_q(q, A, B, v), v) * (gamma - gamma_ref);
}

double ReversePurePursuitLq::delay_capped_q(double q, double A, double B, double v) const {
  if (!(params_.actuator_delay > 0.0)) return q;
  const double w = params_.bandwidth_delay_product / (params_.actuator_delay * std::abs(v));
  // Q = 0 is the least stabiliser (it mirrors the open-loop pole); below it nothing is left.
  return std::clamp((w * w - A * A) / (B * B), 0.0, q);
}

double ReversePurePursuitLq::loop_centre_offset(const TruckAxleState& s, double steering, double v,
                                                double q, int sigma,
                                                const PathProjection& proj) const {
  const VehicleParams& p = vehicle_;
  const double target = -sigma * gamma_ref_max_;
  // Coarse prediction (0.25 m per step) of the hitch swing to the loop reference: only its end
  // point matters, and it costs a few microseconds per control period during the swerve only.
  constexpr double ds = 0.25;
  const double dt = ds / std::abs(v);
  TruckAxleState x = s;
  double alpha = steering;
  const int n_max = static_cast<int>(std::ceil(6.0 * (p.L1 + p.L2) / ds));
  for (int i = 0; i < n_max; ++i) {
    const double gamma = wrap_pi(x.beta - x.delta);
    if (std::abs(gamma - target) < 0.01) break;
    const double want = std::clamp(lq_steering(gamma, target, q, v), -p.alpha_max, p.alpha_max);
    const double step = p.alpha_rate_max * dt;
    const double next = std::clamp(want, alpha - step, alpha + step);
    x = model_.step(x, v, 0.5 * (alpha + next), dt);
    alpha = next;
  }
  const TrailerAxleState t = to_trailer_axle(x, p);
  const double travel = t.delta + std::numbers::pi;
  const double r = 1.0 / std::abs(lin_.trailer_curvature_for_hitch(gamma_ref_max_));
  const double cx = t.x - sigma * r * std::sin(travel), cy = t.y + sigma * r * std::cos(travel);
  const double window = 2.0 * r + 6.0 * (p.L1 + p.L2);
  return path().project(cx, cy, proj.s, window, window).lateral_error;
}

void ReversePurePursuitLq::compute(const ControlInput& in, const Point2& g,
                                   const PathProjection& proj, ControlOutput& out) {
  const double Ld = scheduled_lookahead(in.v, proj.lateral_error, params_.k_v, params_.k_e,
                                        params_.L_l, params_.L_u);
  out.lookahead = Ld;
  const PathSample goal = path().lookahead_point(g.x, g.y, proj.s, Ld);
  const double gx = goal.x - g.x, gy = goal.y - g.y;
  const double dist = std::max(std::sqrt(gx * gx + gy * gy), 1e-6);
  // Reverse pure pursuit (5.2) at the trailer axle, in the travel frame (heading delta + pi).
  const double travel = in.measured.delta + std::numbers::pi;
  double theta_h = wrap_pi(std::atan2(gy, gx) - travel);
  // Standing still (or a noisy positive speed): keep the reverse gain sign.
  const double v = in.v < 0.0 ? in.v : -std::max(std::abs(in.v), 1e-3);
  const double gmax = gamma_ref_max_;
  const double Q = scheduled_q(Ld, proj.lateral_error, out.gamma);
  out.q = Q;
  double gamma_ref = 0.0;
  bool turning_round = false;
  if (params_.centred_turn_round) {
    constexpr double half = std::numbers::pi / 2;
    if (std::abs(theta_h) <= half) {
      turn_phase_ = TurnRound::None;
    } else if (turn_phase_ == TurnRound::None &&
               std::abs(wrap_pi(travel - proj.foot.heading)) > half) {
      // Facing the wrong way (travel against the path direction): a loop is needed. The loop
      // turns towards the side the goal is on; the swerve goes the other way first. A goal that
      // is only behind while the rig still travels along the path (an overshoot) is better
      // served by the tightest arc towards it (latch_turn below).
      loop_sign_ = theta_h > 0.0 ? 1 : -1;
      turn_phase_ = TurnRound::Swerve;
    }
    if (turn_phase_ == TurnRound::Swerve &&
        loop_sign_ * loop_centre_offset(in.measured, previous_command(), v, Q, loop_sign_, proj) >=
            0.0) {
      turn_phase_ = TurnRound::Loop;
    }
    if (turn_phase_ != TurnRound::None) {
      // Moving backwards, a left turn of the travel direction is a right turn of the body frame.
      gamma_ref = (turn_phase_ == TurnRound::Loop ? -loop_sign_ : loop_sign_) * gmax;
      turning_round = true;
    } else {
      theta_h = latch_turn(theta_h);
    }
  } else {
    theta_h = latch_turn(theta_h);
  }
  if (!turning_round) {
    const double kappa_travel = 2.0 * std::sin(theta_h) / std::max(dist, Ld);
    // Moving backwards, a left turn of the travel direction is a right turn of the body frame.
    const double kappa_t = -kappa_travel;
    // (5.7), corrected (slip 3), limited away from the jackknife bound.
    gamma_ref = std::clamp(lin_.hitch_for_trailer_curvature(kappa_t), -gmax, gmax);
  }
  out.gamma_ref = gamma_ref;

  // (5.14) from the model (slip 2), then (5.9), (5.10), (5.13) at the linearisation point.
  const double alpha_e = lin_.steering_for_hitch(gamma_ref);
  const double A = lin_.a_bar(gamma_ref, alpha_e);
  const double B = lin_.b_bar(gamma_ref, alpha_e);
  const double Qc = delay_capped_q(Q, A, B, v);
  out.q = Qc;
  const double L = HitchLinearization::lq_gain(A, B, Qc, v);

  // Optional feed-forward of the reference rate: gamma_dot = v B (alpha - alpha_e) near gamma_ref.
  double ff = 0.0;
  if (params_.gamma_rate_feedforward != 0.0) {
    if (prev_gamma_ref_ && in.dt > 0.0) {
      const double raw = (gamma_ref - *prev_gamma_ref_) / in.dt;
      const double w = in.dt / (params_.ff_tau + in.dt);
      gamma_ref_rate_ += w * (raw - gamma_ref_rate_);
    }
    const double vb = v * B;
    if (std::abs(vb) > 1e-6) ff = params_.gamma_rate_feedforward * gamma_ref_rate_ / vb;
  }
  prev_gamma_ref_ = gamma_ref;

  // (5.11) with the measured hitch angle.
  out.desired = alpha_e + ff - L * (out.gamma - gamma_ref);
}

}  // namespace dockpilot
