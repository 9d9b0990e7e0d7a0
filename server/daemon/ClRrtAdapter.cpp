#include "daemon/ClRrtAdapter.hpp"

#include <cmath>

#include "collision/TwoLevelCollisionChecker.hpp"
#include "io/PlanJson.hpp"
#include "plan/Plan.hpp"

namespace dockpilot::server {

using nlohmann::json;

PlanOutcome ClRrtAdapter::plan(const PlanRequest& r, const StopCheck& should_stop) {
  PlanOutcome o;
  Scenario scene = r.scene;
  scene.vehicle = r.vehicle;
  scene.initial = r.start;
  scene.target_slot = r.slot.id;
  TwoLevelCollisionChecker checker(scene);
  ClRrtProblem problem = make_clrrt_problem(scene);
  problem.start = r.start;
  ClRrtPlanner planner(r.vehicle, params_);
  ClRrtResult res = planner.solve(problem, checker, r.seed, should_stop, r.want_tree);
  o.stats = {{"iterations", res.stats.iterations},
             {"trees", res.stats.trees},
             {"nodes", res.stats.nodes},
             {"simulations", res.stats.simulations},
             {"solutions", res.stats.solutions},
             {"collision_checks", res.stats.collision_checks},
             {"cost", res.stats.cost},
             {"maneuvers", res.maneuvers.size()}};
  if (r.want_tree) {
    json edges = json::array();
    for (const auto& e : res.tree) {
      json pts = json::array();
      for (const auto& p : e.truck) pts.push_back({p.x, p.y});
      edges.push_back({{"direction", e.direction == Direction::Forward ? "forward" : "reverse"},
                       {"truck", pts}});
    }
    o.tree = {{"nodes", res.stats.nodes}, {"edges", edges}};
  }
  o.status = to_string(res.status);
  if (!res.solved()) {
    switch (res.status) {
      case ClRrtStatus::InvalidStart:
        o.reason = "the start configuration is in collision or beyond the hitch bound";
        break;
      case ClRrtStatus::InvalidGoal:
        o.reason = "the slot configuration is in collision";
        break;
      case ClRrtStatus::Cancelled:
        o.reason = "cancelled or time budget spent before any solution";
        break;
      default:
        o.reason = "no path found within the iteration budget";
        break;
    }
    return o;
  }
  Plan plan;
  plan.planner = "clrrt";
  plan.status = PlanStatus::Solved;
  plan.vehicle = r.vehicle;
  plan.stats.iterations = res.stats.iterations;
  plan.stats.nodes = res.stats.nodes;
  plan.stats.collision_checks = res.stats.collision_checks;
  plan.stats.cost = res.stats.cost;
  for (const auto& m : res.maneuvers) {
    Maneuver out;
    out.direction = m.direction;
    double s = 0.0;
    for (std::size_t i = 0; i < m.states.size(); ++i) {
      if (i > 0)
        s += std::hypot(m.states[i].x - m.states[i - 1].x, m.states[i].y - m.states[i - 1].y);
      const double steer =
          i < m.steering.size() ? m.steering[i] : (m.steering.empty() ? 0.0 : m.steering.back());
      PlanSample ps = make_sample(m.states[i], r.vehicle, s, std::tan(steer) / r.vehicle.L2);
      ps.steering = steer;
      out.samples.push_back(ps);
    }
    plan.maneuvers.push_back(std::move(out));
  }
  o.solved = true;
  o.plan = io::plan_to_json(plan);
  return o;
}

}  // namespace dockpilot::server
