#include "dockpilot/trajectory/ClosedLoopConnection.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dockpilot/model/KinematicModel.hpp"
#include "dockpilot/planning/HitchAngleSolution.hpp"

namespace dockpilot {

const char* to_string(ConnectionStatus s) {
  switch (s) {
    case ConnectionStatus::NotNeeded:
      return "not_needed";
    case ConnectionStatus::Connected:
      return "connected";
    case ConnectionStatus::NotConverged:
      return "not_converged";
    case ConnectionStatus::Collision:
      return "collision";
    case ConnectionStatus::Jackknife:
      return "jackknife";
    case ConnectionStatus::InvalidPlan:
      return "invalid_plan";
  }
  return "invalid_plan";
}

ClosedLoopConnection::ClosedLoopConnection(const VehicleParams& vehicle,
                                           ClosedLoopConnectionParams params)
    : vehicle_(vehicle), params_(params) {}

namespace {

constexpr double kMinMergeGap = 0.05;  // [m] truck travel from the merging pose to the rest

Point2 guidance(const PlanSample& p, bool fwd) {
  return fwd ? Point2{p.x_truck, p.y_truck} : Point2{p.x_trailer, p.y_trailer};
}

// Guidance-point arc length of every sample, accumulated as reference_path() does (duplicates
// add nothing), so that it indexes the same arc as the controller's projection.
std::vector<double> guidance_arc(const Maneuver& m) {
  const bool fwd = m.direction == Direction::Forward;
  std::vector<double> g(m.samples.size(), 0.0);
  for (std::size_t i = 1; i < m.samples.size(); ++i) {
    const Point2 a = guidance(m.samples[i - 1], fwd), b = guidance(m.samples[i], fwd);
    const double d = std::hypot(b.x - a.x, b.y - a.y);
    g[i] = g[i - 1] + (d < 1e-6 ? 0.0 : d);
  }
  return g;
}

// The plan's hitch angle at guidance arc s (linear between samples).
double plan_hitch_at(const Maneuver& m, const std::vector<double>& g, double s) {
  const auto it = std::upper_bound(g.begin(), g.end(), s);
  if (it == g.begin()) return hitch_angle(m.samples.front().beta, m.samples.front().delta);
  if (it == g.end()) return hitch_angle(m.samples.back().beta, m.samples.back().delta);
  const std::size_t i = static_cast<std::size_t>(it - g.begin()) - 1;
  const double ga = hitch_angle(m.samples[i].beta, m.samples[i].delta);
  const double gb = hitch_angle(m.samples[i + 1].beta, m.samples[i + 1].delta);
  const double f = g[i + 1] > g[i] ? (s - g[i]) / (g[i + 1] - g[i]) : 0.0;
  return ga + f * wrap_angle(gb - ga);
}

}  // namespace

ConnectionResult ClosedLoopConnection::connect(const Plan& plan, const TrailerAxleState& actual,
                                               const StateValidityChecker* checker,
                                               std::size_t maneuver) const {
  ConnectionResult res;
  res.plan = plan;
  if (!plan.solved() || maneuver >= plan.maneuvers.size()) return res;
  const Maneuver& m0 = plan.maneuvers[maneuver];
  ReferencePath path;
  try {
    path = reference_path(m0);
  } catch (const std::invalid_argument&) {
    return res;
  }
  const bool fwd = m0.direction == Direction::Forward;
  const TruckAxleState start = to_truck_axle(actual, vehicle_);
  const PlanSample& p0 = m0.samples.front();
  const Point2 g0 = fwd ? Point2{start.x, start.y} : Point2{actual.x, actual.y};
  const Point2 q0 = guidance(p0, fwd);
  res.start_distance = std::hypot(g0.x - q0.x, g0.y - q0.y);
  res.start_beta = std::abs(wrap_angle(actual.beta - p0.beta));
  res.start_delta = std::abs(wrap_angle(actual.delta - p0.delta));
  if (res.start_distance <= params_.position_threshold &&
      res.start_beta <= params_.heading_threshold && res.start_delta <= params_.heading_threshold) {
    res.status = ConnectionStatus::NotNeeded;
    return res;
  }

  ForwardPurePursuit fwd_ctrl(vehicle_, params_.forward);
  ReversePurePursuitLq rev_ctrl(vehicle_, params_.reverse);
  PathFollowingController& ctrl = fwd ? static_cast<PathFollowingController&>(fwd_ctrl)
                                      : static_cast<PathFollowingController&>(rev_ctrl);
  const double v = fwd ? params_.speed_forward : params_.speed_reverse;
  const double dt = params_.dt;
  const KinematicModel model(vehicle_);
  const std::vector<double> garc = guidance_arc(m0);

  // 6.3.1: the truck steers at standstill before it moves, so the connection starts with the
  // controller's first (angle-saturated) command rather than ramping to it while driving.
  ctrl.reset(path, 0.0);
  const ControlOutput first = ctrl.update({start, 0.0, v, dt});
  double steer = std::isfinite(first.desired)
                     ? std::clamp(first.desired, -vehicle_.alpha_max, vehicle_.alpha_max)
                     : first.steering;
  ctrl.reset(path, steer);

  std::vector<TruckAxleState> states{start};
  std::vector<double> steering;  // steering held on the step leaving states[i]
  double travel = 0.0, checked_at = 0.0, merge_s = 0.0;
  std::size_t last_checked = 0;
  auto swept_ok = [&](std::size_t to) {
    ++res.collision_checks;
    const bool ok = checker->is_motion_valid(states[last_checked], 0.0, states[to], 0.0);
    last_checked = to;
    checked_at = travel;
    return ok;
  };
  for (;;) {
    const TruckAxleState& x = states.back();
    const ControlOutput out = ctrl.update({x, steer, v, dt});
    const PathSample q = path.at(out.s);
    const double body =
        fwd ? x.beta : wrap_angle(to_trailer_axle(x, vehicle_).delta + std::numbers::pi);
    const double e_head = std::abs(wrap_angle(body - q.heading));
    const double e_hitch =
        std::abs(wrap_angle(hitch_angle(x.beta, x.delta) - plan_hitch_at(m0, garc, out.s)));
    if (std::abs(out.lateral_error) <= params_.merge_lateral && e_head <= params_.merge_heading &&
        (fwd || e_hitch <= params_.merge_hitch) && out.s >= 0.0) {
      merge_s = out.s;
      break;
    }
    if (out.s > path.length() - params_.min_remaining || travel > params_.max_length) {
      res.status = ConnectionStatus::NotConverged;
      return res;
    }
    steer = out.steering;
    steering.push_back(steer);
    states.push_back(model.step(x, v, steer, dt));
    travel += std::abs(v) * dt;
    if (std::abs(hitch_angle(states.back().beta, states.back().delta)) > vehicle_.gamma_max) {
      res.status = ConnectionStatus::Jackknife;
      return res;
    }
    if (checker && travel - checked_at >= params_.check_spacing && !swept_ok(states.size() - 1)) {
      res.status = ConnectionStatus::Collision;
      return res;
    }
  }
  if (checker && last_checked + 1 < states.size() && !swept_ok(states.size() - 1)) {
    res.status = ConnectionStatus::Collision;
    return res;
  }

  // Merge: simulated part, then the untracked rest of the first maneuver from the first sample
  // past the merging point.
  std::size_t k = 0;
  while (k < garc.size() && garc[k] <= merge_s + 1e-9) ++k;
  // A rest sample almost on top of the merging pose would make a curvature step over a
  // vanishing distance (the speed profile's lateral-jerk bound then crawls): skip it.
  while (k < m0.samples.size() &&
         std::hypot(m0.samples[k].x_truck - states.back().x,
                    m0.samples[k].y_truck - states.back().y) < kMinMergeGap)
    ++k;
  if (k >= m0.samples.size() || garc.back() - merge_s < params_.min_remaining) {
    res.status = ConnectionStatus::NotConverged;
    return res;
  }
  Maneuver merged;
  merged.direction = m0.direction;
  double arc = 0.0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (i > 0) arc += std::hypot(states[i].x - states[i - 1].x, states[i].y - states[i - 1].y);
    // The merging pose keeps the steering the controller held last: a step to the plan's
    // curvature there would happen over one simulation step (0.06 m), where the speed profile's
    // steering-rate bound would crawl; over the gap to the rest it is gentler.
    const double K = std::tan(i < steering.size() ? steering[i] : steer) / vehicle_.L2;
    merged.samples.push_back(make_sample(states[i], vehicle_, arc, K));
  }
  const HitchAngleSolution hitch(vehicle_);
  double gamma = hitch_angle(states.back().beta, states.back().delta);
  const std::size_t rest_from = merged.samples.size();
  for (std::size_t j = k; j < m0.samples.size(); ++j) {
    const PlanSample& prev = merged.samples.back();
    PlanSample p = m0.samples[j];
    const double ds = std::hypot(p.x_truck - prev.x_truck, p.y_truck - prev.y_truck);
    arc += ds;
    if (fwd) {
      // The trailer is not guided forward: it follows the planned truck path from the merged
      // hitch angle (exact constant-curvature solution, the stable direction of the ODE).
      gamma = hitch.propagate(gamma, prev.curvature, ds);
      p = make_sample({p.beta, p.beta - gamma, p.x_truck, p.y_truck}, vehicle_, arc, p.curvature);
      if (std::abs(gamma) > vehicle_.gamma_max) {
        res.status = ConnectionStatus::Jackknife;
        return res;
      }
    }
    p.s = arc;
    merged.samples.push_back(p);
  }
  if (fwd && checker) {
    // The re-integrated trailer sweeps a new area: check the rest of the maneuver again.
    TruckAxleState from = merged.samples[rest_from - 1].truck_state();
    double from_s = merged.samples[rest_from - 1].s;
    for (std::size_t j = rest_from; j < merged.samples.size(); ++j) {
      const PlanSample& p = merged.samples[j];
      if (p.s - from_s < params_.check_spacing && j + 1 < merged.samples.size()) continue;
      ++res.collision_checks;
      if (!checker->is_motion_valid(from, 0.0, p.truck_state(), 0.0)) {
        res.status = ConnectionStatus::Collision;
        return res;
      }
      from = p.truck_state();
      from_s = p.s;
    }
  }
  res.plan.maneuvers[maneuver] = std::move(merged);
  res.status = ConnectionStatus::Connected;
  res.length = travel;
  res.merge_s = merge_s;
  res.simulated_samples = rest_from;
  return res;
}

}  // namespace dockpilot
