#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot::server {

/// A scenario document decoded and fully validated by the scenes format's reader
/// (server/io/ScenarioJson: api/schemas/scenario.schema.json plus its semantic rules). Image
/// references (occupancy PGM files) are refused: documents come from the network.
struct ScenarioView {
  Scenario scene;
  const ParkingSlot* slot(const std::string& id) const;
};

/// Throws ApiError 422 naming the field (`ptr` + the reader's pointer) and why. A document
/// without "vehicle" gets `fallback_vehicle` (the daemon's vehicle).
ScenarioView scenario_view(const nlohmann::json& s, const VehicleParams& fallback_vehicle,
                           const std::string& ptr = "");
inline void check_scenario_fields(const nlohmann::json& s, const VehicleParams& v) {
  scenario_view(s, v);
}

}  // namespace dockpilot::server
