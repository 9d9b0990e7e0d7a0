#pragma once

#include <optional>
#include <vector>

#include "dockpilot/planning/AlgorithmSelector.hpp"
#include "dockpilot/planning/ClRrtPlanner.hpp"

namespace dockpilot {

/// What one planning call found besides its plan, for display and benchmarks (OMPL's
/// getPlannerData(PlannerData&) const): handed to Planner::plan by a caller that wants it and
/// filled by the planners that ran, never kept in a planner, so plan() is const. Each planner
/// writes its own fields only; a field stays empty when its planner did not run.
struct PlannerData {
  /// The cascade's selector decision (4.1): mu_L (4.3), rho_obs (4.4) and the choice.
  std::optional<SelectorDecision> selector;
  /// The CL-RRT's own figures (trees, simulations, solutions, shortcuts, the (4.12) costs).
  std::optional<ClRrtStats> clrrt;
  /// The last CL-RRT tree grown, when the planner was asked to record it
  /// (ClRrtPathPlanner::set_record_tree; single-tree searches only).
  std::vector<ClRrtTreeEdge> tree;
};

}  // namespace dockpilot
