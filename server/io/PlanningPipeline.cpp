#include "io/PlanningPipeline.hpp"

#include <stdexcept>

#include "io/SelectorJson.hpp"
#include "planning/CascadePlanner.hpp"
#include "planning/IamPlanner.hpp"

namespace dockpilot::io {

bool is_planner_name(const std::string& name) {
  return name == "iam" || name == "cascade" || name == "clrrt";
}

PlannerInstance make_planner(const std::string& name, const VehicleParams& vehicle,
                             const PlannerOptions& options) {
  PlannerInstance out;
  auto clrrt = [&] {
    auto p = std::make_unique<ClRrtPathPlanner>();
    p->set_record_tree(options.record_tree);
    out.clrrt = p.get();
    return p;
  };
  if (name == "iam") {
    out.planner = std::make_unique<IamPlanner>(vehicle);
  } else if (name == "clrrt") {
    out.planner = clrrt();
  } else if (name == "cascade") {
    const SelectorModel m =
        options.selector ? *options.selector : load_selector_file(default_selector_path());
    out.planner = std::make_unique<CascadePlanner>(AlgorithmSelector(m),
                                                   std::make_unique<IamPlanner>(vehicle), clrrt());
  } else {
    throw std::invalid_argument("unknown planner '" + name + "' (expected iam, cascade or clrrt)");
  }
  return out;
}

}  // namespace dockpilot::io
