#include "io/PlanningPipeline.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "io/SelectorJson.hpp"
#include "dockpilot/planning/CascadePlanner.hpp"
#include "dockpilot/planning/IamPlanner.hpp"

namespace dockpilot::io {

ClRrtParams drivable_clrrt_params(double max_reverse_driven_hitch) {
  ClRrtParams p;
  p.root_straight = 20.0;
  p.max_reverse_driven_hitch = max_reverse_driven_hitch;
  // A bounded tree that finds nothing in two trees rarely does in five: the search moves on to
  // the next configuration instead (the unbounded one keeps the thesis's five).
  if (std::isfinite(max_reverse_driven_hitch)) p.max_trees = 2;
  // The search tries a tree's further solutions before it grows another tree.
  p.max_alternatives = 5;
  return p;
}

bool is_planner_name(const std::string& name) {
  return name == "iam" || name == "cascade" || name == "clrrt";
}

namespace {
std::unique_ptr<Planner> make_planner_with(const std::string& name, const VehicleParams& vehicle,
                                           const PlannerOptions& options,
                                           ClRrtParams params) {
  if (options.forward_steering_reserve)
    params.simulation.forward_steering_reserve = *options.forward_steering_reserve;
  auto clrrt = [&] {
    auto p = std::make_unique<ClRrtPathPlanner>(params);
    p->set_record_tree(options.record_tree);
    return p;
  };
  if (name == "iam") return std::make_unique<IamPlanner>(vehicle);
  if (name == "clrrt") return clrrt();
  if (name == "cascade") {
    const SelectorModel m =
        options.selector ? *options.selector : load_selector_file(default_selector_path());
    return std::make_unique<CascadePlanner>(AlgorithmSelector(m),
                                            std::make_unique<IamPlanner>(vehicle), clrrt());
  }
  throw std::invalid_argument("unknown planner '" + name + "' (expected iam, cascade or clrrt)");
}
}  // namespace

std::unique_ptr<Planner> make_planner(const std::string& name, const VehicleParams& vehicle,
                                      const PlannerOptions& options) {
  return make_planner_with(name, vehicle, options, drivable_clrrt_params());
}

DrivablePlanning make_drivable_planning(const std::string& name, const VehicleParams& vehicle,
                                        const PlannerOptions& options) {
  DrivablePlanning out;
  std::vector<DrivableAttempt> attempts;
  out.planners.push_back(make_planner_with(name, vehicle, options, drivable_clrrt_params()));
  attempts.push_back({out.planners.back().get(), name != "iam"});
  if (name != "iam") {
    // The CL-RRT alone with a tighter, then without a reverse-hitch bound: the tighter tree's
    // plans track better, the unbounded one plans where the bound leaves no path (mazes, long
    // docking rows); each keeps the 20 m straight approach.
    const double first_bound = drivable_clrrt_params().max_reverse_driven_hitch;
    for (double hitch : {0.22, std::numeric_limits<double>::infinity()}) {
      out.planners.push_back(
          make_planner_with("clrrt", vehicle, options, drivable_clrrt_params(hitch)));
      // The 0.22 rad tree is the first attempt's tree with a tighter bound: where that one
      // found no path, this one finds none either.
      attempts.push_back({out.planners.back().get(), true, hitch < first_bound ? 0 : -1});
    }
  }
  out.search = std::make_unique<DrivablePlanSearch>(std::move(attempts), PlanPostProcessor(), 8,
                                                    options.search_threads);
  return out;
}

Scenario with_tracking_margin(const Scenario& scenario, double margin) {
  Scenario out = scenario;
  for (Footprint* f : {&out.vehicle.truck, &out.vehicle.trailer}) {
    f->length += 2.0 * margin;
    f->width += 2.0 * margin;
    f->rear_overhang += margin;
  }
  return out;
}

}  // namespace dockpilot::io
