#pragma once
// The post-processing of 1.4 that every driven plan goes through, offline (`dockpilot plan` /
// `run`, POST /api/v1/plans through server/io/PlanningPipeline) and online (OnlineClRrt's
// candidates): closed-loop steering connection (4.5) from the vehicle's real pose and at the
// maneuver junctions, smoothing (4.6) with re-check, then the jerk-optimal speed profile (4.7).
#include <string>

#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/plan/Plan.hpp"
#include "dockpilot/trajectory/BetaSplineSmoother.hpp"
#include "dockpilot/trajectory/ClosedLoopConnection.hpp"
#include "dockpilot/trajectory/ClosedLoopRollout.hpp"
#include "dockpilot/trajectory/SpeedProfile.hpp"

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
  /// The closed-loop rollout from the vehicle's pose that made the driven plan (Ok when
  /// drivable); its end errors against the planner's end pose.
  RolloutResult rollout;
  /// False when the plan must not be driven from the vehicle's pose; `why` says why.
  bool drivable = false;
  std::string why;
};

/// When a rolled-out plan counts as ending where the planner's plan ends (the slot). The
/// executor's own end error adds to these, within the (5.1) bounds of 0.10 m and 3 deg.
struct RolloutAcceptance {
  double end_distance = 0.04;                       ///< [m] guidance point to the planned end
  double end_angle = 1.0 * 3.14159265358979 / 180;  ///< [rad] truck and trailer yaw
  /// Rollouts repeated at the speeds of the previous one's profile (ClosedLoopRollout's
  /// schedule), each kept only when it is accepted too: the profile slows the truck where the
  /// steering changes fast, and at those speeds the controllers follow the reference more
  /// closely than at cruise speed, so the first rollout is not what the truck drives.
  int scheduled_passes = 1;
};

/// The chain of 1.4 for a plan and the vehicle's real pose (trailer-axle form), made so that the
/// plan handed to a run is drivable: smoothing (4.6) with re-collision-check gives the reference
/// (the planner's plan when smoothing is rejected); the closed-loop rollout (ClosedLoopRollout:
/// the controllers of chapter 5 on model (3.1)) drives it from the vehicle's pose, maneuver by
/// maneuver; the rolled-out states are the plan, which therefore starts exactly at the vehicle,
/// is continuous at every junction, follows (3.1) within the steering limits and is swept
/// collision-checked; then the jerk-optimal speed profile (4.7) with `limits`. A rollout that
/// collides, jackknifes, diverges or ends off the planned end (RolloutAcceptance) leaves the
/// plan not drivable, with the reason; the smoothed and the planner's reference are both tried.
/// (The merging connection of 4.5, ClosedLoopConnection, is no longer part of the chain: a
/// merging jump or a connection that could not converge within the first maneuver left plans
/// that started up to 1.8 m off the truck.)
/// How the plan is joined to the vehicle's pose.
enum class ConnectionMode {
  Rollout,  ///< the closed-loop rollout of every maneuver (the chain above; offline plans)
  /// The merging connection of 4.5 (ClosedLoopConnection) from the pose and at the junctions,
  /// then smoothing and the profile; the plan may keep a start or junction residual. The online
  /// CL-RRT's fallback (OnlineClRrtParams::merging_fallback) when a candidate's rollout is not
  /// drivable or grazes an object the tree's trajectory cleared (a detour around a standing car).
  Merging,
};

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

  explicit PlanPostProcessor(const SpeedLimits& limits = default_limits(),
                             ClosedLoopRolloutParams rollout = {},
                             RolloutAcceptance acceptance = {},
                             ConnectionMode mode = ConnectionMode::Rollout)
      : limits_(limits), rollout_(rollout), acceptance_(acceptance), mode_(mode) {}

  PostProcessed process(const Plan& raw, const StateValidityChecker& chk,
                        const TrailerAxleState& vehicle_pose) const;

  const SpeedLimits& limits() const { return limits_; }

 private:
  PostProcessed process_merging(const Plan& raw, const StateValidityChecker& chk,
                                const TrailerAxleState& vehicle_pose) const;

  SpeedLimits limits_;
  ClosedLoopRolloutParams rollout_;
  RolloutAcceptance acceptance_;
  ConnectionMode mode_;
};

}  // namespace dockpilot
