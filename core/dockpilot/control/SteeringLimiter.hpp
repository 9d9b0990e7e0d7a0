#pragma once

namespace dockpilot {

/// Saturates steering commands to the actuator's envelope: |alpha| <= alpha_max [rad] and
/// |alpha_k - alpha_{k-1}| <= alpha_rate_max * dt [rad/s], applied in the controller so the
/// vehicle is never commanded outside its limits (section 5.2: 34.37 deg/s on the test truck).
class SteeringLimiter {
 public:
  /// Throws std::invalid_argument unless alpha_max > 0 and alpha_rate_max > 0.
  SteeringLimiter(double alpha_max, double alpha_rate_max);

  /// Starts from a known steering angle (e.g. the measured one), clamped to the angle bound.
  void reset(double alpha);
  /// Saturated command closest to `desired` reachable within dt [s] from the previous command.
  /// A NaN `desired` holds the previous command.
  double apply(double desired, double dt);

  double last() const { return last_; }
  double alpha_max() const { return alpha_max_; }
  double alpha_rate_max() const { return alpha_rate_max_; }

 private:
  double alpha_max_;
  double alpha_rate_max_;
  double last_ = 0.0;
};

}  // namespace dockpilot
