#include "dockpilot/control/LongitudinalController.hpp"

#include <algorithm>
#include <cmath>

namespace dockpilot {

void LongitudinalController::reset() {
  braking_ = false;
  a_b_ = 0.0;
  integral_ = 0.0;
  prev_error_ = 0.0;
  has_prev_ = false;
}

LongitudinalController::Output LongitudinalController::update(double v_ref, double a_ref, double v,
                                                              double s_remaining, double s_decel,
                                                              double dt) {
  Output out;
  if (s_remaining <= p_.stop_distance) {
    // Precise stop: full braking, then hold.
    out.braking = true;
    out.accel = -p_.a_brake_max;
    out.stopped = v <= p_.standstill_speed;
    return out;
  }
  // Gas pedal: PD on the speed error. Keep a creep speed while distance remains so the truck
  // cannot stall short of the end when the profile says 0 at the last sample.
  const double v_target = std::max(v_ref, p_.creep_speed);
  const double e = v_target - v;
  const double de = has_prev_ && dt > 0.0 ? (e - prev_error_) / dt : 0.0;
  prev_error_ = e;
  has_prev_ = true;
  // The profile's deceleration is the brake control's job (and a stalled truck would keep the
  // profile's negative feed-forward forever): only acceleration is fed forward.
  double gas = (braking_ ? std::max(a_ref, 0.0) : a_ref) + p_.kp_gas * e + p_.kd_gas * de;

  const double s_handover = std::max(p_.brake_distance, s_decel);
  if (!braking_ && s_remaining <= s_handover) {
    braking_ = true;
    a_b_ = std::max(v * v / (2.0 * s_remaining), 0.05);  // (5.16)
    integral_ = 0.0;
  }
  double cmd = gas;
  if (braking_) {
    const double v_d = std::max(std::sqrt(2.0 * a_b_ * s_remaining), 0.5 * p_.creep_speed);
    const double eb = v_d - v;
    integral_ += eb * dt;
    integral_ = std::clamp(integral_, -1.0, 1.0);
    // Feed-forward: the rate of change of v_d along the actual motion, -a_b v / v_d (= -a_b
    // while tracking; 0 when stalled, so the PI part can pull the truck up to the end).
    const double ff = -a_b_ * std::min(1.0, v / v_d);
    const double brake = ff + p_.kp_brake * eb + p_.ki_brake * integral_;
    cmd = std::min(gas, brake);
    out.braking = true;
  }
  out.accel = std::clamp(cmd, -p_.a_brake_max, p_.a_max);
  return out;
}

}  // namespace dockpilot
