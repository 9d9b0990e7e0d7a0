#pragma once

#include <cstdint>
#include <deque>
#include <random>

#include "dockpilot/model/KinematicModel.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"

namespace dockpilot {

/// What makes the simulated truck closer to a real one than the kinematic model alone. The
/// defaults reproduce the ideal kinematic model (apart from the rate limit, which a real steering
/// system always has). All parameters are plain values; validation happens at the edge.
struct PlantOptions {
  double dt = 0.01;                 ///< [s] integration step (100 Hz, the real truck's rate)
  bool steering_rate_limit = true;  ///< limit the actual steering rate to alpha_rate_max
  double steering_lag_tau = 0.0;    ///< [s] first-order steering lag time constant, 0 = none
  double dead_time = 0.0;           ///< [s] transport delay of the steering command, 0 = none
  double speed_lag_tau = 0.0;       ///< [s] first-order lag of the speed set-point, 0 = ideal
  double pose_noise_std = 0.0;      ///< [m] std. dev. of measured position noise
  double heading_noise_std = 0.0;   ///< [rad] std. dev. of measured beta / delta noise
  std::uint64_t seed = 1;           ///< seed of the measurement-noise generator
  /// [s^2/m] lateral slip as an understeer term: the truck follows curvature
  /// K = tan(alpha) / (L2 + understeer_gradient v^2) instead of tan(alpha) / L2 (3.1); 0 = none.
  double understeer_gradient = 0.0;
  /// [-] longitudinal wheel slip s in [0, 1): the ground speed is (1 - s) times speed(), the wheel
  /// speed the truck reports; 0 = none.
  double wheel_slip = 0.0;

  /// The "lagged" plant of the benchmarks: 0.2 s steering lag, 0.1 s dead time, 0.3 s speed lag.
  static PlantOptions lagged();
};

/// One command to the plant.
struct PlantCommand {
  double steering = 0.0;  ///< [rad] commanded steering angle
  double speed = 0.0;     ///< [m/s] commanded speed (negative reverse); ignored if use_accel
  bool use_accel = false; ///< drive by acceleration instead of a speed set-point
  int gear = 0;           ///< with use_accel: +1 forward, -1 reverse, 0 neutral (speed held at 0)
  double accel = 0.0;     ///< [m/s^2] commanded dv/dt; speed never leaves the gear's sign
};

/// Simulated truck-trailer: kinematics (3.1) plus steering actuator (dead time, first-order lag,
/// rate and angle limit), speed dynamics and measurement noise. The plant never reads a clock:
/// time advances only through step().
class PlantModel {
 public:
  PlantModel(const VehicleParams& params, const PlantOptions& options,
             const TruckAxleState& initial, double initial_steering = 0.0,
             double initial_speed = 0.0);

  /// Advances by options().dt.
  void step(const PlantCommand& cmd);

  /// True state (no noise).
  const TruckAxleState& truth() const { return state_; }
  TrailerAxleState truth_trailer() const { return to_trailer_axle(state_, params_); }
  /// Measured state: truth plus the configured noise, drawn once per step.
  const TruckAxleState& measured() const { return measured_; }
  TrailerAxleState measured_trailer() const { return to_trailer_axle(measured_, params_); }

  double steering() const { return steering_; }  ///< [rad] actual road-wheel angle
  double speed() const { return speed_; }        ///< [m/s] actual speed
  double time() const { return time_; }          ///< [s] simulated time since construction
  const VehicleParams& params() const { return params_; }
  const PlantOptions& options() const { return options_; }

 private:
  void measure();

  VehicleParams params_;
  PlantOptions options_;
  KinematicModel model_;
  TruckAxleState state_;
  TruckAxleState measured_;
  double steering_;
  double speed_;
  double time_ = 0.0;
  std::deque<double> delay_line_;  // steering commands in transit (dead time)
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace dockpilot
