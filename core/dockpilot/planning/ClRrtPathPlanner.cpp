#include "dockpilot/planning/ClRrtPathPlanner.hpp"

#include <cmath>
#include <stdexcept>

#include "dockpilot/planning/ParallelClRrt.hpp"

namespace dockpilot {

ClRrtPathPlanner::ClRrtPathPlanner(const ClRrtParams& params, int trees, int threads,
                                   std::string name)
    : params_(params), trees_(trees), threads_(threads), name_(std::move(name)) {
  if (trees < 1 || threads < 1)
    throw std::invalid_argument("ClRrtPathPlanner: trees and threads must be >= 1");
  ClRrtPlanner check(VehicleParams{}, params);  // validates the parameters now, not per request
}

std::vector<Maneuver> ClRrtPathPlanner::to_maneuvers(const std::vector<ClRrtManeuver>& maneuvers,
                                                   const VehicleParams& vp) {
  std::vector<Maneuver> out;
  for (const ClRrtManeuver& m : maneuvers) {
    Maneuver man;
    man.direction = m.direction;
    double arc = 0.0;
    const std::size_t n = m.states.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0)
        arc += std::hypot(m.states[i].x - m.states[i - 1].x, m.states[i].y - m.states[i - 1].y);
      // The steering held on the step that leaves sample i (the last sample keeps its own).
      const double alpha = m.steering[i + 1 < n ? i + 1 : i];
      man.samples.push_back(make_sample(m.states[i], vp, arc, std::tan(alpha) / vp.L2));
    }
    out.push_back(std::move(man));
  }
  return out;
}

Plan ClRrtPathPlanner::to_plan(const ClRrtResult& r, const VehicleParams& vp,
                               const std::string& name) {
  Plan plan;
  plan.planner = name;
  plan.vehicle = vp;
  plan.status = r.status;
  plan.maneuvers = to_maneuvers(r.maneuvers, vp);
  plan.stats.iterations = r.stats.iterations;
  plan.stats.evaluations = r.stats.simulations;
  plan.stats.collision_checks = r.stats.collision_checks;
  plan.stats.nodes = r.stats.nodes;
  plan.stats.cost = plan.solved() ? plan.path_cost() : 0.0;
  plan.stats.final_error = r.start_error_distance + r.start_error_beta + r.start_error_delta;
  return plan;
}

Plan ClRrtPathPlanner::plan(const PlanningRequest& request, PlannerData* data) const {
  const auto problem = make_clrrt_problem(request.scenario, request.start, request.target_slot);
  if (!problem) {
    Plan p;
    p.planner = name_;
    p.vehicle = request.scenario.vehicle;
    p.status = PlanStatus::InvalidInput;
    return p;
  }
  const ClRrtPlanner planner(request.scenario.vehicle, params_);
  ClRrtResult result;
  if (trees_ == 1) {
    ClRrtPlanner::AcceptSolution accept;
    if (request.accept)
      accept = [&](const ClRrtResult& r) {
        return request.accept(to_plan(r, request.scenario.vehicle, name_));
      };
    result = planner.solve(*problem, request.checker, request.seed, request.stop,
                           record_tree_ && data, accept);
  } else {
    result = ParallelClRrt(planner, trees_, threads_)
                 .solve(*problem, request.checker, request.seed, request.stop);
  }
  if (data && result.stats.trees > 0) {
    data->clrrt = result.stats;
    data->tree = std::move(result.tree);
  }
  return to_plan(result, request.scenario.vehicle, name_);
}

}  // namespace dockpilot
