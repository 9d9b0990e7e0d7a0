#pragma once

namespace dockpilot {

/// Gains and limits of the longitudinal control of 5.3. Speeds are magnitudes [m/s]; the
/// output is the magnitude of dv/dt along the direction of travel [m/s^2] (the caller applies
/// the gear sign).
struct LongitudinalParams {
  double kp_gas = 1.2;       ///< [1/s] P gain of the gas-pedal control on the speed error
  double kd_gas = 0.05;      ///< [-] D gain of the gas-pedal control
  double kp_brake = 2.0;     ///< [1/s] P gain of the brake control
  double ki_brake = 0.5;     ///< [1/s^2] I gain of the brake control
  double a_max = 1.5;        ///< [m/s^2] largest commanded acceleration
  double a_brake_max = 3.0;  ///< [m/s^2] largest commanded deceleration
  /// [m] the brake control takes over when the remaining distance to the maneuver end is below
  /// the larger of this and the distance the planned profile needs to stop from the current
  /// speed (v^2 / (2 a_profile)).
  double brake_distance = 1.0;
  double a_profile = 0.6;          ///< [m/s^2] deceleration assumed for the brake hand-over
  double stop_distance = 0.01;     ///< [m] remaining distance at which the truck is held stopped
  double creep_speed = 0.15;       ///< [m/s] minimum desired speed while > stop_distance remains
  double standstill_speed = 1e-3;  ///< [m/s] below this the truck counts as stopped
};

/// Longitudinal control of 5.3: PD gas-pedal control of the speed error, and near the maneuver
/// end a PI brake control. On activation the brake control fixes the deceleration
/// a_b = v^2 / (2 s_e) of (5.16) and from then on asks for the speed v_d = sqrt(2 a_b s_e) that
/// stops exactly at the end (feed-forward -a_b plus PI on v_d - v); the lower of the gas and brake
/// set-points is applied. Within stop_distance (or past the end) it brakes to a standstill and
/// holds it: the precise stop.
class LongitudinalController {
 public:
  explicit LongitudinalController(LongitudinalParams p = {}) : p_(p) {}

  struct Output {
    double accel = 0.0;    ///< [m/s^2] commanded dv/dt magnitude along the travel direction
    bool braking = false;  ///< the brake control is active
    bool stopped = false;  ///< at (or past) the end and at standstill
  };

  /// One control step. v_ref: profile speed [m/s] >= 0; a_ref: profile acceleration [m/s^2]
  /// (feed-forward added to the PD output); v: actual speed magnitude [m/s]; s_remaining:
  /// distance to the maneuver end along the path [m] (< 0 once past it); s_decel: remaining
  /// distance at which the profile's deceleration part begins [m] (the brake control takes over
  /// there, or at brake_distance when that is larger); dt [s].
  Output update(double v_ref, double a_ref, double v, double s_remaining, double s_decel,
                double dt);

  /// Forget the brake activation and the controller states (call at every maneuver start).
  void reset();

  const LongitudinalParams& params() const { return p_; }

 private:
  LongitudinalParams p_;
  bool braking_ = false;
  double a_b_ = 0.0;
  double integral_ = 0.0;
  double prev_error_ = 0.0;
  bool has_prev_ = false;
};

}  // namespace dockpilot
