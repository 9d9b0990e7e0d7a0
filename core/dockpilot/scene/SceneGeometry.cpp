#include "dockpilot/scene/SceneGeometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dockpilot {

namespace {

double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

bool on_segment(const Point2& p, const Point2& a, const Point2& b) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

int sign(double v) {
  return (v > 0.0) - (v < 0.0);
}

/// Closed segments ab and cd share at least one point.
bool segments_touch(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  const int d1 = sign(cross(c, d, a)), d2 = sign(cross(c, d, b));
  const int d3 = sign(cross(a, b, c)), d4 = sign(cross(a, b, d));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  if (d1 == 0 && on_segment(a, c, d)) return true;
  if (d2 == 0 && on_segment(b, c, d)) return true;
  if (d3 == 0 && on_segment(c, a, b)) return true;
  if (d4 == 0 && on_segment(d, a, b)) return true;
  return false;
}

double point_segment_distance(const Point2& p, const Point2& a, const Point2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0.0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

}  // namespace

std::array<Point2, 4> footprint_corners(double x, double y, double yaw, const Footprint& f) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double back = -f.rear_overhang, front = f.length - f.rear_overhang, half = 0.5 * f.width;
  auto at = [&](double u, double v) { return Point2{x + c * u - s * v, y + s * u + c * v}; };
  return {at(back, -half), at(front, -half), at(front, half), at(back, half)};
}

std::array<Point2, 4> truck_corners(const TrailerAxleState& s, const VehicleParams& p) {
  const TruckAxleState t = to_truck_axle(s, p);
  return footprint_corners(t.x, t.y, t.beta, p.truck);
}

std::array<Point2, 4> trailer_corners(const TrailerAxleState& s, const VehicleParams& p) {
  return footprint_corners(s.x, s.y, s.delta, p.trailer);
}

std::array<Point2, 4> box_corners(const OrientedBox& b) {
  return footprint_corners(b.center.x, b.center.y, b.center.yaw,
                           Footprint{b.length, b.width, 0.5 * b.length});
}

std::array<Point2, 4> slot_corners(const ParkingSlot& s) {
  return footprint_corners(s.pose.x, s.pose.y, s.pose.yaw,
                           Footprint{s.depth, s.width, s.back_offset});
}

Pose2 compose(const Pose2& frame, const Pose2& local) {
  const double c = std::cos(frame.yaw), s = std::sin(frame.yaw);
  return {frame.x + c * local.x - s * local.y, frame.y + s * local.x + c * local.y,
          frame.yaw + local.yaw};
}

std::vector<Point2> shape_polygon(const Shape& shape, const Pose2& frame) {
  std::vector<Point2> local;
  if (const auto* b = std::get_if<OrientedBox>(&shape)) {
    const auto c = box_corners(*b);
    local.assign(c.begin(), c.end());
  } else {
    local = std::get<Polygon>(shape).vertices;
  }
  for (auto& p : local) {
    const Pose2 w = compose(frame, Pose2{p.x, p.y, 0.0});
    p = {w.x, w.y};
  }
  return local;
}

Pose2 pose_at(const DynamicObstacle& o, double t) {
  const auto& pr = o.prediction;
  if (pr.empty()) return o.pose;
  if (t <= pr.front().t) return pr.front().pose;
  if (t >= pr.back().t) return pr.back().pose;
  const auto it = std::upper_bound(pr.begin(), pr.end(), t,
                                   [](double v, const TimedPose& p) { return v < p.t; });
  const TimedPose& b = *it;
  const TimedPose& a = *(it - 1);
  const double w = (t - a.t) / (b.t - a.t);
  const double dyaw = wrap_angle(b.pose.yaw - a.pose.yaw);
  return {a.pose.x + w * (b.pose.x - a.pose.x), a.pose.y + w * (b.pose.y - a.pose.y),
          a.pose.yaw + w * dyaw};
}

double signed_area2(const std::vector<Point2>& poly) {
  double a = 0.0;
  for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
    const Point2& p = poly[i];
    const Point2& q = poly[(i + 1) % n];
    a += p.x * q.y - q.x * p.y;
  }
  return a;
}

bool polygon_self_intersects(const std::vector<Point2>& poly) {
  const std::size_t n = poly.size();
  if (n < 3) return true;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = poly[i];
    const Point2& b = poly[(i + 1) % n];
    if (a.x == b.x && a.y == b.y) return true;
    for (std::size_t j = i + 1; j < n; ++j) {
      const Point2& c = poly[j];
      const Point2& d = poly[(j + 1) % n];
      const bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
      if (adjacent) {
        // Adjacent edges share one vertex; they must not overlap beyond it (fold back).
        const Point2& shared = (j == i + 1) ? b : a;
        const Point2& p = (j == i + 1) ? a : b;
        const Point2& q = (j == i + 1) ? d : c;
        if (cross(shared, p, q) == 0.0 &&
            (p.x - shared.x) * (q.x - shared.x) + (p.y - shared.y) * (q.y - shared.y) > 0.0) {
          return true;
        }
        continue;
      }
      if (segments_touch(a, b, c, d)) return true;
    }
  }
  return false;
}

bool point_in_polygon(const Point2& p, const std::vector<Point2>& poly) {
  bool inside = false;
  for (std::size_t i = 0, n = poly.size(), j = n - 1; i < n; j = i++) {
    const Point2& a = poly[i];
    const Point2& b = poly[j];
    if (cross(a, b, p) == 0.0 && on_segment(p, a, b)) return true;
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) {
      inside = !inside;
    }
  }
  return inside;
}

double polygon_distance(const std::vector<Point2>& a, const std::vector<Point2>& b) {
  if (a.empty() || b.empty()) return std::numeric_limits<double>::infinity();
  // One wholly inside the other: edge tests alone would miss it.
  if (point_in_polygon(a.front(), b) || point_in_polygon(b.front(), a)) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, n = a.size(); i < n; ++i) {
    const Point2& p = a[i];
    const Point2& q = a[(i + 1) % n];
    for (std::size_t j = 0, m = b.size(); j < m; ++j) {
      const Point2& r = b[j];
      const Point2& s = b[(j + 1) % m];
      if (segments_touch(p, q, r, s)) return 0.0;
      d = std::min({d, point_segment_distance(p, r, s), point_segment_distance(q, r, s),
                    point_segment_distance(r, p, q), point_segment_distance(s, p, q)});
    }
  }
  return d;
}

}  // namespace dockpilot
