#include "daemon/TelemetrySample.hpp"

#include <nlohmann/json.hpp>

namespace dockpilot::server {

const char* phase_name(RunPhase p) {
  switch (p) {
    case RunPhase::Idle:
      return "idle";
    case RunPhase::Driving:
      return "driving";
    case RunPhase::Braking:
      return "braking";
    case RunPhase::SteeringAtStandstill:
      return "steering_at_standstill";
    case RunPhase::Stopping:
      return "stopping";
    case RunPhase::Done:
      return "done";
    case RunPhase::Paused:
      return "paused";
  }
  return "idle";
}

void to_json(nlohmann::json& j, const TelemetrySample& s) {
  j = nlohmann::json{{"seq", s.seq},
                     {"t", s.t},
                     {"x_truck", s.truck.x},
                     {"y_truck", s.truck.y},
                     {"x_trailer", s.trailer.x},
                     {"y_trailer", s.trailer.y},
                     {"beta", s.truck.beta},
                     {"delta", s.truck.delta},
                     {"gamma", hitch_angle(s.truck.beta, s.truck.delta)},
                     {"steering", s.steering},
                     {"steering_cmd", s.steering_cmd},
                     {"v", s.v},
                     {"v_cmd", s.v_cmd},
                     {"maneuver", s.maneuver},
                     {"state", phase_name(s.phase)},
                     {"e_lat", s.e_lat}};
}

}  // namespace dockpilot::server
