#pragma once

#include <cstddef>
#include <vector>

#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/control/ForwardPurePursuit.hpp"
#include "dockpilot/control/ReversePurePursuitLq.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/plan/Plan.hpp"

namespace dockpilot {

/// Parameters of the closed-loop rollout. Lengths [m], speeds [m/s], times [s], angles [rad].
struct ClosedLoopRolloutParams {
  /// Simulated speeds: the cruise speeds of 6.3, so the look-ahead (5.5) and the steering-rate
  /// bound act as they will when the plan is driven.
  double speed_forward = 2.78;
  double speed_reverse = -1.39;
  double dt = 0.02;              ///< [s] controller and model (3.1) step
  double sample_spacing = 0.10;  ///< [m] truck travel between recorded samples (and checks)
  /// [m] the rollout is abandoned when the guidance point is this far from the reference: the
  /// reference is not one the controller can follow from here.
  double max_lateral_error = 2.0;
  /// A maneuver's rollout may travel at most this factor times its reference length (plus
  /// 10 m) before it counts as not converging (a controller circling, never reaching the end).
  double max_length_factor = 2.0;
  /// [m/s] lowest |speed| taken from a speed schedule (roll_out's `schedule`): the profiles of
  /// 4.7 start and end at standstill, where the rollout would not advance.
  double min_scheduled_speed = 0.2;
  /// [s] longest step of a scheduled rollout, which steps the cruise-speed travel per step
  /// (|cruise| dt / |v|) at lower speeds
  double max_scheduled_dt = 0.08;
  ForwardPurePursuitParams forward;    ///< Table 5.2
  ReversePurePursuitLqParams reverse;  ///< Table 5.2
};

enum class RolloutStatus {
  Ok,           ///< every maneuver rolled out to its end
  Collision,    ///< the rolled-out footprint is not valid (checker)
  Jackknife,    ///< |gamma| exceeded gamma_max
  Diverged,     ///< lateral error beyond max_lateral_error, or the end was never reached
  InvalidPlan,  ///< unsolved, empty, or a maneuver without two distinct points
};
const char* to_string(RolloutStatus s);

struct RolloutResult {
  RolloutStatus status = RolloutStatus::InvalidPlan;
  /// Ok: the rolled-out plan (same planner, status, stats, vehicle, directions; samples are the
  /// simulated states with t = 0 and v = 0, before a speed profile). Otherwise empty maneuvers.
  Plan plan;
  int failed_maneuver = -1;   ///< index of the maneuver that failed, -1 when Ok
  double start_offset = 0.0;  ///< [m] guidance point of the start to the reference start
  double end_distance = 0.0;  ///< [m] final guidance point to the reference's end guidance point
  double end_delta = 0.0;     ///< [rad] |trailer yaw - reference end trailer yaw|
  double end_beta = 0.0;      ///< [rad] |truck yaw - reference end truck yaw|
  double max_lateral = 0.0;   ///< [m] largest |lateral error| over the rollout
  /// [m] per maneuver: the rolled-out end's guidance point to the reference maneuver's end one
  std::vector<double> maneuver_end_distance;
  int collision_checks = 0;
};

/// Closed-loop rollout of a whole plan from the vehicle's actual state: the path-following
/// controllers of chapter 5 (forward: adaptive pure pursuit (5.2)-(5.5); reverse: pure pursuit +
/// LQ on the trailer axle (5.6)-(5.15)) drive the kinematic model (3.1) along every maneuver of
/// the reference, each maneuver from the state the previous one ended in, with the standstill
/// steering of 6.3.1 at each maneuver start. The recorded states become the plan to drive.
///
/// This is the closed-loop prediction CL-RRT is built on (4.3), applied to the finished plan:
/// by construction the result starts exactly at the vehicle, is continuous at every junction
/// (truck and trailer), follows (3.1) along every maneuver with steering within alpha_max and
/// alpha_rate_max (the controllers' limiter), and is a path the same controllers can follow
/// without a start or junction residual. It replaces the merging connection of 4.5, whose
/// merging jump and "not converged within the first maneuver" cases left plans that started
/// off the truck. The rollout is swept collision-checked through `checker` between recorded
/// samples. Deterministic and const.
class ClosedLoopRollout {
 public:
  explicit ClosedLoopRollout(const VehicleParams& vehicle, ClosedLoopRolloutParams params = {});

  /// Rolls `reference` out from `actual` (trailer-axle form). `checker` may be null.
  ///
  /// `schedule`, when given, is a plan with the same maneuvers whose samples carry the speed
  /// profile of 4.7 (typically the previous rollout, profiled): each maneuver is simulated at
  /// the scheduled |v| at the truck's travelled arc instead of the cruise speed. The
  /// steering-rate limit binds per second, so a rollout at cruise speed predicts a smoother
  /// path than the truck drives at the slower profiled speeds; at the scheduled speeds the
  /// prediction is the one the follower reproduces. Throws std::invalid_argument when the
  /// schedule's maneuver count differs.
  RolloutResult roll_out(const Plan& reference, const TrailerAxleState& actual,
                         const StateValidityChecker* checker,
                         const Plan* schedule = nullptr) const;

  const ClosedLoopRolloutParams& params() const { return params_; }

 private:
  VehicleParams vehicle_;
  ClosedLoopRolloutParams params_;
};

}  // namespace dockpilot
