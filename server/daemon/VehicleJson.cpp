#include "daemon/VehicleJson.hpp"

#include <cmath>
#include <numbers>

#include "daemon/JsonUtil.hpp"

namespace dockpilot::server {

using nlohmann::json;

static Footprint footprint_from_json(const json& parent, const std::string& key,
                                     const std::string& ptr) {
  const json& j = get_object(parent, key, ptr);
  std::string p = pointer_child(ptr, key);
  Footprint f;
  f.length = get_number(j, "length", p);
  f.width = get_number(j, "width", p);
  f.rear_overhang = get_number(j, "rear_overhang", p);
  if (f.length <= 0) throw_invalid(pointer_child(p, "length"), "must be > 0");
  if (f.width <= 0) throw_invalid(pointer_child(p, "width"), "must be > 0");
  if (f.rear_overhang < 0 || f.rear_overhang >= f.length)
    throw_invalid(pointer_child(p, "rear_overhang"), "must be >= 0 and < length");
  return f;
}

VehicleParams vehicle_from_json(const json& j, const std::string& ptr) {
  if (!j.is_object()) throw_invalid(ptr, "must be an object");
  VehicleParams v;
  v.L1 = get_number(j, "L1", ptr);
  v.L2 = get_number(j, "L2", ptr);
  v.H = get_number(j, "H", ptr);
  v.alpha_max = get_number(j, "alpha_max", ptr);
  v.alpha_rate_max = get_number(j, "alpha_rate_max", ptr);
  v.gamma_max = get_number(j, "gamma_max", ptr);
  constexpr double half_pi = std::numbers::pi / 2;
  if (v.L1 <= 0) throw_invalid(pointer_child(ptr, "L1"), "must be > 0");
  if (v.L2 <= 0) throw_invalid(pointer_child(ptr, "L2"), "must be > 0");
  if (std::abs(v.H) >= v.L1) throw_invalid(pointer_child(ptr, "H"), "|H| must be < L1");
  if (v.alpha_max <= 0 || v.alpha_max >= half_pi)
    throw_invalid(pointer_child(ptr, "alpha_max"), "must be in (0, pi/2) rad");
  if (v.alpha_rate_max <= 0) throw_invalid(pointer_child(ptr, "alpha_rate_max"), "must be > 0");
  if (v.gamma_max <= 0 || v.gamma_max >= half_pi)
    throw_invalid(pointer_child(ptr, "gamma_max"), "must be in (0, pi/2) rad");
  v.truck = footprint_from_json(j, "truck", ptr);
  v.trailer = footprint_from_json(j, "trailer", ptr);
  return v;
}

static json footprint_to_json(const Footprint& f) {
  return {{"length", f.length}, {"width", f.width}, {"rear_overhang", f.rear_overhang}};
}

json vehicle_to_json(const VehicleParams& v) {
  return {{"L1", v.L1},
          {"L2", v.L2},
          {"H", v.H},
          {"alpha_max", v.alpha_max},
          {"alpha_rate_max", v.alpha_rate_max},
          {"gamma_max", v.gamma_max},
          {"truck", footprint_to_json(v.truck)},
          {"trailer", footprint_to_json(v.trailer)}};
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
  PlantOptions o;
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
