#include "dockpilot/planning/EndpointCheck.hpp"

#include <cmath>

namespace dockpilot {

PlanStatus check_endpoints(const StateValidityChecker& checker, const VehicleParams& vehicle,
                           const TruckAxleState& start, const TruckAxleState& goal, int* checks) {
  if (checks) ++*checks;
  if (std::abs(hitch_angle(start.beta, start.delta)) > vehicle.gamma_max ||
      !checker.is_valid(start))
    return PlanStatus::StartInCollision;
  if (checks) ++*checks;
  if (!checker.is_valid(goal)) return PlanStatus::GoalInCollision;
  return PlanStatus::Solved;
}

}  // namespace dockpilot
