#include "daemon/ScenarioView.hpp"

#include <cmath>

#include "daemon/HttpTypes.hpp"
#include "io/ScenarioJson.hpp"
#include "io/ValidationError.hpp"

namespace dockpilot::server {

const ParkingSlot* ScenarioView::slot(const std::string& id) const {
  for (const auto& s : scene.slots)
    if (s.id == id) return &s;
  return nullptr;
}

ScenarioView scenario_view(const nlohmann::json& s, const VehicleParams& fallback,
                           const std::string& ptr) {
  ScenarioView v;
  try {
    ScenarioReadOptions opt;
    opt.allow_image_files = false;
    v.scene = scenario_from_json(s, opt);
  } catch (const ValidationError& e) {
    throw ApiError{422, "invalid", e.reason(), ptr + (e.pointer().empty() ? "/" : e.pointer())};
  }
  if (!s.is_object() || !s.contains("vehicle")) {
    v.scene.vehicle = fallback;
    if (std::abs(hitch_angle(v.scene.initial.beta, v.scene.initial.delta)) > fallback.gamma_max)
      throw ApiError{422, "invalid",
                     "hitch angle beta - delta exceeds the daemon vehicle's gamma_max",
                     ptr + "/initial/delta"};
  }
  return v;
}

}  // namespace dockpilot::server
