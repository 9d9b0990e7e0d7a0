#include "dockpilot/planning/Planner.hpp"

namespace dockpilot {

const ParkingSlot* find_slot(const Scenario& scenario, const std::string& id) {
  for (const auto& s : scenario.slots)
    if (s.id == id) return &s;
  return nullptr;
}

}  // namespace dockpilot
