#pragma once
// Small hand-made scenes for the planner tests, checked by the product's two-level checker.

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "dockpilot/collision/StateValidityChecker.hpp"

#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot::testing_scenes {

struct Box {
  double cx, cy, yaw, length, width;
};

inline std::array<Point2, 4> corners(const Box& b) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const double hl = 0.5 * b.length, hw = 0.5 * b.width;
  std::array<Point2, 4> p{};
  const double xs[4] = {hl, -hl, -hl, hl}, ys[4] = {hw, hw, -hw, -hw};
  for (int i = 0; i < 4; ++i) p[i] = {b.cx + c * xs[i] - s * ys[i], b.cy + s * xs[i] + c * ys[i]};
  return p;
}

// Separating-axis test of two oriented rectangles (exact).
inline bool overlap(const Box& a, const Box& b) {
  const auto pa = corners(a), pb = corners(b);
  for (const Box* bx : {&a, &b}) {
    for (double ang : {bx->yaw, bx->yaw + std::numbers::pi / 2}) {
      const double ux = std::cos(ang), uy = std::sin(ang);
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const Point2& p : pa) {
        const double d = p.x * ux + p.y * uy;
        amin = std::min(amin, d);
        amax = std::max(amax, d);
      }
      for (const Point2& p : pb) {
        const double d = p.x * ux + p.y * uy;
        bmin = std::min(bmin, d);
        bmax = std::max(bmax, d);
      }
      if (amax < bmin || bmax < amin) return false;
    }
  }
  return true;
}

inline Box body_box(double x, double y, double yaw, const Footprint& f) {
  const double off = 0.5 * f.length - f.rear_overhang;
  return {x + off * std::cos(yaw), y + off * std::sin(yaw), yaw, f.length, f.width};
}

// Exact test checker: both bodies inside the workspace and overlapping no box (used by the
// IAM tests; the CL-RRT tests use the product's TwoLevelCollisionChecker).
class BoxChecker : public StateValidityChecker {
 public:
  BoxChecker(VehicleParams vp, Workspace ws, std::vector<Box> boxes)
      : vp_(vp), ws_(ws), boxes_(std::move(boxes)) {}
  bool is_valid(const TruckAxleState& s) const override {
    const TrailerAxleState t = to_trailer_axle(s, vp_);
    const Box bodies[2] = {body_box(s.x, s.y, s.beta, vp_.truck),
                           body_box(t.x, t.y, t.delta, vp_.trailer)};
    for (const Box& b : bodies) {
      for (const Point2& p : corners(b))
        if (p.x < ws_.x_min || p.x > ws_.x_max || p.y < ws_.y_min || p.y > ws_.y_max) return false;
      for (const Box& o : boxes_)
        if (overlap(b, o)) return false;
    }
    return true;
  }
  bool is_motion_valid(const TruckAxleState& a, double, const TruckAxleState& b,
                       double) const override {
    // Steps of the planner are <= 0.3 m; check the end and the midpoint.
    TruckAxleState m{0.5 * (a.beta + b.beta), 0.5 * (a.delta + b.delta), 0.5 * (a.x + b.x),
                     0.5 * (a.y + b.y)};
    return is_valid(b) && is_valid(m);
  }

 private:
  VehicleParams vp_;
  Workspace ws_;
  std::vector<Box> boxes_;
};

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

/// An empty yard, 100 m x 40 m, with one slot "a" whose trailer axle stands at (slot_x, 20)
/// facing +x, and the rig at `initial` (trailer-axle form).
inline Scenario open_yard(double slot_x, const TrailerAxleState& initial) {
  Scenario s;
  s.name = "yard";
  s.workspace = {0.0, 0.0, 100.0, 40.0};
  ParkingSlot slot;
  slot.id = "a";
  slot.pose = {slot_x, 20.0, 0.0};
  s.slots.push_back(slot);
  s.target_slot = "a";
  s.initial = initial;
  return s;
}

}  // namespace dockpilot::testing_scenes
