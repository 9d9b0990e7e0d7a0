#pragma once

#include <algorithm>

#include "dockpilot/model/TruckTrailerState.hpp"

namespace dockpilot {

/// Axis-aligned bounding box in the world frame [m], closed: [min_x, max_x] x [min_y, max_y].
struct Aabb {
  double min_x = 0.0, min_y = 0.0, max_x = 0.0, max_y = 0.0;

  /// Closed overlap test [41]: boxes that only touch do overlap (conservative).
  bool overlaps(const Aabb& o) const {
    return !(max_x < o.min_x || o.max_x < min_x || max_y < o.min_y || o.max_y < min_y);
  }
  /// Grown by d [m] on every side.
  Aabb grown(double d) const { return {min_x - d, min_y - d, max_x + d, max_y + d}; }
  /// Smallest box holding both.
  Aabb merged(const Aabb& o) const {
    return {std::min(min_x, o.min_x), std::min(min_y, o.min_y), std::max(max_x, o.max_x),
            std::max(max_y, o.max_y)};
  }
  bool contains(const Aabb& o) const {
    return o.min_x >= min_x && o.max_x <= max_x && o.min_y >= min_y && o.max_y <= max_y;
  }
};

/// Bounding box of n >= 1 points.
inline Aabb aabb_of(const Point2* p, int n) {
  Aabb b{p[0].x, p[0].y, p[0].x, p[0].y};
  for (int i = 1; i < n; ++i) {
    b.min_x = std::min(b.min_x, p[i].x);
    b.max_x = std::max(b.max_x, p[i].x);
    b.min_y = std::min(b.min_y, p[i].y);
    b.max_y = std::max(b.max_y, p[i].y);
  }
  return b;
}

}  // namespace dockpilot
