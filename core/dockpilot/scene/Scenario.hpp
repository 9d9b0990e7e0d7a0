#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"

namespace dockpilot {

/// Pose in the world frame ENU: position [m], yaw CCW from +x [rad].
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// Axis-aligned workspace bounds [m].
struct Workspace {
  double x_min = 0.0, y_min = 0.0, x_max = 0.0, y_max = 0.0;
};

/// Occupancy grid, ROS map convention: cell (col, row) covers
/// [origin_x + col*res, origin_x + (col+1)*res) x [origin_y + row*res, ...); row 0 is the
/// bottom row (lowest y). cells is row-major, non-zero = occupied.
struct OccupancyGrid {
  double origin_x = 0.0;    ///< [m]
  double origin_y = 0.0;    ///< [m]
  double resolution = 0.1;  ///< [m] cell edge
  int width = 0;            ///< cells along x
  int height = 0;           ///< cells along y
  std::vector<std::uint8_t> cells;

  bool occupied(int col, int row) const {
    return cells[static_cast<std::size_t>(row) * width + col] != 0;
  }
};

enum class ObstacleType { Pedestrian, Bicycle, Car, Truck, Generic };

/// Oriented box: centre pose and full length (along yaw) and width [m].
struct OrientedBox {
  Pose2 center;
  double length = 0.0;
  double width = 0.0;
};

/// Simple polygon, counter-clockwise, not self-intersecting, at least 3 vertices.
struct Polygon {
  std::vector<Point2> vertices;
};

using Shape = std::variant<OrientedBox, Polygon>;

/// Effective safety zone per obstacle type [m]: the obstacle shape is grown by this margin
/// before collision checking. The more vulnerable the road user, the wider the zone.
struct SafetyZones {
  double pedestrian = 1.5;
  double bicycle = 1.2;
  double car = 0.8;
  double truck = 0.5;
  double generic = 0.3;
  double unpredicted_extra = 1.0;  ///< added for a moving object without a predicted trajectory

  double margin(ObstacleType t) const {
    switch (t) {
      case ObstacleType::Pedestrian:
        return pedestrian;
      case ObstacleType::Bicycle:
        return bicycle;
      case ObstacleType::Car:
        return car;
      case ObstacleType::Truck:
        return truck;
      case ObstacleType::Generic:
        return generic;
    }
    return generic;
  }
};

/// Static obstacle; shape in world coordinates.
struct StaticObstacle {
  std::string id;
  ObstacleType type = ObstacleType::Generic;
  Shape shape;
};

/// Pose of a moving object at time t [s] (time since the start of the scenario / plan).
struct TimedPose {
  double t = 0.0;
  Pose2 pose;
};

/// Moving object. `shape` is given in the object's own frame (origin at its reference point,
/// x along its heading); its world pose at time t is interpolated from `prediction` (held at the
/// ends). Without a prediction the object stays at `pose` and gets SafetyZones::unpredicted_extra.
struct DynamicObstacle {
  std::string id;
  ObstacleType type = ObstacleType::Car;
  Shape shape;
  Pose2 pose;                         ///< current pose
  std::vector<TimedPose> prediction;  ///< strictly increasing t; may be empty
};

/// Parking slot: the final pose of the trailer axle (x, y) and trailer heading delta = yaw (the
/// truck is aligned, beta = delta). The slot rectangle is w_park wide and h_park deep, extending
/// from the slot entrance to the dock; `pose` lies on its centre line. The trailer is reversed in,
/// so yaw points from the dock (closed end) out towards the entrance: the closed edge lies
/// back_offset behind the pose (against yaw), the entrance depth - back_offset ahead of it
/// (slot_corners() in scene/SceneGeometry.hpp).
struct ParkingSlot {
  std::string id;
  Pose2 pose;
  double width = 3.5;                   ///< [m] w_park
  double depth = 18.0;                  ///< [m] h_park
  std::vector<std::string> neighbours;  ///< ids of the adjacent slots of a docking row
  /// [m] from the pose back to the closed (dock) edge; default: trailer rear overhang 3.1 m plus
  /// 0.5 m to the dock. (Last member, so that aggregate initialisers written before it existed
  /// keep their meaning.)
  double back_offset = 3.6;
};

enum class Layout { Docking, ConstructionSite, Maze, Custom };

/// What a generated test scene is meant to be (the hard set, tests/data/scenarios/hard): whether
/// a collision-free plan into the target slot exists, and why or why not. Informative for
/// planners; the benchmarks compare their outcome with it.
struct ScenarioExpectation {
  bool feasible = true;
  std::string why;   ///< one sentence: what makes the scene hard, or what blocks it
  std::string kind;  ///< scene family, e.g. "funnel", "narrow_slot", "walled_slot"
  /// A feasible scene whose reference path (hard/certificates/<case>.json) passed the exact
  /// check when it was generated; absent for infeasible scenes.
  std::optional<bool> certified;
};

/// A parking scene: everything a planner needs besides its own parameters.
struct Scenario {
  std::string name;
  Layout layout = Layout::Custom;
  Workspace workspace;
  std::optional<OccupancyGrid> grid;
  std::vector<StaticObstacle> obstacles;
  std::vector<DynamicObstacle> dynamic_obstacles;
  std::vector<ParkingSlot> slots;
  std::string target_slot;   ///< id of the slot to park in
  TrailerAxleState initial;  ///< initial truck-trailer configuration P
  SafetyZones safety;
  VehicleParams vehicle;  ///< the vehicle the scene is planned for
  /// Test scenes only; absent in operational scenes (and in the standard set).
  std::optional<ScenarioExpectation> expected;
};

}  // namespace dockpilot
