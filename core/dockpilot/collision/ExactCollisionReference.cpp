#include "dockpilot/collision/ExactCollisionReference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dockpilot/scene/SceneGeometry.hpp"

namespace dockpilot {
namespace {

// --- Minimal geometry, deliberately not shared with PolygonGeometry. ---

double orient(const Point2& a, const Point2& b, const Point2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

double dist_point_segment(const Point2& p, const Point2& a, const Point2& b) {
  const double vx = b.x - a.x, vy = b.y - a.y;
  const double l2 = vx * vx + vy * vy;
  double t = l2 == 0.0 ? 0.0 : ((p.x - a.x) * vx + (p.y - a.y) * vy) / l2;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return std::hypot(p.x - (a.x + t * vx), p.y - (a.y + t * vy));
}

/// Closed segments share a point: parametric solution, collinear case by projection.
bool segments_meet(const Point2& p, const Point2& p2, const Point2& q, const Point2& q2) {
  const double rx = p2.x - p.x, ry = p2.y - p.y, sx = q2.x - q.x, sy = q2.y - q.y;
  const double den = rx * sy - ry * sx;
  const double qpx = q.x - p.x, qpy = q.y - p.y;
  if (den != 0.0) {
    const double t = (qpx * sy - qpy * sx) / den;
    const double u = (qpx * ry - qpy * rx) / den;
    return t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0;
  }
  if (qpx * ry - qpy * rx != 0.0) return false;  // parallel, not collinear
  const double rr = rx * rx + ry * ry;
  if (rr == 0.0) return dist_point_segment(p, q, q2) == 0.0;
  const double t0 = (qpx * rx + qpy * ry) / rr;
  const double t1 = t0 + (sx * rx + sy * ry) / rr;
  return std::max(t0, t1) >= 0.0 && std::min(t0, t1) <= 1.0;
}

/// Winding number of the polygon around p (non-zero = inside; boundary undefined).
int winding(const Point2& p, const std::vector<Point2>& poly) {
  int w = 0;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = poly[i];
    const Point2& b = poly[(i + 1) % n];
    if (a.y <= p.y) {
      if (b.y > p.y && orient(a, b, p) > 0.0) ++w;
    } else if (b.y <= p.y && orient(a, b, p) < 0.0) {
      --w;
    }
  }
  return w;
}

std::vector<Point2> reference_polygon(const Shape& shape) {
  if (const auto* box = std::get_if<OrientedBox>(&shape)) {
    const double c = std::cos(box->center.yaw), s = std::sin(box->center.yaw);
    const double hl = 0.5 * box->length, hw = 0.5 * box->width;
    std::vector<Point2> v;
    for (const auto& [lx, ly] : {std::pair{hl, hw}, {-hl, hw}, {-hl, -hw}, {hl, -hw}})
      v.push_back({box->center.x + c * lx - s * ly, box->center.y + s * lx + c * ly});
    return v;
  }
  return std::get<Polygon>(shape).vertices;
}


std::vector<Point2> as_vector(const std::array<Point2, 4>& r) {
  return {r.begin(), r.end()};
}

}  // namespace

double ExactCollisionReference::polygon_distance(const std::vector<Point2>& a,
                                                 const std::vector<Point2>& b) {
  const std::size_t na = a.size(), nb = b.size();
  for (std::size_t i = 0; i < na; ++i)
    for (std::size_t j = 0; j < nb; ++j)
      if (segments_meet(a[i], a[(i + 1) % na], b[j], b[(j + 1) % nb])) return 0.0;
  if (winding(a[0], b) != 0 || winding(b[0], a) != 0) return 0.0;
  // Disjoint: the closest pair of points has a vertex of one polygon at one end.
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < na; ++i)
    for (std::size_t j = 0; j < nb; ++j) {
      d = std::min(d, dist_point_segment(a[i], b[j], b[(j + 1) % nb]));
      d = std::min(d, dist_point_segment(b[j], a[i], a[(i + 1) % na]));
    }
  return d;
}

ExactCollisionReference::ExactCollisionReference(const Scenario& scenario) : scenario_(scenario) {
  if (scenario_.grid) {
    const OccupancyGrid& g = *scenario_.grid;
    occupied_columns_.resize(static_cast<std::size_t>(g.height));
    for (int r = 0; r < g.height; ++r)
      for (int c = 0; c < g.width; ++c)
        if (g.occupied(c, r)) occupied_columns_[r].push_back(c);
  }
  for (const StaticObstacle& o : scenario_.obstacles)
    static_polygons_.push_back(reference_polygon(o.shape));
}

std::array<Point2, 4> ExactCollisionReference::truck_corners(const TruckAxleState& s) const {
  return footprint_corners(s.x, s.y, s.beta, scenario_.vehicle.truck);
}

std::array<Point2, 4> ExactCollisionReference::trailer_corners(const TruckAxleState& s) const {
  const TrailerAxleState t = to_trailer_axle(s, scenario_.vehicle);
  return footprint_corners(t.x, t.y, t.delta, scenario_.vehicle.trailer);
}

double ExactCollisionReference::static_clearance(const TruckAxleState& s) const {
  const auto t = truck_corners(s), r = trailer_corners(s);
  const std::vector<Point2> truck(t.begin(), t.end()), trailer(r.begin(), r.end());
  double d = std::numeric_limits<double>::infinity();
  for (const auto& o : static_polygons_)
    d = std::min({d, polygon_distance(truck, o), polygon_distance(trailer, o)});
  return d;
}

