#pragma once

#include <array>
#include <vector>

#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// Brute-force exact collision reference, for tests and for measuring the false positives of
/// TwoLevelCollisionChecker's level 1. Slow on purpose and written independently of the checker
/// (no circle cover, no integral image, no separating-axis shortcut for obstacles): the footprint
/// rectangles are intersected with the closed square of every occupied cell inside their bounding
/// box, and their exact distance to every obstacle polygon is compared with its safety margin.
/// Closed sets: touching counts as a collision.
class ExactCollisionReference {
 public:
  /// Keeps a copy of the scenario; assumes it is valid (TwoLevelCollisionChecker validates).
  explicit ExactCollisionReference(const Scenario& scenario);

  /// Footprint corners from the model's own conversion to_trailer_axle (3.1).
  std::array<Point2, 4> truck_corners(const TruckAxleState& s) const;
  std::array<Point2, 4> trailer_corners(const TruckAxleState& s) const;

  /// Some corner outside the closed workspace.
  bool outside_workspace(const TruckAxleState& s) const;
  /// Some footprint rectangle meets the closed square of an occupied cell.
  bool grid_collides(const TruckAxleState& s) const;
  /// Some footprint rectangle lies within its margin of a static obstacle.
  bool static_collides(const TruckAxleState& s) const;
  /// Some footprint rectangle lies within its margin of a moving object at time t [s].
  bool dynamic_collides(const TruckAxleState& s, double t) const;

  /// outside_workspace || grid_collides || static_collides.
  bool exact_collides(const TruckAxleState& s) const;
  /// Smallest exact distance [m] of the truck or trailer footprint to a static obstacle's own
  /// shape (not its safety zone), 0 on contact, +infinity without static obstacles.
  double static_clearance(const TruckAxleState& s) const;

  /// exact_collides || dynamic_collides(s, t).
  bool exact_collides_at(const TruckAxleState& s, double t) const;

  /// Exact distance between two simple polygons [m], 0 when they overlap (boundaries meet or
  /// one contains the other).
  static double polygon_distance(const std::vector<Point2>& a, const std::vector<Point2>& b);

 private:
  bool rect_hits_grid(const std::array<Point2, 4>& r) const;

  Scenario scenario_;
  std::vector<std::vector<int>> occupied_columns_;  // per grid row, sorted
  std::vector<std::vector<Point2>> static_polygons_;
};

}  // namespace dockpilot
