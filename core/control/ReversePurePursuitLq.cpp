#include "control/ReversePurePursuitLq.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dockpilot {

ReversePurePursuitLq::ReversePurePursuitLq(const VehicleParams& vehicle,
                                           const ReversePurePursuitLqParams& params)
    : PathFollowingController(vehicle), params_(params), lin_(vehicle) {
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
  if (!(params.gamma_ref_fraction > 0.0 && params.gamma_ref_fraction < 1.0)) {
    throw std::invalid_argument("ReversePurePursuitLq: gamma_ref_fraction must be in (0, 1)");
  }
  if (!(params.ff_tau > 0.0))
    throw std::invalid_argument("ReversePurePursuitLq: ff_tau must be > 0");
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
}

void ReversePurePursuitLq::compute(const ControlInput& in, const Point2& g,
                                   const PathProjection& proj, ControlOutput& out) {
  const VehicleParams& p = vehicle_;
  const double Ld = scheduled_lookahead(in.v, proj.lateral_error, params_.k_v, params_.k_e,
                                        params_.L_l, params_.L_u);
  out.lookahead = Ld;
  const PathSample goal = path().lookahead_point(g.x, g.y, proj.s, Ld);
  const double gx = goal.x - g.x, gy = goal.y - g.y;
  const double dist = std::max(std::sqrt(gx * gx + gy * gy), 1e-6);
  // Reverse pure pursuit (5.2) at the trailer axle, in the travel frame (heading delta + pi).
  const double travel = in.measured.delta + std::numbers::pi;
  double theta_h = wrap_pi(std::atan2(gy, gx) - travel);
  theta_h = latch_turn(theta_h);
  const double kappa_travel = 2.0 * std::sin(theta_h) / std::max(dist, Ld);
  // Moving backwards, a left turn of the travel direction is a right turn of the body frame.
  const double kappa_t = -kappa_travel;
  // (5.7), corrected (slip 3), limited away from the jackknife bound.
  const double gmax = params_.gamma_ref_fraction * p.gamma_max;
  const double gamma_ref = std::clamp(lin_.hitch_for_trailer_curvature(kappa_t), -gmax, gmax);
  out.gamma_ref = gamma_ref;

  // (5.14) from the model (slip 2), then (5.9), (5.10), (5.13) at the linearisation point.
  const double alpha_e = lin_.steering_for_hitch(gamma_ref);
  const double A = lin_.a_bar(gamma_ref, alpha_e);
  const double B = lin_.b_bar(gamma_ref, alpha_e);
  const double Q = scheduled_q(Ld, proj.lateral_error, out.gamma);
  out.q = Q;
  const double v = in.v != 0.0 ? in.v : -1e-3;  // standing still: keep the reverse gain sign
  const double L = HitchLinearization::lq_gain(A, B, Q, v < 0.0 ? v : -std::abs(v));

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
