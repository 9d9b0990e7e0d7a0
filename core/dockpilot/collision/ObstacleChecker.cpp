#include "dockpilot/collision/ObstacleChecker.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "dockpilot/collision/PolygonGeometry.hpp"
#include "dockpilot/scene/SceneGeometry.hpp"

namespace dockpilot {
namespace {

[[noreturn]] void fail(const std::string& pointer, const std::string& why) {
  throw std::invalid_argument(pointer + ": " + why);
}

bool finite_pose(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

/// The shape's vertices, counter-clockwise, in the frame the shape is given in.
std::vector<Point2> vertices_of(const Shape& shape, const std::string& pointer) {
  if (const auto* box = std::get_if<OrientedBox>(&shape)) {
    if (!finite_pose(box->center)) fail(pointer + "/center", "must be finite");
    if (!std::isfinite(box->length) || !(box->length > 0.0))
      fail(pointer + "/length", "must be finite and > 0");
    if (!std::isfinite(box->width) || !(box->width > 0.0))
      fail(pointer + "/width", "must be finite and > 0");
    const OrientedRect r{{box->center.x, box->center.y},
                         std::cos(box->center.yaw),
                         std::sin(box->center.yaw),
                         0.5 * box->length,
                         0.5 * box->width};
    const auto c = r.corners();
    return {c.begin(), c.end()};
  }
  const auto& poly = std::get<Polygon>(shape);
  if (poly.vertices.size() < 3) fail(pointer + "/vertices", "must have at least 3 vertices");
  for (std::size_t i = 0; i < poly.vertices.size(); ++i)
    if (!std::isfinite(poly.vertices[i].x) || !std::isfinite(poly.vertices[i].y))
      fail(pointer + "/vertices/" + std::to_string(i), "must be finite");
  if (!geometry::polygon_is_simple(poly.vertices))
    fail(pointer + "/vertices",
         "polygon must be simple (no self-intersection, no repeated vertex)");
  std::vector<Point2> v = poly.vertices;
  if (geometry::signed_area(v) < 0.0) std::reverse(v.begin(), v.end());
  return v;
}

void validate_safety(const SafetyZones& s) {
  const std::pair<const char*, double> fields[] = {{"pedestrian", s.pedestrian},
                                                   {"bicycle", s.bicycle},
                                                   {"car", s.car},
                                                   {"truck", s.truck},
                                                   {"generic", s.generic},
                                                   {"unpredicted_extra", s.unpredicted_extra}};
  for (const auto& [name, v] : fields)
    if (!std::isfinite(v) || v < 0.0)
      fail(std::string("/safety/") + name, "must be finite and >= 0");
}

/// Exact "distance(body, shape) <= margin"; touching counts.
bool shape_hits(const OrientedRect& body, const std::vector<Point2>& shape, bool convex,
                double margin) {
  const std::array<Point2, 4> c = body.corners();
  return convex ? geometry::convex_polygons_within(c, shape, margin)
                : geometry::polygons_within(c, shape, margin);
}

/// Exact "distance(body, convex shape) <= margin" with the shape's axes precomputed: separating
/// axes first (the rectangle's two, projected in O(1), and the shape's), then, for disjoint
/// shapes closer than the margin on every axis, the exact vertex-edge distance.
bool rect_hits_convex(const OrientedRect& r, const std::vector<Point2>& v,
                      const std::vector<Point2>& axes, const std::vector<double>& amin,
                      const std::vector<double>& amax, double margin) {
  double max_gap = -std::numeric_limits<double>::infinity();
  const double ux = r.cos_yaw, uy = r.sin_yaw;
  for (int a = 0; a < 2; ++a) {
    const double nx = a == 0 ? ux : -uy, ny = a == 0 ? uy : ux;
    const double half = a == 0 ? r.half_length : r.half_width;
    const double rc = r.center.x * nx + r.center.y * ny;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Point2& p : v) {
      const double d = p.x * nx + p.y * ny;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    const double gap = std::max(lo - (rc + half), (rc - half) - hi);
    if (gap > margin) return false;
    max_gap = std::max(max_gap, gap);
  }
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const double nx = axes[k].x, ny = axes[k].y;
    const double rc = r.center.x * nx + r.center.y * ny;
    const double rh =
        r.half_length * std::abs(ux * nx + uy * ny) + r.half_width * std::abs(-uy * nx + ux * ny);
    const double gap = std::max(amin[k] - (rc + rh), (rc - rh) - amax[k]);
    if (gap > margin) return false;
    max_gap = std::max(max_gap, gap);
  }
  if (max_gap <= 0.0) return true;
  const std::array<Point2, 4> c = r.corners();
  const double m_sq = margin * margin;
  const std::size_t n = v.size();
  for (const Point2& p : c)
    for (std::size_t i = 0; i < n; ++i)
      if (geometry::point_segment_distance_sq(p, v[i], v[(i + 1) % n]) <= m_sq) return true;
  for (const Point2& p : v)
    for (std::size_t i = 0; i < 4; ++i)
      if (geometry::point_segment_distance_sq(p, c[i], c[(i + 1) % 4]) <= m_sq) return true;
  return false;
}

/// Convex hull, counter-clockwise (Andrew's monotone chain).
std::vector<Point2> convex_hull(std::vector<Point2> p) {
  std::sort(p.begin(), p.end(), [](const Point2& a, const Point2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  std::vector<Point2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && geometry::cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && geometry::cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace

ObstacleChecker::ObstacleChecker(const std::vector<StaticObstacle>& obstacles,
                                 const std::vector<DynamicObstacle>& dynamic_obstacles,
                                 const SafetyZones& safety)
    : dynamic_source_(dynamic_obstacles) {
  validate_safety(safety);
  static_.reserve(obstacles.size());
  static_boxes_.reserve(obstacles.size());
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const std::string ptr = "/obstacles/" + std::to_string(i) + "/shape";
    StaticShape s;
    s.vertices = vertices_of(obstacles[i].shape, ptr);
    s.convex = geometry::polygon_is_convex(s.vertices);
    s.margin = safety.margin(obstacles[i].type);
    s.hull = s.convex ? s.vertices : convex_hull(s.vertices);
    {
      const std::size_t n = s.hull.size();
      for (std::size_t k = 0; k < n; ++k) {
        const Point2& a = s.hull[k];
        const Point2& b = s.hull[(k + 1) % n];
        const double len = std::hypot(b.x - a.x, b.y - a.y);
        if (len == 0.0) continue;
        const Point2 axis{-(b.y - a.y) / len, (b.x - a.x) / len};
        bool seen = false;
        for (const Point2& q : s.axes) seen = seen || std::abs(q.x * axis.y - q.y * axis.x) < 1e-12;
        if (seen) continue;
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const Point2& p : s.hull) {
          lo = std::min(lo, p.x * axis.x + p.y * axis.y);
          hi = std::max(hi, p.x * axis.x + p.y * axis.y);
        }
        s.axes.push_back(axis);
        s.axis_min.push_back(lo);
        s.axis_max.push_back(hi);
      }
    }
    {
      const Aabb b = aabb_of(s.vertices.data(), static_cast<int>(s.vertices.size()));
      s.centre = {0.5 * (b.min_x + b.max_x), 0.5 * (b.min_y + b.max_y)};
      for (const Point2& p : s.vertices)
        s.radius = std::max(s.radius, std::hypot(p.x - s.centre.x, p.y - s.centre.y));
      s.radius += s.margin;
    }
    static_boxes_.push_back(
        aabb_of(s.vertices.data(), static_cast<int>(s.vertices.size())).grown(s.margin));
    static_.push_back(std::move(s));
  }
  dynamic_.reserve(dynamic_source_.size());
  for (std::size_t i = 0; i < dynamic_source_.size(); ++i) {
    const DynamicObstacle& o = dynamic_source_[i];
    const std::string ptr = "/dynamic_obstacles/" + std::to_string(i);
    MovingShape m;
    m.source = i;
    m.local = vertices_of(o.shape, ptr + "/shape");
    m.convex = geometry::polygon_is_convex(m.local);
    m.margin = safety.margin(o.type) + (o.prediction.empty() ? safety.unpredicted_extra : 0.0);
    for (const Point2& v : m.local) m.radius = std::max(m.radius, std::hypot(v.x, v.y));
    if (!finite_pose(o.pose)) fail(ptr + "/pose", "must be finite");
    for (std::size_t k = 0; k < o.prediction.size(); ++k) {
      const TimedPose& tp = o.prediction[k];
      const std::string pk = ptr + "/prediction/" + std::to_string(k);
      if (!std::isfinite(tp.t)) fail(pk + "/t", "must be finite");
      if (!finite_pose(tp.pose)) fail(pk + "/pose", "must be finite");
      if (k > 0) {
        const TimedPose& prev = o.prediction[k - 1];
        if (!(tp.t > prev.t)) fail(pk + "/t", "must be greater than the previous time stamp");
        const double dt = tp.t - prev.t;
        const double reach = std::hypot(tp.pose.x - prev.pose.x, tp.pose.y - prev.pose.y) +
                             std::abs(wrap_angle(tp.pose.yaw - prev.pose.yaw)) * m.radius;
        max_speed_ = std::max(max_speed_, reach / dt);
      }
    }
    dynamic_.push_back(std::move(m));
  }
}

bool ObstacleChecker::static_collides(const BodyRects& bodies, double inflation) const {
  const Aabb tb = bodies.truck.aabb().grown(inflation);
  const Aabb rb = bodies.trailer.aabb().grown(inflation);
  const std::size_t n = static_boxes_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Aabb& ob = static_boxes_[i];
    const bool t_hit = tb.overlaps(ob);
    const bool r_hit = rb.overlaps(ob);
    if (!t_hit && !r_hit) continue;
    const StaticShape& s = static_[i];
    const double m = s.margin + inflation;
    // Cheap necessary test: the grown bounding circle against each body's own axes (the
    // bodies' boxes are loose when they lie diagonally).
    auto circle_near = [&](const OrientedRect& r) {
      const double dx = s.centre.x - r.center.x, dy = s.centre.y - r.center.y;
      const double reach = s.radius + inflation;
      return std::abs(dx * r.cos_yaw + dy * r.sin_yaw) <= r.half_length + reach &&
             std::abs(-dx * r.sin_yaw + dy * r.cos_yaw) <= r.half_width + reach;
    };
    const bool t_near = t_hit && circle_near(bodies.truck);
    const bool r_near = r_hit && circle_near(bodies.trailer);
    // Convex: the hull test is exact. Non-convex: it is necessary; the exact test follows.
    if (t_near && rect_hits_convex(bodies.truck, s.hull, s.axes, s.axis_min, s.axis_max, m) &&
        (s.convex || shape_hits(bodies.truck, s.vertices, false, m)))
      return true;
    if (r_near && rect_hits_convex(bodies.trailer, s.hull, s.axes, s.axis_min, s.axis_max, m) &&
        (s.convex || shape_hits(bodies.trailer, s.vertices, false, m)))
      return true;
  }
  return false;
}

bool ObstacleChecker::dynamic_collides(const BodyRects& bodies, double t, double inflation) const {
  if (dynamic_.empty()) return false;
  if (!std::isfinite(t)) return true;  // no time, no answer: refuse rather than guess
  const Aabb tb = bodies.truck.aabb().grown(inflation);
  const Aabb rb = bodies.trailer.aabb().grown(inflation);
  std::vector<Point2> world;
  for (const MovingShape& m : dynamic_) {
    const Pose2 p = pose_at(dynamic_source_[m.source], t);
    const double m_total = m.margin + inflation;
    const double reach = m.radius + m.margin;
    const Aabb disc{p.x - reach, p.y - reach, p.x + reach, p.y + reach};
    const bool t_near = tb.overlaps(disc);
    const bool r_near = rb.overlaps(disc);
    if (!t_near && !r_near) continue;
    const double c = std::cos(p.yaw), s = std::sin(p.yaw);
    world.resize(m.local.size());
    for (std::size_t k = 0; k < m.local.size(); ++k)
      world[k] = {p.x + c * m.local[k].x - s * m.local[k].y,
                  p.y + s * m.local[k].x + c * m.local[k].y};
    if (t_near && shape_hits(bodies.truck, world, m.convex, m_total)) return true;
    if (r_near && shape_hits(bodies.trailer, world, m.convex, m_total)) return true;
  }
  return false;
}

}  // namespace dockpilot
