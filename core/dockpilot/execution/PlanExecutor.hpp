#pragma once

#include <string>
#include <vector>

#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/execution/FootprintGuard.hpp"

#include "dockpilot/execution/PlanFollower.hpp"

namespace dockpilot {

/// One recorded sample of the driven trajectory: the plan's sample fields (true state) plus the
/// lateral error of the guidance point and the state-machine phase.
struct DrivenSample {
  PlanSample sample;
  double e_lat = 0.0;  ///< [m] guidance point (truck axle forward, trailer axle reverse), > 0 left
  int maneuver = 0;
  DrivePhase phase = DrivePhase::Driving;
};

struct ExecutionResult {
  ExecutionStatus status = ExecutionStatus::InvalidPlan;
  /// StoppedForContact: what the guard predicted ("trailer ... in 0.8 s"), else empty.
  std::string stop_reason;
  ExecutionMetrics metrics;
  std::vector<DrivenSample> driven;
};

/// Drives a whole multi-maneuver plan on the plant model: a loop of PlanFollower::step (the
/// state machine of 6.3.1 and the controllers of chapter 5) against PlantModel, one step per
/// plant period, recording the driven trajectory. Deterministic (the plant's noise is seeded).
class PlanExecutor {
 public:
  PlanExecutor(const VehicleParams& vehicle, ExecutionParams params = {});
  /// Runs `plan` from the true initial configuration `start` (trailer-axle form). With `guard`
  /// (the scene's checker), every kGuardPeriod the footprint is predicted kGuardHorizon ahead
  /// from the measured state (PlanFollower::predict: the closed loop on model (3.1)) and checked
  /// (FootprintGuard); a predicted contact brakes the truck to a standstill at kContactDecel:
  /// the run ends StoppedForContact.
  ExecutionResult run(const Plan& plan, const TrailerAxleState& start,
                      const StateValidityChecker* guard = nullptr) const;

  static constexpr double kGuardPeriod = 0.05;  ///< [s] between footprint predictions
  static constexpr double kGuardHorizon = 1.5;  ///< [s] closed-loop prediction horizon
  static constexpr double kGuardStep = 0.05;    ///< [s] prediction step
  static constexpr double kContactDecel = 4.0;  ///< [m/s^2] braking on a predicted contact
  const ExecutionParams& params() const { return params_; }

 private:
  VehicleParams vehicle_;
  ExecutionParams params_;
};

}  // namespace dockpilot
