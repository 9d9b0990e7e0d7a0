#pragma once

#include <array>

#include "dockpilot/collision/Aabb.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"

namespace dockpilot {

/// A posed rectangle in the world frame: centre [m], unit heading (cos, sin) of its length axis
/// (yaw CCW from +x), half length along the heading and half width across it [m]. Closed set.
struct OrientedRect {
  Point2 center;
  double cos_yaw = 1.0;
  double sin_yaw = 0.0;
  double half_length = 0.0;
  double half_width = 0.0;

  /// Corners counter-clockwise: rear-right, front-right, front-left, rear-left.
  std::array<Point2, 4> corners() const;
  /// Tight axis-aligned box: half extents hl |cos| + hw |sin| and hl |sin| + hw |cos|.
  Aabb aabb() const;
  /// The same rectangle dilated to its bounding rectangle with half extents grown by d [m]
  /// (a superset of the Minkowski sum with a disc of radius d).
  OrientedRect grown(double d) const;
};

}  // namespace dockpilot
