#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "io/ValidationError.hpp"
#include "dockpilot/model/VehicleParams.hpp"

namespace dockpilot::io {

/// Whether a vehicle document must name every field (plans, the daemon's API and config) or
/// may leave some to the defaults (scenarios and simulation inputs, Table 5.1 defaults).
enum class MissingFields { Required, UseDefaults };

/// {"L1", "L2", "H" [m], "alpha_max" [rad], "alpha_rate_max" [rad/s], "gamma_max" [rad],
///  "truck" / "trailer": {"length", "width", "rear_overhang"} [m]}: the one vehicle encoding
/// of every document (scenario, plan, simulation, daemon API, config).
nlohmann::json vehicle_to_json(const VehicleParams& v);
nlohmann::json footprint_to_json(const Footprint& f);

/// Decodes and checks a vehicle at `pointer`. Unknown fields, wrong types, non-finite numbers and
/// values outside check_vehicle's ranges throw ValidationError naming the field and why.
VehicleParams vehicle_from_json(const nlohmann::json& j, const std::string& pointer,
                                MissingFields missing = MissingFields::Required,
                                const VehicleParams& defaults = {});

/// Ranges every vehicle must satisfy: 0 < L1 <= 100 m, 0 < L2 <= 50 m, |H| < L1,
/// 0 < alpha_max < pi/2, 0 < alpha_rate_max <= 10 rad/s, 0 < gamma_max <= pi/2 (beyond a right
/// angle the rig is folded), footprints 0 < length <= 100 m, 0 < width <= 20 m,
/// 0 <= rear_overhang < length. Throws ValidationError naming `pointer` + field.
void check_vehicle(const VehicleParams& v, const std::string& pointer = "/vehicle");

}  // namespace dockpilot::io
