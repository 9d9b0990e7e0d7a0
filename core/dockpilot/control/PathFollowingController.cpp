#include "dockpilot/control/PathFollowingController.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dockpilot {

PathFollowingController::PathFollowingController(const VehicleParams& vehicle)
    : vehicle_(vehicle), limiter_(vehicle.alpha_max, vehicle.alpha_rate_max) {}

void PathFollowingController::reset(const ReferencePath& path, double initial_steering,
                                    std::optional<double> start_s) {
  if (path.empty()) throw std::invalid_argument("PathFollowingController::reset: empty path");
  path_ = &path;
  prev_s_ = start_s;
  limiter_.reset(initial_steering);
  turn_sign_ = 0;
  on_reset();
}

ControlOutput PathFollowingController::update(const ControlInput& in) {
  if (path_ == nullptr) throw std::logic_error("PathFollowingController::update before reset()");
  const Point2 g = guidance_point(in.measured);
  const PathProjection proj =
      prev_s_ ? path_->project(g.x, g.y, *prev_s_, kProjectionWindow, kProjectionBackWindow)
              : path_->project_global(g.x, g.y);
  prev_s_ = proj.s;

  ControlOutput out;
  out.s = proj.s;
  out.lateral_error = proj.lateral_error;
  out.gamma = wrap_pi(in.measured.beta - in.measured.delta);
  out.past_end = proj.s >= path_->length();
  compute(in, g, proj, out);
  out.steering = limiter_.apply(out.desired, in.dt);
  return out;
}

double PathFollowingController::latch_turn(double theta_h) {
  constexpr double half = std::numbers::pi / 2;
  if (std::abs(theta_h) <= half) {
    turn_sign_ = 0;
    return theta_h;
  }
  if (turn_sign_ == 0) turn_sign_ = theta_h > 0.0 ? 1 : -1;
  return turn_sign_ * half;
}

double scheduled_lookahead(double v, double lateral_error, double k_v, double k_e, double L_l,
                           double L_u) {
  const double le = k_v * std::abs(v) + k_e * std::abs(lateral_error);
  return std::clamp(L_l + le, L_l, std::max(L_l, L_u));
}

}  // namespace dockpilot
