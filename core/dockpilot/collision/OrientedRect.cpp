#include "dockpilot/collision/OrientedRect.hpp"

#include <cmath>

namespace dockpilot {

std::array<Point2, 4> OrientedRect::corners() const {
  const double lx = half_length * cos_yaw, ly = half_length * sin_yaw;
  const double wx = -half_width * sin_yaw, wy = half_width * cos_yaw;
  return {Point2{center.x - lx - wx, center.y - ly - wy},
          Point2{center.x + lx - wx, center.y + ly - wy},
          Point2{center.x + lx + wx, center.y + ly + wy},
          Point2{center.x - lx + wx, center.y - ly + wy}};
}

Aabb OrientedRect::aabb() const {
  const double ac = std::abs(cos_yaw), as = std::abs(sin_yaw);
  const double ex = half_length * ac + half_width * as;
  const double ey = half_length * as + half_width * ac;
  return {center.x - ex, center.y - ey, center.x + ex, center.y + ey};
}

OrientedRect OrientedRect::grown(double d) const {
  OrientedRect r = *this;
  r.half_length += d;
  r.half_width += d;
  return r;
}

}  // namespace dockpilot
