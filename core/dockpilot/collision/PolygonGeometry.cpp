#include "dockpilot/collision/PolygonGeometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dockpilot::geometry {
namespace {

bool on_segment(const Point2& a, const Point2& b, const Point2& p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

double sign_of(double v) {
  return (v > 0.0) - (v < 0.0);
}

}  // namespace

double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

bool segments_intersect(const Point2& p1, const Point2& p2, const Point2& p3, const Point2& p4) {
  const double d1 = cross(p3, p4, p1);
  const double d2 = cross(p3, p4, p2);
  const double d3 = cross(p1, p2, p3);
  const double d4 = cross(p1, p2, p4);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  if (d1 == 0 && on_segment(p3, p4, p1)) return true;
  if (d2 == 0 && on_segment(p3, p4, p2)) return true;
  if (d3 == 0 && on_segment(p1, p2, p3)) return true;
  if (d4 == 0 && on_segment(p1, p2, p4)) return true;
  return false;
}

double point_segment_distance_sq(const Point2& p, const Point2& a, const Point2& b) {
  const double ex = b.x - a.x, ey = b.y - a.y;
  const double px = p.x - a.x, py = p.y - a.y;
  const double len_sq = ex * ex + ey * ey;
  double t = len_sq > 0.0 ? (px * ex + py * ey) / len_sq : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = px - t * ex, dy = py - t * ey;
  return dx * dx + dy * dy;
}

double segment_distance_sq(const Point2& p1, const Point2& p2, const Point2& p3, const Point2& p4) {
  if (segments_intersect(p1, p2, p3, p4)) return 0.0;
  return std::min(
      std::min(point_segment_distance_sq(p1, p3, p4), point_segment_distance_sq(p2, p3, p4)),
      std::min(point_segment_distance_sq(p3, p1, p2), point_segment_distance_sq(p4, p1, p2)));
}

bool point_in_polygon(const Point2& p, std::span<const Point2> poly) {
  bool inside = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point2& a = poly[i];
    const Point2& b = poly[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x_at = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x_at) inside = !inside;
    }
  }
  return inside;
}

double signed_area(std::span<const Point2> poly) {
  double a = 0.0;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++)
    a += poly[j].x * poly[i].y - poly[i].x * poly[j].y;
  return 0.5 * a;
}

bool polygon_is_simple(std::span<const Point2> poly) {
  const std::size_t n = poly.size();
  if (n < 3) return false;
  for (const Point2& p : poly)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = poly[i];
    const Point2& b = poly[(i + 1) % n];
    if (a.x == b.x && a.y == b.y) return false;
  }
  if (signed_area(poly) == 0.0) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = poly[i];
    const Point2& b = poly[(i + 1) % n];
    for (std::size_t j = i + 1; j < n; ++j) {
      const Point2& c = poly[j];
      const Point2& d = poly[(j + 1) % n];
      const bool next = j == i + 1;            // edges share b == c
      const bool prev = i == 0 && j == n - 1;  // edges share a == d
      if (next || prev) {
        // Neighbouring edges may only share their common vertex: they must not fold back on
        // each other along a line.
        const Point2& shared = next ? b : a;
        const Point2& u = next ? a : b;
        const Point2& w = next ? d : c;
        if (cross(shared, u, w) == 0.0 &&
            (u.x - shared.x) * (w.x - shared.x) + (u.y - shared.y) * (w.y - shared.y) > 0.0)
          return false;
        continue;
      }
      if (segments_intersect(a, b, c, d)) return false;
    }
  }
  return true;
}

bool polygon_is_convex(std::span<const Point2> poly) {
  if (!polygon_is_simple(poly)) return false;
  const std::size_t n = poly.size();
  double turn = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double c = sign_of(cross(poly[i], poly[(i + 1) % n], poly[(i + 2) % n]));
    if (c == 0.0) continue;
    if (turn == 0.0) turn = c;
    if (c != turn) return false;
  }
  return true;
}

bool convex_polygons_within(std::span<const Point2> a, std::span<const Point2> b, double margin) {
  double max_gap = -std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2; ++pass) {
    const std::span<const Point2> p = pass == 0 ? a : b;
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Point2& e0 = p[i];
      const Point2& e1 = p[(i + 1) % n];
      const double ex = e1.x - e0.x, ey = e1.y - e0.y;
      const double len = std::hypot(ex, ey);
      if (len == 0.0) continue;
      const double nx = -ey / len, ny = ex / len;
      double a_min = std::numeric_limits<double>::infinity(), a_max = -a_min;
      double b_min = a_min, b_max = -a_min;
      for (const Point2& q : a) {
        const double d = q.x * nx + q.y * ny;
        a_min = std::min(a_min, d);
        a_max = std::max(a_max, d);
      }
      for (const Point2& q : b) {
        const double d = q.x * nx + q.y * ny;
        b_min = std::min(b_min, d);
        b_max = std::max(b_max, d);
      }
      const double gap = std::max(b_min - a_max, a_min - b_max);
      if (gap > margin) return false;
      max_gap = std::max(max_gap, gap);
    }
  }
  if (max_gap <= 0.0) return true;
  // Disjoint convex polygons: the closest pair of points involves a vertex of one of them.
  const double m_sq = margin * margin;
  for (int pass = 0; pass < 2; ++pass) {
    const std::span<const Point2> p = pass == 0 ? a : b;
    const std::span<const Point2> q = pass == 0 ? b : a;
    const std::size_t n = q.size();
    for (const Point2& v : p)
      for (std::size_t i = 0; i < n; ++i)
        if (point_segment_distance_sq(v, q[i], q[(i + 1) % n]) <= m_sq) return true;
  }
  return false;
}

bool polygons_within(std::span<const Point2> a, std::span<const Point2> b, double margin) {
  const double m_sq = margin * margin;
  const std::size_t na = a.size(), nb = b.size();
  for (std::size_t i = 0; i < na; ++i) {
    const Point2& a0 = a[i];
    const Point2& a1 = a[(i + 1) % na];
    for (std::size_t j = 0; j < nb; ++j)
      if (segment_distance_sq(a0, a1, b[j], b[(j + 1) % nb]) <= m_sq) return true;
  }
  // No boundary within margin: either disjoint, or one wholly inside the other.
  return point_in_polygon(a[0], b) || point_in_polygon(b[0], a);
}

}  // namespace dockpilot::geometry
