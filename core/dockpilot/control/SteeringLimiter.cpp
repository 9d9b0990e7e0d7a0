#include "dockpilot/control/SteeringLimiter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dockpilot {

SteeringLimiter::SteeringLimiter(double alpha_max, double alpha_rate_max)
    : alpha_max_(alpha_max), alpha_rate_max_(alpha_rate_max) {
  if (!(alpha_max > 0.0) || !std::isfinite(alpha_max)) {
    throw std::invalid_argument("SteeringLimiter: alpha_max must be finite and > 0");
  }
  if (!(alpha_rate_max > 0.0) || !std::isfinite(alpha_rate_max)) {
    throw std::invalid_argument("SteeringLimiter: alpha_rate_max must be finite and > 0");
  }
}

void SteeringLimiter::reset(double alpha) {
  last_ = std::isfinite(alpha) ? std::clamp(alpha, -alpha_max_, alpha_max_) : 0.0;
}

double SteeringLimiter::apply(double desired, double dt) {
  if (!std::isfinite(desired)) return last_;
  const double step = alpha_rate_max_ * std::max(dt, 0.0);
  const double target = std::clamp(desired, -alpha_max_, alpha_max_);
  last_ = std::clamp(std::clamp(target, last_ - step, last_ + step), -alpha_max_, alpha_max_);
  return last_;
}

}  // namespace dockpilot
