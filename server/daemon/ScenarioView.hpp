#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "scene/Scenario.hpp"

namespace dockpilot::server {

/// The few scenario fields the daemon itself reads (everything else is the planners' business
/// and is checked by api/schemas/scenario.schema.json of the scenes format):
///   "name": string, "vehicle": optional vehicle object (else the daemon's vehicle),
///   "initial": {"beta", "delta", "x", "y"}, "slots": [{"id", "pose": {"x", "y", "yaw"},
///   "width"?, "depth"?}], "target_slot": id of one of the slots.
/// Interim: replaced by the scenes engineer's ScenarioJson decoder once it is on main.
struct ScenarioView {
  std::string name;
  VehicleParams vehicle;
  TrailerAxleState initial;
  std::vector<ParkingSlot> slots;
  std::string target_slot;
  const ParkingSlot* slot(const std::string& id) const;
};

/// Throws ApiError 422 naming the field (pointer under `ptr`) and why.
ScenarioView scenario_view(const nlohmann::json& s, const VehicleParams& fallback_vehicle,
                           const std::string& ptr = "");
inline void check_scenario_fields(const nlohmann::json& s, const VehicleParams& v) {
  scenario_view(s, v);
}

}  // namespace dockpilot::server
