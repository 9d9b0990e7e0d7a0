#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/plan/Plan.hpp"
#include "dockpilot/planning/PlannerData.hpp"
#include "dockpilot/planning/StopCondition.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// Everything one planning call needs. The planner reads the scene geometry it needs (slot,
/// workspace, vehicle) from `scenario` and asks `checker` about collisions (it never looks at
/// obstacles itself). The caller owns time: `stop` is polled regularly and, once it fires, the
/// planner returns promptly with stop.stopped_status() (Cancelled or TimeBudgetSpent) unless it
/// has a plan already. Core reads no clock; the edge supplies the deadline check.
struct PlanningRequest {
  const Scenario& scenario;
  const StateValidityChecker& checker;
  TrailerAxleState start;             ///< initial configuration P (usually scenario.initial)
  std::string target_slot;            ///< id of the slot to park in (usually scenario.target_slot)
  std::uint64_t seed = 1;             ///< for sampling planners; deterministic ones ignore it
  StopCondition stop;                 ///< default: never stops
  /// The caller's verdict on a solved plan (may be empty = every plan is taken). A planner that
  /// finds several solutions offers them best first and returns the first accepted one, or its
  /// best when none is; a planner with one solution may ignore it (the caller checks that plan).
  std::function<bool(const Plan&)> accept;

  PlanningRequest(const Scenario& sc, const StateValidityChecker& ch)
      : scenario(sc), checker(ch), start(sc.initial), target_slot(sc.target_slot) {}
};

/// A path planner (IAM, CL-RRT, cascade, ...). Plain class; knows nothing of middleware. The
/// result is a value: a solved Plan or a status saying why not. Misuse (e.g. a request whose
/// target slot does not exist) yields PlanStatus::InvalidInput, never a crash.
class Planner {
 public:
  virtual ~Planner() = default;
  /// Stable name written into Plan::planner ("iam", "clrrt", "cascade", ...).
  virtual std::string name() const = 0;
  /// Plans `request`. `data` (may be null) receives what the call found besides the plan (tree,
  /// selector figures; PlannerData): the explicit query in place of state kept in the planner,
  /// which keeps nothing of a call.
  virtual Plan plan(const PlanningRequest& request, PlannerData* data = nullptr) const = 0;
};

/// Looks up the slot named `id` in the scenario; nullptr when absent.
const ParkingSlot* find_slot(const Scenario& scenario, const std::string& id);

}  // namespace dockpilot
