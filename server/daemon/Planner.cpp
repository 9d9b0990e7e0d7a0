#include "daemon/Planner.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "daemon/VehicleJson.hpp"

namespace dockpilot::server {

using nlohmann::json;

PlanOutcome DirectPlanner::plan(const PlanRequest& r, const StopCondition& stop) {
  PlanOutcome o;
  const double yaw = r.slot.pose.yaw;
  const double ux = std::cos(yaw), uy = std::sin(yaw);
  // Slot frame: along = distance of the start ahead of the slot pose along the slot heading
  // (the trailer reverses against its heading into the slot); offset = to the left of the axis.
  const double dx = r.start.x - r.slot.pose.x, dy = r.start.y - r.slot.pose.y;
  const double along = dx * ux + dy * uy;
  const double offset = -dx * uy + dy * ux;
  const double heading_err = wrap_angle(r.start.delta - yaw);
  const double hitch = hitch_angle(r.start.beta, r.start.delta);
  auto refuse = [&](std::string why) {
    o.status = "no_plan";
    o.reason = "direct planner: " + why + "; this planner only reverses straight into the slot";
    o.stats = {{"length_m", 0.0}};
    return o;
  };
  if (std::abs(heading_err) > params_.max_heading_error)
    return refuse("trailer heading is " + std::to_string(heading_err * 180 / std::numbers::pi) +
                  " deg off the slot axis");
  if (std::abs(hitch) > params_.max_hitch)
    return refuse("hitch angle is " + std::to_string(hitch * 180 / std::numbers::pi) + " deg");
  if (std::abs(offset) > params_.max_offset)
    return refuse("trailer axle is " + std::to_string(offset) + " m off the slot axis");
  if (along < params_.min_length) return refuse("the start is not ahead of the slot");
  if (stop.stop_requested()) {
    o.status = to_string(stop.stopped_status());
    o.reason = "stopped before planning";
    return o;
  }

  // Straight line from the start trailer axle to the slot pose; both bodies keep the line's
  // heading (the reverse controller absorbs the small initial heading error).
  const double len = std::hypot(dx, dy);
  const double travel = std::atan2(-dy, -dx);                 // direction of travel (reverse)
  const double body = wrap_angle(travel + std::numbers::pi);  // body heading
  const int n = std::max(2, static_cast<int>(std::ceil(len / params_.ds)) + 1);
  const double vmax = r.reverse_speed, a = params_.accel;
  json samples = json::array();
  double t = 0.0, prev_s = 0.0, prev_v = 0.0;
  for (int i = 0; i < n; ++i) {
    const double s = len * i / (n - 1);
    // Trapezoidal profile: accelerate from 0, cruise, decelerate to 0 at the slot.
    double v = std::min({vmax, std::sqrt(2 * a * s), std::sqrt(2 * a * (len - s))});
    if (i > 0) {
      const double vm = std::max(0.5 * (v + prev_v), 0.05);
      t += (s - prev_s) / vm;
    }
    TrailerAxleState p{body, body, r.start.x + std::cos(travel) * s,
                       r.start.y + std::sin(travel) * s};
    TruckAxleState q = to_truck_axle(p, r.vehicle);
    samples.push_back({{"s", s},
                       {"t", t},
                       {"x_truck", q.x},
                       {"y_truck", q.y},
                       {"x_trailer", p.x},
                       {"y_trailer", p.y},
                       {"beta", body},
                       {"delta", body},
                       {"curvature", 0.0},
                       {"steering", 0.0},
                       {"v", -v}});
    prev_s = s;
    prev_v = v;
  }
  o.solved = true;
  o.status = "solved";
  o.stats = {{"length_m", len}, {"duration_s", t}, {"maneuvers", 1}, {"nodes", 0}};
  o.plan = {{"status", "solved"},
            {"planner", "direct"},
            {"stats", o.stats},
            {"vehicle", vehicle_to_json(r.vehicle)},
            {"maneuvers", json::array({{{"direction", "reverse"}, {"samples", samples}}})}};
  if (r.want_tree) o.tree = {{"nodes", json::array()}, {"edges", json::array()}};
  return o;
}

}  // namespace dockpilot::server
