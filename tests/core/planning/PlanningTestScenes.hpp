#pragma once
// Small hand-made scenes and an exact oriented-box checker for the planner tests, used until
// the scenario set and the two-level checker are available on main.

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "collision/StateValidityChecker.hpp"
#include "model/TruckTrailerState.hpp"
#include "model/VehicleParams.hpp"
#include "scene/Scenario.hpp"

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

// Exact checker: both bodies inside the workspace and overlapping no box.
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

// A docking row: slot in the middle of the bottom wall, trailers parked in both neighbours.
struct DockScene {
  VehicleParams vp;
  Workspace ws{0.0, 0.0, 90.0, 50.0};
  TrailerAxleState slot{std::numbers::pi / 2, std::numbers::pi / 2, 45.0, 6.0};
  std::vector<Box> boxes{
      {45.0 - 4.2, 11.0, std::numbers::pi / 2, 16.6, 2.6},  // parked trailer left
      {45.0 + 4.2, 11.0, std::numbers::pi / 2, 16.6, 2.6},  // parked trailer right
  };
};

inline TrailerAxleState aligned(double x, double y, double yaw) {
  return {yaw, yaw, x, y};
}

}  // namespace dockpilot::testing_scenes
