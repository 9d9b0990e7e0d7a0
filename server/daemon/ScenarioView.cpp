#include "daemon/ScenarioView.hpp"

#include <set>

#include "daemon/JsonUtil.hpp"
#include "daemon/VehicleJson.hpp"

namespace dockpilot::server {

using nlohmann::json;

const ParkingSlot* ScenarioView::slot(const std::string& id) const {
  for (const auto& s : slots)
    if (s.id == id) return &s;
  return nullptr;
}

ScenarioView scenario_view(const json& s, const VehicleParams& fallback, const std::string& ptr) {
  if (!s.is_object()) throw_invalid(ptr, "must be an object");
  ScenarioView v;
  v.name = get_string(s, "name", ptr);
  if (v.name.empty()) throw_invalid(pointer_child(ptr, "name"), "must not be empty");
  v.vehicle = s.contains("vehicle")
                  ? vehicle_from_json(s.at("vehicle"), pointer_child(ptr, "vehicle"))
                  : fallback;
  v.initial = trailer_state_from_json(get_object(s, "initial", ptr), pointer_child(ptr, "initial"),
                                      v.vehicle);
  const std::string sp = pointer_child(ptr, "slots");
  if (!s.contains("slots")) throw_invalid(sp, "is required");
  const json& slots = s.at("slots");
  if (!slots.is_array() || slots.empty()) throw_invalid(sp, "must be a non-empty array");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const std::string p = pointer_child(sp, i);
    ParkingSlot slot;
    slot.id = get_string(slots[i], "id", p);
    if (!ids.insert(slot.id).second) throw_invalid(pointer_child(p, "id"), "duplicate slot id");
    const json& pose = get_object(slots[i], "pose", p);
    const std::string pp = pointer_child(p, "pose");
    slot.pose =
        Pose2{get_number(pose, "x", pp), get_number(pose, "y", pp), get_number(pose, "yaw", pp)};
    slot.width = get_number_or(slots[i], "width", p, slot.width);
    slot.depth = get_number_or(slots[i], "depth", p, slot.depth);
    if (slot.width <= 0) throw_invalid(pointer_child(p, "width"), "must be > 0");
    if (slot.depth <= 0) throw_invalid(pointer_child(p, "depth"), "must be > 0");
    v.slots.push_back(slot);
  }
  v.target_slot = get_string(s, "target_slot", ptr);
  if (!v.slot(v.target_slot))
    throw_invalid(pointer_child(ptr, "target_slot"), "names no slot of this scenario");
  return v;
}

}  // namespace dockpilot::server
