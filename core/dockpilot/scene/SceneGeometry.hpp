#pragma once

#include <array>
#include <vector>

#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// Geometry of a scene in the world frame ENU [m], yaw CCW from +x [rad]: the polygons the
/// renderer draws, the generator places and the validation checks. Exact (no cover, no grid);
/// the planners' fast checks live in core/dockpilot/collision/.

/// Corners of a body footprint, CCW (rear-right, front-right, front-left, rear-left): the body's
/// rear axle at (x, y), heading yaw; the footprint extends rear_overhang behind the axle and
/// length - rear_overhang ahead of it.
std::array<Point2, 4> footprint_corners(double x, double y, double yaw, const Footprint& f);

/// Truck (tractor) footprint at P: along beta from the truck rear axle (to_truck_axle()).
std::array<Point2, 4> truck_corners(const TrailerAxleState& s, const VehicleParams& p);
/// Trailer footprint at P: along delta from the trailer axle.
std::array<Point2, 4> trailer_corners(const TrailerAxleState& s, const VehicleParams& p);

/// Corners of an oriented box, CCW.
std::array<Point2, 4> box_corners(const OrientedBox& b);

/// Slot rectangle, CCW: closed edge back_offset behind the pose, entrance depth - back_offset
/// ahead of it, width across (see ParkingSlot).
std::array<Point2, 4> slot_corners(const ParkingSlot& s);

/// Pose `local` (given in the frame `frame`) expressed in the world frame.
Pose2 compose(const Pose2& frame, const Pose2& local);

/// World polygon of a shape given in the frame `frame` (identity for static obstacles).
std::vector<Point2> shape_polygon(const Shape& shape, const Pose2& frame = {});

/// World pose of a moving object at time t [s]: linear interpolation of the prediction (yaw along
/// the shorter arc), held at the ends; the current pose when there is no prediction.
Pose2 pose_at(const DynamicObstacle& o, double t);

/// Twice the signed area (> 0 for CCW) [m^2].
double signed_area2(const std::vector<Point2>& poly);

/// True when two non-adjacent edges of the closed polygon touch or cross, or two adjacent edges
/// fold back onto each other (zero-length edges count as self-intersection).
bool polygon_self_intersects(const std::vector<Point2>& poly);

/// Point in a simple polygon (boundary counts as inside).
bool point_in_polygon(const Point2& p, const std::vector<Point2>& poly);

/// Smallest distance between two simple polygons, 0 when they overlap (including one lying
/// wholly inside the other) [m].
double polygon_distance(const std::vector<Point2>& a, const std::vector<Point2>& b);

}  // namespace dockpilot