bool ExactCollisionReference::outside_workspace(const TruckAxleState& s) const {
  const Workspace& w = scenario_.workspace;
  for (const auto& corners : {truck_corners(s), trailer_corners(s)})
    for (const Point2& p : corners)
      if (!(p.x >= w.x_min && p.x <= w.x_max && p.y >= w.y_min && p.y <= w.y_max)) return true;
  return false;
}

bool ExactCollisionReference::rect_hits_grid(const std::array<Point2, 4>& r) const {
  const OccupancyGrid& g = *scenario_.grid;
  double x0 = r[0].x, x1 = r[0].x, y0 = r[0].y, y1 = r[0].y;
  for (const Point2& p : r) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  // Every cell whose square could meet the box, with one cell to spare on each side.
  const int c0 = std::max(0, static_cast<int>(std::floor((x0 - g.origin_x) / g.resolution)) - 1);
  const int c1 =
      std::min(g.width - 1, static_cast<int>(std::floor((x1 - g.origin_x) / g.resolution)) + 1);
  const int r0 = std::max(0, static_cast<int>(std::floor((y0 - g.origin_y) / g.resolution)) - 1);
  const int r1 =
      std::min(g.height - 1, static_cast<int>(std::floor((y1 - g.origin_y) / g.resolution)) + 1);
  if (c0 > c1 || r0 > r1) return false;
  // Rectangle frame: centre, unit axes, half extents.
  const double cx = 0.25 * (r[0].x + r[1].x + r[2].x + r[3].x);
  const double cy = 0.25 * (r[0].y + r[1].y + r[2].y + r[3].y);
  const double lx = r[1].x - r[0].x, ly = r[1].y - r[0].y, wx = r[3].x - r[0].x,
               wy = r[3].y - r[0].y;
  const double l = std::hypot(lx, ly), w = std::hypot(wx, wy);
  const double ux = lx / l, uy = ly / l, nx = wx / w, ny = wy / w;
  const double hl = 0.5 * l, hw = 0.5 * w, hc = 0.5 * g.resolution;
  for (int row = r0; row <= r1; ++row) {
    const auto& cols = occupied_columns_[row];
    for (auto it = std::lower_bound(cols.begin(), cols.end(), c0); it != cols.end() && *it <= c1;
         ++it) {
      // Separating axes of a rectangle and an axis-aligned square: x, y, u, n (closed sets).
      const double sx = g.origin_x + (*it + 0.5) * g.resolution;
      const double sy = g.origin_y + (row + 0.5) * g.resolution;
      if (std::abs(sx - cx) > hc + hl * std::abs(ux) + hw * std::abs(nx)) continue;
      if (std::abs(sy - cy) > hc + hl * std::abs(uy) + hw * std::abs(ny)) continue;
      const double dx = sx - cx, dy = sy - cy;
      if (std::abs(dx * ux + dy * uy) > hl + hc * (std::abs(ux) + std::abs(uy))) continue;
      if (std::abs(dx * nx + dy * ny) > hw + hc * (std::abs(nx) + std::abs(ny))) continue;
      return true;
    }
  }
  return false;
}

bool ExactCollisionReference::grid_collides(const TruckAxleState& s) const {
  if (!scenario_.grid) return false;
  return rect_hits_grid(truck_corners(s)) || rect_hits_grid(trailer_corners(s));
}

bool ExactCollisionReference::static_collides(const TruckAxleState& s) const {
  const auto truck = as_vector(truck_corners(s));
  const auto trailer = as_vector(trailer_corners(s));
  for (std::size_t i = 0; i < static_polygons_.size(); ++i) {
    const double m = scenario_.safety.margin(scenario_.obstacles[i].type);
    if (polygon_distance(truck, static_polygons_[i]) <= m) return true;
    if (polygon_distance(trailer, static_polygons_[i]) <= m) return true;
  }
  return false;
}

bool ExactCollisionReference::dynamic_collides(const TruckAxleState& s, double t) const {
  const auto truck = as_vector(truck_corners(s));
  const auto trailer = as_vector(trailer_corners(s));
  for (const DynamicObstacle& o : scenario_.dynamic_obstacles) {
    const Pose2 p = pose_at(o, t);
    const double c = std::cos(p.yaw), sn = std::sin(p.yaw);
    std::vector<Point2> poly;
    for (const Point2& v : reference_polygon(o.shape))
      poly.push_back({p.x + c * v.x - sn * v.y, p.y + sn * v.x + c * v.y});
    const double m = scenario_.safety.margin(o.type) +
                     (o.prediction.empty() ? scenario_.safety.unpredicted_extra : 0.0);
    if (polygon_distance(truck, poly) <= m || polygon_distance(trailer, poly) <= m) return true;
  }
  return false;
}

bool ExactCollisionReference::exact_collides(const TruckAxleState& s) const {
  return outside_workspace(s) || grid_collides(s) || static_collides(s);
}

bool ExactCollisionReference::exact_collides_at(const TruckAxleState& s, double t) const {
  return exact_collides(s) || dynamic_collides(s, t);
}

}  // namespace dockpilot
