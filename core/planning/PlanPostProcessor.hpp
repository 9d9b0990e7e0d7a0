#pragma once
// The post-processing of 1.4 that every driven plan goes through, offline (`dockpilot plan` /
// `run`, POST /api/v1/plans through server/io/PlanningPipeline) and online (OnlineClRrt's
// candidates): closed-loop steering connection (4.5) from the vehicle's real pose and at the
// maneuver junctions, smoothing (4.6) with re-check, then the jerk-optimal speed profile (4.7).
#include "collision/StateValidityChecker.hpp"
#include "plan/Plan.hpp"
#include "trajectory/BetaSplineSmoother.hpp"
#include "trajectory/ClosedLoopConnection.hpp"
#include "trajectory/SpeedProfile.hpp"

namespace dockpilot {

struct PostProcessed {
  Plan plan;
  ConnectionStatus connection = ConnectionStatus::InvalidPlan;
  /// [m] truck arc length at the start of the first maneuver that is the simulated connection
  /// (0 without one).
  double connection_length = 0.0;
  /// Maneuver junctions where the next maneuver was connected from the previous one's end pose
  /// (the residual IAM leaves at P2).
  int junctions_connected = 0;
  /// The start connection was made but could not be smoothed, and the plan without it could:
  /// that one is used (connection_length 0; the controller absorbs the start error).
  bool connection_dropped = false;
  SmoothingStatus smoothing = SmoothingStatus::Rejected;
  /// False when the plan must not be driven from the vehicle's pose: unsolved, or the steering
  /// connection from the vehicle collides or jackknifes.
  bool drivable = false;
};

/// The chain of 1.4 for a plan and the vehicle's real pose (trailer-axle form): closed-loop
/// steering connection (4.5) when the pose is off the plan's start (a connection that cannot
/// converge within the first maneuver leaves the plan unchanged for the controller to absorb;
/// one that collides or jackknifes makes the plan not drivable); the same connection at every
/// maneuver junction whose next maneuver does not start at the previous one's end pose (IAM
/// leaves its M1/M2 residual there; a junction connection that fails leaves the residual to
/// the controller); smoothing (4.6) with re-collision-check (repair or keep the checked plan),
/// then the jerk-optimal speed profile (4.7) with `limits`.
class PlanPostProcessor {
 public:
  /// The speed limits of the driven plans: the comfort limits of 4.7 (SpeedLimits defaults),
  /// and the cruise speed may demand at most 40 % of alpha_rate_max on the steepest curvature
  /// change (SpeedLimits::steering_rate_fraction), leaving the controllers 60 %. On the lagged
  /// plant (0.2 s steering lag + 0.1 s dead time) plans demanding 80 % let the forward
  /// controller fall up to 0.3 m behind an M1/M2 curvature reversal at 2.45 m/s and 5 of 22
  /// executed IAM plans missed the field-test figures (`dockpilot bench plan`,
  /// docs/bench_plan.md); runs take about 20 % longer.
  static SpeedLimits default_limits();

  explicit PlanPostProcessor(const SpeedLimits& limits = default_limits()) : limits_(limits) {}

  PostProcessed process(const Plan& raw, const StateValidityChecker& chk,
                        const TrailerAxleState& vehicle_pose) const;

  const SpeedLimits& limits() const { return limits_; }

 private:
  SpeedLimits limits_;
};

}  // namespace dockpilot
