#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "dockpilot/model/PlantModel.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"

namespace dockpilot::server {

/// Vehicle parameters as JSON: {"L1", "L2", "H" [m], "alpha_max" [rad], "alpha_rate_max"
/// [rad/s], "gamma_max" [rad], "truck" / "trailer": {"length", "width", "rear_overhang"} [m]}.
/// Every field is required; a bad value throws ApiError 422 naming `ptr` + field and why.
VehicleParams vehicle_from_json(const nlohmann::json& j, const std::string& ptr);
nlohmann::json vehicle_to_json(const VehicleParams& v);

/// Trailer-axle configuration P {"beta", "delta", "x", "y"} [rad, rad, m, m]; the hitch angle
/// must lie within +-gamma_max of `vehicle`.
TrailerAxleState trailer_state_from_json(const nlohmann::json& j, const std::string& ptr,
                                         const VehicleParams& vehicle);
nlohmann::json trailer_state_to_json(const TrailerAxleState& s);

/// Simulated-truck options (PlantOptions fields, all optional with the PlantOptions defaults).
PlantOptions plant_options_from_json(const nlohmann::json& j, const std::string& ptr);

}  // namespace dockpilot::server
