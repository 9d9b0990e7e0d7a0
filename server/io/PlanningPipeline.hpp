#pragma once
// The planning chain shared by the command line (tools/cli) and the daemon (server/daemon):
// planner construction by name and the post-processing of 1.4 (closed-loop steering connection
// (4.5), smoothing (4.6) with re-check, then the jerk-optimal speed profile (4.7)). One
// implementation, so a plan from `dockpilot plan` and one from POST /api/v1/plans go through the
// same steps.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/plan/Plan.hpp"
#include "dockpilot/planning/AlgorithmSelector.hpp"
#include "dockpilot/planning/ClRrtPathPlanner.hpp"
#include "dockpilot/planning/DrivablePlanSearch.hpp"
#include "dockpilot/planning/PlanPostProcessor.hpp"
#include "dockpilot/planning/Planner.hpp"

namespace dockpilot::io {

/// The CL-RRT of the product's planners (make_planner): Tables 4.1-6.3 with the drivability
/// settings of ClRrtParams: root_straight 20 m (the last 20 m into the slot straight, hitch
/// angle zero, so the reverse controller can align the truck) and max_reverse_driven_hitch
/// [rad] (0.35 by default: OnlineClRrt's 0.22 leaves no path in 33 of 141 standard scenes).
/// With the thesis's tree, 97 of 141 standard plans rolled out from the truck ended 5-12 deg of
/// truck yaw off the slot (docs/bench_park.md).
ClRrtParams drivable_clrrt_params(double max_reverse_driven_hitch = 0.35);

/// True for the names make_planner accepts: "iam", "cascade", "clrrt".
bool is_planner_name(const std::string& name);

struct PlannerOptions {
  /// Selector of the cascade (4.1); null: read from default_selector_path() on every call.
  std::shared_ptr<const SelectorModel> selector;
  /// The CL-RRT hands its last search tree to the caller's PlannerData (PlannerData::tree).
  bool record_tree = false;
  /// DrivablePlanSearch threads: 2 runs the attempt that follows a failing one beside it (same
  /// result, less wall time on idle cores, more CPU time), 1 one after the other.
  int search_threads = 1;
  /// [rad] replaces the CL-RRT's BranchSimulatorParams::forward_steering_reserve (a margin for
  /// the lagged steering of execution) when set; the scenario certificate proves feasibility at
  /// the vehicle's full steering authority with 0.
  std::optional<double> forward_steering_reserve;
};

/// Builds the planner `name` for `vehicle`. Throws std::invalid_argument for another name or a
/// bad selector file (the message names the file and field). Tree and figures of a call come
/// through Planner::plan's PlannerData.
std::unique_ptr<Planner> make_planner(const std::string& name, const VehicleParams& vehicle,
                                      const PlannerOptions& options = {});

/// The planners of a drivable search (DrivablePlanSearch), owned, in the order they are tried:
/// `name` itself (cascade, clrrt or iam), then for the sampling planners the CL-RRT with a
/// reverse-hitch bound of 0.22 rad and without one. A plan is a result only when it is drivable.
/// The tree and figures of the call that made the result are DrivablePlanResult::data.
struct DrivablePlanning {
  std::vector<std::unique_ptr<Planner>> planners;
  std::unique_ptr<DrivablePlanSearch> search;
};
/// The scene with the vehicle's truck and trailer footprints grown by `margin` [m] on every side:
/// its checker is DrivablePlanSearch's `with_margin` (the driven truck's tracking error).
Scenario with_tracking_margin(const Scenario& scenario, double margin);
/// [m] the tracking margin the product's plans keep where they can (DrivablePlanSearch): the
/// p95 MO_lat of driven standard plans is about 0.4 m on the lagged plant, mostly on the
/// curves in open space; 0.15 m keeps the plans off the workspace edge and the safety zones
/// they were driven into, without closing 3.2 m slots for the parking itself.
inline constexpr double kTrackingMargin = 0.15;

/// Throws std::invalid_argument as make_planner does.
DrivablePlanning make_drivable_planning(const std::string& name, const VehicleParams& vehicle,
                                        const PlannerOptions& options = {});

}  // namespace dockpilot::io
