#pragma once

#include <vector>

#include "dockpilot/collision/Aabb.hpp"
#include "dockpilot/collision/VehicleFootprint.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// Level 2 of the two-level collision check (thesis 4.4, Figure 4.11): the obstacles, each grown
/// by the safety zone of its type (SafetyZones::margin). A body collides with an obstacle when
/// their distance is <= the margin, i.e. the body meets the Minkowski sum of the shape and a disc
/// of that radius; touching counts. Cascade per obstacle: bounding boxes first [41] (the grown
/// obstacle's box against the body's box); then the exact test, separating axes plus vertex-edge
/// distances for convex shapes, and for non-convex polygons edge-pair distances plus containment
/// both ways (one shape wholly inside the other is caught). Exact up to floating-point rounding.
///
/// Moving objects are checked at a time stamp: the shape is placed at pose_at(o, t)
/// (scene/SceneGeometry.hpp); an object without a prediction stays at its current pose and its
/// margin grows by SafetyZones::unpredicted_extra.
class ObstacleChecker {
 public:
  /// Throws std::invalid_argument naming the field (JSON pointer into the scenario) when a shape
  /// is degenerate (box size <= 0, polygon not simple), a coordinate is not finite, a safety
  /// margin is negative, or prediction time stamps are not strictly increasing.
  ObstacleChecker(const std::vector<StaticObstacle>& obstacles,
                  const std::vector<DynamicObstacle>& dynamic_obstacles, const SafetyZones& safety);

  /// Static obstacles against both bodies, each body grown by `inflation` [m].
  bool static_collides(const BodyRects& bodies, double inflation = 0.0) const;
  /// Moving objects at time t [s] against both bodies grown by `inflation` [m].
  bool dynamic_collides(const BodyRects& bodies, double t, double inflation = 0.0) const;

  /// [m/s] upper bound on the speed of any point of any moving object along its prediction
  /// (translation plus yaw rate times the shape's radius about its reference point); 0 if none.
  double max_dynamic_speed() const { return max_speed_; }
  std::size_t static_count() const { return static_.size(); }
  std::size_t dynamic_count() const { return dynamic_.size(); }

 private:
  struct StaticShape {
    std::vector<Point2> vertices;  // world frame, counter-clockwise
    bool convex = true;
    double margin = 0.0;
    // Convex hull (the shape itself when convex), its unit edge normals (parallel ones once)
    // and its extent along each: the exact test for a convex shape, a necessary one otherwise.
    std::vector<Point2> hull;
    Point2 centre;        // of the bounding box
    double radius = 0.0;  // [m] bounding circle about centre, grown by the margin
    std::vector<Point2> axes;
    std::vector<double> axis_min, axis_max;
  };
  struct MovingShape {
    std::size_t source = 0;     // index into dynamic_source_
    std::vector<Point2> local;  // object frame
    bool convex = true;
    double margin = 0.0;
    double radius = 0.0;  // [m] farthest vertex from the reference point
  };

  std::vector<Aabb> static_boxes_;  // grown by the margin; contiguous for the first pass
  std::vector<StaticShape> static_;
  std::vector<DynamicObstacle> dynamic_source_;
  std::vector<MovingShape> dynamic_;
  double max_speed_ = 0.0;
};

}  // namespace dockpilot
