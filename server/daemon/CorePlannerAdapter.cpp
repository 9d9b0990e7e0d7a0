#include "daemon/CorePlannerAdapter.hpp"

#include "collision/TwoLevelCollisionChecker.hpp"
#include "io/PlanJson.hpp"

namespace dockpilot::server {

PlanOutcome CorePlannerAdapter::plan(const PlanRequest& r, const StopCheck& should_stop) {
  Scenario scene = r.scene;
  scene.vehicle = r.vehicle;
  TwoLevelCollisionChecker checker(scene);
  auto planner = make_(r.vehicle);
  PlanningRequest req(scene, checker);
  req.start = r.start;
  req.target_slot = r.slot.id;
  req.seed = r.seed;
  req.should_stop = should_stop;
  Plan plan = planner->plan(req);
  PlanOutcome o;
  o.status = to_string(plan.status);
  o.stats = {{"iterations", plan.stats.iterations},
             {"evaluations", plan.stats.evaluations},
             {"collision_checks", plan.stats.collision_checks},
             {"nodes", plan.stats.nodes},
             {"cost", plan.stats.cost},
             {"final_error", plan.stats.final_error},
             {"maneuvers", plan.maneuvers.size()}};
  if (!plan.solved()) {
    o.reason = std::string("the ") + planner->name() + " planner found no plan: " + o.status;
    return o;
  }
  o.solved = true;
  o.plan = io::plan_to_json(plan);
  return o;
}

}  // namespace dockpilot::server
