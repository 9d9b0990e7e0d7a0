#include "dockpilot/model/PlantModel.hpp"

#include <algorithm>
#include <cmath>

namespace dockpilot {

PlantOptions PlantOptions::lagged() {
  PlantOptions o;
  o.steering_lag_tau = 0.2;
  o.dead_time = 0.1;
  o.speed_lag_tau = 0.3;
  return o;
}

PlantModel::PlantModel(const VehicleParams& params, const PlantOptions& options,
                       const TruckAxleState& initial, double initial_steering,
                       double initial_speed)
    : params_(params),
      options_(options),
      model_(params),
      state_(initial),
      measured_(initial),
      steering_(std::clamp(initial_steering, -params.alpha_max, params.alpha_max)),
      speed_(initial_speed),
      rng_(options.seed) {
  const auto n = static_cast<std::size_t>(std::lround(options_.dead_time / options_.dt));
  delay_line_.assign(n, steering_);
  measure();
}

void PlantModel::step(const PlantCommand& cmd) {
  const double dt = options_.dt;

  // Dead time: the command applied now is the one sent n steps ago.
  double target = cmd.steering;
  if (!delay_line_.empty()) {
    delay_line_.push_back(cmd.steering);
    target = delay_line_.front();
    delay_line_.pop_front();
  }
  target = std::clamp(target, -params_.alpha_max, params_.alpha_max);

  // First-order lag (exact discretisation), then the actuator's rate limit.
  double desired = target;
  if (options_.steering_lag_tau > 0.0) {
    desired = steering_ + (target - steering_) * (1.0 - std::exp(-dt / options_.steering_lag_tau));
  }
  double dalpha = desired - steering_;
  if (options_.steering_rate_limit) {
    const double lim = params_.alpha_rate_max * dt;
    dalpha = std::clamp(dalpha, -lim, lim);
  }
  const double alpha_old = steering_;
  steering_ = std::clamp(steering_ + dalpha, -params_.alpha_max, params_.alpha_max);

  // Speed dynamics.
  const double v_old = speed_;
  if (cmd.use_accel) {
    // accel is dv/dt; the gear bounds the sign of the speed, so braking stops the truck and
    // never drives it the other way.
    const double next = speed_ + cmd.accel * dt;
    speed_ = cmd.gear > 0 ? std::max(next, 0.0) : cmd.gear < 0 ? std::min(next, 0.0) : 0.0;
  } else if (options_.speed_lag_tau > 0.0) {
    speed_ += (cmd.speed - speed_) * (1.0 - std::exp(-dt / options_.speed_lag_tau));
  } else {
    speed_ = cmd.speed;
  }

  // Integrate with the mid-step values so that ramps are captured to second order.
  const double v_mid = 0.5 * (v_old + speed_);
  double alpha_mid = 0.5 * (alpha_old + steering_);
  if (options_.understeer_gradient > 0.0) {
    // Slip: the effective road-wheel angle of the understeering truck, tan(alpha_eff) / L2 = K.
    alpha_mid = std::atan(std::tan(alpha_mid) * params_.L2 /
                          (params_.L2 + options_.understeer_gradient * v_mid * v_mid));
  }
  state_ = model_.step(state_, v_mid * (1.0 - options_.wheel_slip), alpha_mid, dt);
  time_ += dt;
  measure();
}

void PlantModel::measure() {
  measured_ = state_;
  if (options_.pose_noise_std > 0.0) {
    measured_.x += options_.pose_noise_std * normal_(rng_);
    measured_.y += options_.pose_noise_std * normal_(rng_);
  }
  if (options_.heading_noise_std > 0.0) {
    measured_.beta += options_.heading_noise_std * normal_(rng_);
    measured_.delta += options_.heading_noise_std * normal_(rng_);
  }
}

}  // namespace dockpilot
