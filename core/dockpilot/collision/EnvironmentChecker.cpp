#include "dockpilot/collision/EnvironmentChecker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dockpilot {
namespace {

const Workspace& validated(const Workspace& w) {
  if (!std::isfinite(w.x_min) || !std::isfinite(w.x_max) || !(w.x_min < w.x_max))
    throw std::invalid_argument("/workspace/x_max: must be finite and > x_min");
  if (!std::isfinite(w.y_min) || !std::isfinite(w.y_max) || !(w.y_min < w.y_max))
    throw std::invalid_argument("/workspace/y_max: must be finite and > y_min");
  return w;
}

const EnvironmentCheckParams& validated(const EnvironmentCheckParams& p) {
  if (!std::isfinite(p.circle_spacing) || !(p.circle_spacing > 0.0))
    throw std::invalid_argument("circle_spacing: must be finite and > 0");
  if (p.rects_per_circle < 1 || p.rects_per_circle > 64)
    throw std::invalid_argument("rects_per_circle: must be in [1, 64]");
  if (p.end_pieces < 1 || p.end_pieces > 64)
    throw std::invalid_argument("end_pieces: must be in [1, 64]");
  return p;
}

}  // namespace

EnvironmentChecker::EnvironmentChecker(const Workspace& workspace,
                                       const std::optional<OccupancyGrid>& grid,
                                       const VehicleParams& vehicle,
                                       const EnvironmentCheckParams& params)
    : workspace_(validated(workspace)),
      params_(validated(params)),
      image_(grid ? IntegralImage(*grid) : IntegralImage()),
      truck_cover_(vehicle.truck, params.circle_spacing, params.end_pieces,
                   params.rects_per_circle),
      trailer_cover_(vehicle.trailer, params.circle_spacing, params.end_pieces,
                     params.rects_per_circle) {}

bool EnvironmentChecker::outside_workspace(const BodyRects& bodies, double inflation) const {
  const Aabb ws{workspace_.x_min, workspace_.y_min, workspace_.x_max, workspace_.y_max};
  return !ws.contains(bodies.truck.aabb().grown(inflation)) ||
         !ws.contains(bodies.trailer.aabb().grown(inflation));
}

bool EnvironmentChecker::grid_collides(const BodyRects& bodies, double inflation) const {
  if (image_.empty()) return false;
  return body_collides(bodies.truck, truck_cover_, inflation) ||
         body_collides(bodies.trailer, trailer_cover_, inflation);
}

bool EnvironmentChecker::body_collides(const OrientedRect& body, const CircleCover& cover,
                                       double inflation) const {
  if (params_.aabb_prefilter) {
    // The box contains the (grown) footprint: no occupied cell in it, none on the footprint.
    // One look-up settles most poses in open space.
    const Aabb b = body.aabb().grown(inflation);
    if (image_.count_world(b.min_x, b.min_y, b.max_x, b.max_y) == 0) return false;
  }
  // Each piece lies in its circle and in its own bounding box, so each cover rectangle may be
  // clipped to that box (grown by the inflation like the circle): this removes most of the
  // rectangles' overshoot when the body is near axis-aligned.
  const double c = body.cos_yaw, s = body.sin_yaw, ac = std::abs(c), as = std::abs(s);
  const auto& pieces = cover.pieces();
  for (const CoverChunk& ch : cover.chunks()) {
    // The box around a run of pieces (a full-width slice of the footprint, grown): nothing
    // there, nothing on those pieces.
    const double mid = 0.5 * (ch.along_min + ch.along_max),
                 half = 0.5 * (ch.along_max - ch.along_min);
    const double mx = body.center.x + mid * c, my = body.center.y + mid * s;
    const double bx = half * ac + body.half_width * as + inflation;
    const double by = half * as + body.half_width * ac + inflation;
    if (image_.count_world(mx - bx, my - by, mx + bx, my + by) == 0) continue;
    for (int i = ch.first; i < ch.last; ++i) {
      const CoverPiece& p = pieces[i];
      const double cx = body.center.x + p.along * c - p.across * s;
      const double cy = body.center.y + p.along * s + p.across * c;
      const double r = p.radius + inflation;
      const double ex = p.half_length * ac + p.half_width * as + inflation;
      const double ey = p.half_length * as + p.half_width * ac + inflation;
      for (const UnitRect& u : cover.unit_rects()) {
        const double hx = std::min(r * u.half_x, ex), hy = std::min(r * u.half_y, ey);
        if (image_.count_world(cx - hx, cy - hy, cx + hx, cy + hy) != 0) return true;
      }
    }
  }
  return false;
}

}  // namespace dockpilot
