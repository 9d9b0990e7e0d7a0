#pragma once

#include <nlohmann/json.hpp>

#include "io/VehicleJson.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/plan/Plan.hpp"

namespace dockpilot::io {

/// Plan <-> JSON, format documented by api/schemas/plan.schema.json. Field names are fixed (fleet
/// systems and the HMI rely on them): status, planner, stats, vehicle,
/// maneuvers[].direction ("forward" | "reverse"), maneuvers[].samples[] with s, t, x_truck,
/// y_truck, x_trailer, y_trailer, beta, delta, curvature, steering, v. Units: m, s, rad, 1/m,
/// m/s; world frame ENU, yaw CCW from +x.
nlohmann::json plan_to_json(const Plan& plan);

/// Decodes a plan. Throws ValidationError naming the JSON pointer and the reason
/// (e.g. "/maneuvers/1/direction: must be \"forward\" or \"reverse\"").
Plan plan_from_json(const nlohmann::json& j);

/// One sample in the plan's sample format (also used for driven samples).
nlohmann::json sample_to_json(const PlanSample& s);

/// Parses a status name written by plan_to_json; throws ValidationError on an unknown one.
PlanStatus plan_status_from_string(const std::string& s, const std::string& pointer = "/status");

}  // namespace dockpilot::io
