#pragma once

#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/plan/Plan.hpp"

namespace dockpilot {

/// The check of a request's two ends that every planner makes before it searches, written once
/// (OMPL's Planner::checkValidity): the start (the truck-trailer's configuration, truck-axle
/// form) within the hitch bound gamma_max and valid for `checker`, then the goal (the final
/// configuration in the slot) valid. Solved when both are, else StartInCollision or
/// GoalInCollision (the CL-RRT calls them truck target and slot root: its tree grows from the
/// slot). `checks` (may be null) counts the checks made, for PlanStats::collision_checks: one for
/// the start, one for the goal when the start passed.
PlanStatus check_endpoints(const StateValidityChecker& checker, const VehicleParams& vehicle,
                           const TruckAxleState& start, const TruckAxleState& goal,
                           int* checks = nullptr);

}  // namespace dockpilot
