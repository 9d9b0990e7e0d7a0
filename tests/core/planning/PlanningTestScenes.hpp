#pragma once
// Small hand-made scenes for the planner tests, checked by the product's two-level checker.

#include <numbers>
#include <vector>

#include "collision/TwoLevelCollisionChecker.hpp"
#include "model/TruckTrailerState.hpp"
#include "model/VehicleParams.hpp"
#include "scene/Scenario.hpp"

namespace dockpilot::testing_scenes {

inline TrailerAxleState aligned(double x, double y, double yaw) {
  return {yaw, yaw, x, y};
}

inline StaticObstacle box(const char* id, ObstacleType type, double cx, double cy, double yaw,
                          double length, double width) {
  StaticObstacle o;
  o.id = id;
  o.type = type;
  o.shape = OrientedBox{{cx, cy, yaw}, length, width};
  return o;
}

/// A docking row: 90 m x 50 m yard, slot in the middle of the bottom edge (trailer axle at
/// (45, 6), facing +y), trailers parked in both neighbour slots.
inline Scenario dock_scene(const TrailerAxleState& start = aligned(20.0, 35.0, 0.0)) {
  Scenario s;
  s.name = "test_dock";
  s.layout = Layout::Docking;
  s.workspace = {0.0, 0.0, 90.0, 50.0};
  ParkingSlot slot;
  slot.id = "d1";
  slot.pose = {45.0, 6.0, std::numbers::pi / 2};
  s.slots.push_back(slot);
  s.target_slot = "d1";
  s.obstacles.push_back(
      box("left", ObstacleType::Truck, 45.0 - 4.2, 11.0, std::numbers::pi / 2, 16.6, 2.6));
  s.obstacles.push_back(
      box("right", ObstacleType::Truck, 45.0 + 4.2, 11.0, std::numbers::pi / 2, 16.6, 2.6));
  s.initial = start;
  return s;
}

}  // namespace dockpilot::testing_scenes
