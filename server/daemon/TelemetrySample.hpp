#pragma once

#include <cstdint>

#include <nlohmann/json_fwd.hpp>

#include "dockpilot/model/TruckTrailerState.hpp"

namespace dockpilot::server {

/// State of the run state machine (6.3.1), plus Idle when no run is active and Paused while the
/// online replanner stops or holds the truck (4.3.3).
enum class RunPhase : std::uint8_t {
  Idle,
  Driving,
  Braking,
  SteeringAtStandstill,
  Stopping,
  Done,
  Paused
};
const char* phase_name(RunPhase p);

/// One control-loop sample. World frame ENU [m], yaw CCW from +x [rad].
struct TelemetrySample {
  std::int64_t seq = 0;  ///< control tick since the run (or the daemon) started
  double t = 0.0;        ///< [s] since the run started (simulated time of the plant)
  TruckAxleState truck;  ///< truck rear axle form (beta, delta, x, y)
  TrailerAxleState trailer;
  double steering = 0.0;      ///< [rad] measured road-wheel angle
  double steering_cmd = 0.0;  ///< [rad] commanded
  double v = 0.0;             ///< [m/s] measured speed, < 0 in reverse
  double v_cmd = 0.0;         ///< [m/s] commanded
  int maneuver = -1;          ///< active maneuver index, -1 without a run
  RunPhase phase = RunPhase::Idle;
  double e_lat = 0.0;  ///< [m] lateral error of the guidance point (> 0 left of path)
};

void to_json(nlohmann::json& j, const TelemetrySample& s);

}  // namespace dockpilot::server
