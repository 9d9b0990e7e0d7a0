#include "daemon/ManeuverPath.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace dockpilot::server {

ManeuverPath::Projection ManeuverPath::project(double x, double y, double hint,
                                               double window) const {
  Projection best;
  double best_d2 = std::numeric_limits<double>::infinity();
  const std::size_t n = points.size();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const auto& a = points[i];
    const auto& b = points[i + 1];
    if (b.s < hint - 1.0 || a.s > hint + window) continue;
    const double sx = b.x - a.x, sy = b.y - a.y;
    const double seg = std::hypot(sx, sy);
    double u = ((x - a.x) * sx + (y - a.y) * sy) / (seg * seg);
    const bool last = i + 2 == n;
    if (u < 0 && i != 0) u = 0;
    if (u > 1 && !last) u = 1;
    const double fx = a.x + u * sx, fy = a.y + u * sy;
    const double d2 = (x - fx) * (x - fx) + (y - fy) * (y - fy);
    if (d2 < best_d2) {
      best_d2 = d2;
      best.s = a.s + u * seg;
      const double cross = sx * (y - a.y) - sy * (x - a.x);
      best.e_lat = std::copysign(std::sqrt(d2), cross);
      best.heading = std::atan2(sy, sx);
    }
  }
  return best;
}

GuidePoint ManeuverPath::lookahead(double x, double y, double from_s, double ld) const {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (p.s < from_s) continue;
    if (std::hypot(p.x - x, p.y - y) >= ld) return p;
  }
  // Extend the end along its tangent to the look-ahead distance.
  const auto& e = points.back();
  const double cx = e.x - x, cy = e.y - y;
  const double ux = std::cos(e.heading), uy = std::sin(e.heading);
  // Solve |c + t u| = ld for t >= 0.
  const double b = cx * ux + cy * uy;
  const double c = cx * cx + cy * cy - ld * ld;
  const double t = -b + std::sqrt(std::max(0.0, b * b - c));
  GuidePoint g = e;
  g.x += t * ux;
  g.y += t * uy;
  g.s += t;
  return g;
}

ExecutablePlan executable_plan_from_json(const nlohmann::json& plan, const VehicleParams&) {
  ExecutablePlan out;
  const auto& ms = plan.at("maneuvers");
  if (!ms.is_array() || ms.empty())
    throw std::invalid_argument("/maneuvers: must be a non-empty array");
  for (std::size_t k = 0; k < ms.size(); ++k) {
    const std::string ptr = "/maneuvers/" + std::to_string(k);
    const auto& m = ms[k];
    ManeuverPath path;
    const std::string dir = m.at("direction").get<std::string>();
    if (dir != "forward" && dir != "reverse")
      throw std::invalid_argument(ptr + "/direction: must be forward or reverse");
    path.reverse = dir == "reverse";
    const auto& samples = m.at("samples");
    for (const auto& s : samples) {
      GuidePoint g;
      g.x = path.reverse ? s.at("x_trailer").get<double>() : s.at("x_truck").get<double>();
      g.y = path.reverse ? s.at("y_trailer").get<double>() : s.at("y_truck").get<double>();
      if (!path.points.empty()) {
        const auto& p = path.points.back();
        const double d = std::hypot(g.x - p.x, g.y - p.y);
        if (d < 1e-6) continue;
        g.s = p.s + d;
      }
      path.points.push_back(g);
    }
    if (path.points.size() < 2)
      throw std::invalid_argument(ptr + "/samples: needs at least two distinct points");
    // Direction of travel from the geometry itself: robust to either heading convention.
    for (std::size_t i = 0; i < path.points.size(); ++i) {
      const auto& a = path.points[i == 0 ? 0 : i - 1];
      const auto& b = path.points[i == 0 ? 1 : i];
      path.points[i].heading = std::atan2(b.y - a.y, b.x - a.x);
    }
    auto state_of = [](const nlohmann::json& s) {
      return TrailerAxleState{s.at("beta").get<double>(), s.at("delta").get<double>(),
                              s.at("x_trailer").get<double>(), s.at("y_trailer").get<double>()};
    };
    path.start = state_of(samples.front());
    path.end = state_of(samples.back());
    path.initial_steering = samples.front().value("steering", 0.0);
    out.maneuvers.push_back(std::move(path));
  }
  out.goal = out.maneuvers.back().end;
  return out;
}

}  // namespace dockpilot::server
