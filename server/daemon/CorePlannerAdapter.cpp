#include "daemon/CorePlannerAdapter.hpp"

#include <chrono>
#include <stdexcept>

#include "collision/TwoLevelCollisionChecker.hpp"
#include "io/PlanJson.hpp"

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
      return "cancelled or time budget spent before any solution";
    case PlanStatus::NotSelected:
      return "the selector chose a planner that is not available";
    case PlanStatus::InvalidInput:
      return "the request names no slot of the scenario";
    default:
      return "the " + planner + " planner found no path within its bounds";
  }
}

static json tree_to_json(const ClRrtResult& r) {
  json edges = json::array();
  for (const auto& e : r.tree) {
    json pts = json::array();
    for (const auto& p : e.truck) pts.push_back({p.x, p.y});
    edges.push_back(
        {{"direction", e.direction == Direction::Forward ? "forward" : "reverse"}, {"truck", pts}});
  }
  return {{"nodes", r.stats.nodes}, {"edges", edges}};
}

PlanOutcome CorePlannerAdapter::plan(const PlanRequest& r, const StopCheck& should_stop) {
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
  req.should_stop = should_stop;
  const auto t0 = clock::now();
  DrivablePlanResult found = planning.search->search(req, r.start, &margin);
  Plan& raw = found.raw;
  raw.stats.planning_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  const io::PostProcessed& pp = found.processed;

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
  // The CL-RRT ran when it is the planner, or when the cascade fell back to it.
  const ClRrtPathPlanner* clrrt = planning.clrrt(found);
  const bool clrrt_ran = clrrt && clrrt->last_result().stats.trees > 0;
  if (clrrt_ran) {
    const ClRrtStats& cs = clrrt->last_result().stats;
    o.stats["clrrt"] = {{"trees", cs.trees},         {"iterations", cs.iterations},
                        {"nodes", cs.nodes},         {"simulations", cs.simulations},
                        {"solutions", cs.solutions}, {"cost_4_12", cs.cost}};
  }
  if (r.want_tree && clrrt_ran) o.tree = tree_to_json(clrrt->last_result());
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
  return o;
}

}  // namespace dockpilot::server
