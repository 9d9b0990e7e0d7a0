#include "daemon/VehicleJson.hpp"

#include <cmath>
#include <numbers>

#include "daemon/JsonUtil.hpp"
#include "io/VehicleJson.hpp"

namespace dockpilot::server {

using nlohmann::json;

VehicleParams vehicle_from_json(const json& j, const std::string& ptr) {
  try {
    return io::vehicle_from_json(j, ptr, io::MissingFields::Required);
  } catch (const ValidationError& e) {
    throw_invalid(e.pointer(), e.reason());
  }
}

json vehicle_to_json(const VehicleParams& v) {
  return io::vehicle_to_json(v);
}

TrailerAxleState trailer_state_from_json(const json& j, const std::string& ptr,
                                         const VehicleParams& vehicle) {
  TrailerAxleState s;
  s.beta = get_number(j, "beta", ptr);
  s.delta = get_number(j, "delta", ptr);
  s.x = get_number(j, "x", ptr);
  s.y = get_number(j, "y", ptr);
  if (std::abs(hitch_angle(s.beta, s.delta)) > vehicle.gamma_max)
    throw_invalid(pointer_child(ptr, "delta"), "hitch angle beta - delta exceeds gamma_max");
  return s;
}

json trailer_state_to_json(const TrailerAxleState& s) {
  return {{"beta", s.beta}, {"delta", s.delta}, {"x", s.x}, {"y", s.y}};
}

PlantOptions plant_options_from_json(const json& j, const std::string& ptr) {
  // Keys not given keep the lagged plant's values: a simulated truck without steering lag and
  // dead time would make every run look better than a real truck drives it (issue 13).
  PlantOptions o = PlantOptions::lagged();
  if (j.is_null()) return o;
  if (!j.is_object()) throw_invalid(ptr, "must be an object");
  auto nonneg = [&](const char* key, double fallback) {
    double v = get_number_or(j, key, ptr, fallback);
    if (v < 0) throw_invalid(pointer_child(ptr, key), "must be >= 0");
    return v;
  };
  o.steering_lag_tau = nonneg("steering_lag_tau", o.steering_lag_tau);
  o.dead_time = nonneg("dead_time", o.dead_time);
  o.speed_lag_tau = nonneg("speed_lag_tau", o.speed_lag_tau);
  o.pose_noise_std = nonneg("pose_noise_std", o.pose_noise_std);
  o.heading_noise_std = nonneg("heading_noise_std", o.heading_noise_std);
  double seed = nonneg("seed", static_cast<double>(o.seed));
  if (seed != std::floor(seed)) throw_invalid(pointer_child(ptr, "seed"), "must be an integer");
  o.seed = static_cast<std::uint64_t>(seed);
  return o;
}

}  // namespace dockpilot::server
