#include "daemon/CorePlannerAdapter.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dockpilot/collision/ExactCollisionReference.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "io/PlanJson.hpp"
#include "io/SteadyDeadline.hpp"

namespace dockpilot::server {

using nlohmann::json;

CorePlannerAdapter::CorePlannerAdapter(std::string name, io::PlannerOptions options)
    : name_(std::move(name)), options_(std::move(options)) {
  if (!io::is_planner_name(name_))
    throw std::invalid_argument("CorePlannerAdapter: unknown planner '" + name_ + "'");
}

static std::string why_not(PlanStatus s, const std::string& planner) {
  switch (s) {
    case PlanStatus::StartInCollision:
      return "the start configuration is in collision or beyond the hitch bound";
    case PlanStatus::GoalInCollision:
      return "the slot configuration is in collision";
    case PlanStatus::NoEscape:
      return "IAM found no collision-free escape maneuver out of the slot";
    case PlanStatus::TimeBudgetSpent:
      return "the time budget was spent before any solution";
    case PlanStatus::Cancelled:
      return "cancelled before any solution";
    case PlanStatus::NotSelected:
      return "the selector chose a planner that is not available";
    case PlanStatus::InvalidInput:
      return "the request names no slot of the scenario";
    default:
      return "the " + planner + " planner found no path within its bounds";
  }
}

static json tree_to_json(const PlannerData& data) {
  json edges = json::array();
  for (const auto& e : data.tree) {
    json pts = json::array();
    for (const auto& p : e.truck) pts.push_back({p.x, p.y});
    edges.push_back(
        {{"direction", e.direction == Direction::Forward ? "forward" : "reverse"}, {"truck", pts}});
  }
  return {{"nodes", data.clrrt ? data.clrrt->nodes : 0}, {"edges", edges}};
}


json plan_figures(const Plan& plan, const Scenario& scene, double cost) {
  double length = 0.0, reverse = 0.0;
  int changes = 0;
  for (std::size_t i = 0; i < plan.maneuvers.size(); ++i) {
    const Maneuver& m = plan.maneuvers[i];
    length += m.length();
    if (m.direction == Direction::Reverse) reverse += m.length();
    if (i > 0 && m.direction != plan.maneuvers[i - 1].direction) ++changes;
  }
  const double duration = plan.maneuvers.empty() || plan.maneuvers.back().samples.empty()
                              ? 0.0
                              : plan.maneuvers.back().samples.back().t;
  // Clearance: the smallest distance of the truck or trailer footprint to a static obstacle's
  // own shape (not its safety zone) along the plan, sampled every 0.25 m of arc length.
  const ExactCollisionReference exact(scene);
  double clearance = std::numeric_limits<double>::infinity();
  for (const Maneuver& m : plan.maneuvers) {
    double last_s = -1.0;
    for (std::size_t k = 0; k < m.samples.size(); ++k) {
      const PlanSample& p = m.samples[k];
      if (k + 1 < m.samples.size() && last_s >= 0.0 && p.s - last_s < 0.25) continue;
      last_s = p.s;
      clearance = std::min(clearance, exact.static_clearance(p.truck_state()));
    }
  }
  return {{"length_m", length},
          {"reverse_m", reverse},
          {"direction_changes", changes},
          {"duration_s", duration},
          {"clearance_m", std::isfinite(clearance) ? json(clearance) : json(nullptr)},
          {"cost", cost}};
}

namespace {

// Two plans are the same path for the operator when they drive the same directions and the
// truck's rear axle is nowhere more than 0.5 m apart at equal fractions of the plan's length.
bool same_path(const Plan& a, const Plan& b) {
  if (a.maneuvers.size() != b.maneuvers.size()) return false;
  for (std::size_t i = 0; i < a.maneuvers.size(); ++i) {
    const Maneuver& ma = a.maneuvers[i];
    const Maneuver& mb = b.maneuvers[i];
    if (ma.direction != mb.direction) return false;
    if (ma.samples.empty() || mb.samples.empty()) continue;
    if (std::abs(ma.length() - mb.length()) > 1.0) return false;
    for (int k = 0; k <= 20; ++k) {
      const auto& pa = ma.samples[(ma.samples.size() - 1) * k / 20];
      const auto& pb = mb.samples[(mb.samples.size() - 1) * k / 20];
      if (std::hypot(pa.x_truck - pb.x_truck, pa.y_truck - pb.y_truck) > 0.5) return false;
    }
  }
  return true;
}

}  // namespace

PlanOutcome CorePlannerAdapter::plan(const PlanRequest& r, const StopCondition& stop) {
  using clock = std::chrono::steady_clock;
  Scenario scene = r.scene;
  scene.vehicle = r.vehicle;
  TwoLevelCollisionChecker checker(scene);
  io::PlannerOptions opts = options_;
  opts.record_tree = r.want_tree;
  // A plan is a result only when it is drivable from the request's start (the truck's pose):
  // planners and seeds are tried until one's rollout is (DrivablePlanSearch).
  io::DrivablePlanning planning = io::make_drivable_planning(name_, r.vehicle, opts);
  const TwoLevelCollisionChecker margin(io::with_tracking_margin(scene, io::kTrackingMargin));
  PlanningRequest req(scene, checker);
  req.start = r.start;
  req.target_slot = r.slot.id;
  req.seed = r.seed;
  req.stop = stop;
  const auto t0 = clock::now();
  DrivablePlanResult found = planning.search->search(req, r.start, &margin);
  Plan& raw = found.raw;
  raw.stats.planning_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  const PostProcessed& pp = found.processed;

  PlanOutcome o;
  o.status = to_string(pp.drivable ? PlanStatus::Solved : pp.plan.status);
  o.stats = {{"iterations", raw.stats.iterations},
             {"evaluations", raw.stats.evaluations},
             {"collision_checks", raw.stats.collision_checks},
             {"nodes", raw.stats.nodes},
             {"cost", raw.stats.cost},
             {"final_error", raw.stats.final_error},
             {"planning_ms", raw.stats.planning_ms},
             {"maneuvers", raw.maneuvers.size()},
             {"attempts", found.attempts},
             {"attempt_failures", found.failures},
             {"keeps_tracking_margin", found.keeps_margin}};
  if (name_ == "cascade")
    o.stats["selector"] = {{"mu_l", raw.stats.mu_l},
                           {"rho_obs", raw.stats.rho_obs},
                           {"iam_chosen", raw.stats.iam_chosen}};
  // The CL-RRT ran (grew a tree) when it is the planner, or when the cascade fell back to it.
  if (const std::optional<ClRrtStats>& tree = found.data.clrrt) {
    o.stats["clrrt"] = {{"trees", tree->trees},         {"iterations", tree->iterations},
                        {"nodes", tree->nodes},         {"simulations", tree->simulations},
                        {"solutions", tree->solutions}, {"cost_4_12", tree->cost}};
    if (r.want_tree) o.tree = tree_to_json(found.data);
  }
  o.stats["connection"] = {{"status", to_string(pp.connection)},
                           {"length_m", pp.connection_length},
                           {"junctions_connected", pp.junctions_connected}};
  o.stats["smoothing"] = to_string(pp.smoothing);
  if (!pp.drivable) {
    const bool request = pp.plan.status != PlanStatus::NoSolution;
    o.reason = request ? why_not(pp.plan.status, name_) : pp.why;
    if (!request && !found.failures.empty())
      o.reason = "no drivable plan within the budget after " + std::to_string(found.attempts) +
                 " attempt(s); last: " + found.failures.back();
    return o;
  }
  o.solved = true;
  double length = 0.0;
  for (const auto& m : pp.plan.maneuvers) length += m.length();
  o.stats["length_m"] = length;
  o.stats["duration_s"] = pp.plan.maneuvers.empty() || pp.plan.maneuvers.back().samples.empty()
                              ? 0.0
                              : pp.plan.maneuvers.back().samples.back().t;
  o.plan = io::plan_to_json(pp.plan);
  if (r.alternatives > 1) {
    o.stats["figures"] = plan_figures(pp.plan, scene, raw.stats.cost);
    add_alternatives(r, stop, scene, checker, margin, found, o);
  }
  return o;
}

void CorePlannerAdapter::add_alternatives(const PlanRequest& r, const StopCondition& stop,
                                          const Scenario& scene,
                                          const StateValidityChecker& checker,
                                          const StateValidityChecker& margin,
                                          const DrivablePlanResult& first, PlanOutcome& o) const {
  using clock = std::chrono::steady_clock;
  std::vector<Plan> taken{first.processed.plan};
  // Which searches: IAM (deterministic, another kind of path) unless it made the first plan,
  // then the CL-RRT with further seeds (a cascade with another seed mostly selects the same
  // planner again). Each gets at most twice the first search's time (at least 0.5 s), all of
  // them within the request's own budget (`stop`).
  std::vector<std::pair<std::string, std::uint64_t>> tries;
  if (name_ != "iam") tries.emplace_back("iam", r.seed);
  for (std::uint64_t k = 1; k <= static_cast<std::uint64_t>(2 * r.alternatives); ++k)
    tries.emplace_back("clrrt", r.seed + 104729u * k);
  const double first_ms = first.raw.stats.planning_ms;
  const auto each = std::chrono::duration_cast<clock::duration>(
      std::chrono::duration<double, std::milli>(std::max(500.0, 2.0 * first_ms)));
  for (const auto& [planner, seed] : tries) {
    if (static_cast<int>(taken.size()) >= r.alternatives || stop.stop_requested()) break;
    io::PlannerOptions opts = options_;
    opts.record_tree = false;
    io::DrivablePlanning planning = io::make_drivable_planning(planner, r.vehicle, opts);
    PlanningRequest req(scene, checker);
    req.start = r.start;
    req.target_slot = r.slot.id;
    req.seed = seed;
    req.stop = stop || io::steady_deadline(clock::now() + each);
    const auto t0 = clock::now();
    DrivablePlanResult found = planning.search->search(req, r.start, &margin);
    if (!found.processed.drivable) continue;
    const Plan& plan = found.processed.plan;
    if (std::any_of(taken.begin(), taken.end(),
                    [&](const Plan& p) { return same_path(p, plan); }))
      continue;
    taken.push_back(plan);
    PlanOutcome alt;
    alt.solved = true;
    alt.status = to_string(PlanStatus::Solved);
    const double ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
    alt.stats = {{"iterations", found.raw.stats.iterations},
                 {"nodes", found.raw.stats.nodes},
                 {"cost", found.raw.stats.cost},
                 {"planning_ms", ms},
                 {"maneuvers", plan.maneuvers.size()},
                 {"attempts", found.attempts},
                 {"keeps_tracking_margin", found.keeps_margin},
                 {"alternative_planner", planner},
                 {"alternative_seed", seed}};
    alt.stats["figures"] = plan_figures(plan, scene, found.raw.stats.cost);
    alt.stats["length_m"] = alt.stats["figures"]["length_m"];
    alt.stats["duration_s"] = alt.stats["figures"]["duration_s"];
    alt.plan = io::plan_to_json(plan);
    o.alternatives.push_back(std::move(alt));
  }
}

}  // namespace dockpilot::server
