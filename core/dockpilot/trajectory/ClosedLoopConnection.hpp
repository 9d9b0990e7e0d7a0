#pragma once

#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/control/ForwardPurePursuit.hpp"
#include "dockpilot/control/ReversePurePursuitLq.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/plan/Plan.hpp"

namespace dockpilot {

/// Parameters of the closed-loop steering connection (4.5). Lengths [m], angles [rad], speeds
/// [m/s], times [s].
struct ClosedLoopConnectionParams {
  /// Below these start errors (guidance point distance to the plan's first pose, |beta| and
  /// |delta| differences) the connection does not operate: the controller absorbs the error.
  /// The thesis leaves the values open; these are below what the executor's success criteria
  /// (5.1) would notice (MO_lat 0.4 m) and above the IAM start residual (0: IAM starts exactly
  /// at the truck).
  double position_threshold = 0.05;
  double heading_threshold = 0.02;
  /// The simulation stops ("under a certain threshold of pose error", 4.5) once the guidance
  /// point is this close to the path and the guided body's heading this close to the path
  /// heading; in reverse the hitch angle must also be within merge_hitch of the plan's (the
  /// truck follows the trailer only through the hitch). In forward the trailer is not guided:
  /// the rest of the maneuver's trailer is re-integrated from the merged hitch angle instead.
  double merge_lateral = 0.02;
  double merge_heading = 0.01;
  double merge_hitch = 0.03;
  /// Merging must leave at least this much of the first maneuver (the guidance point's arc) so
  /// that the controller does not reach the maneuver end still converging.
  double min_remaining = 2.0;
  /// Simulated speeds (the cruise speeds of 6.3: the look-ahead (5.5) and the steering-rate
  /// bound act as they will when the plan is driven).
  double speed_forward = 2.78;
  double speed_reverse = -1.39;
  double dt = 0.02;            ///< [s] simulation and controller step (the kinematic model (3.1))
  double check_spacing = 0.3;  ///< [m] truck travel between swept collision checks
  double max_length = 80.0;    ///< [m] truck travel after which the connection gives up
  ForwardPurePursuitParams forward;    ///< Table 5.2
  ReversePurePursuitLqParams reverse;  ///< Table 5.2
};

enum class ConnectionStatus {
  NotNeeded,     ///< start error below the thresholds: the plan is returned unchanged
  Connected,     ///< the simulated connection was merged; the plan now starts at the vehicle
  NotConverged,  ///< the controller did not reach the path before the end of the first maneuver
  Collision,     ///< the simulated connection collides
  Jackknife,     ///< the simulated connection exceeds gamma_max
  InvalidPlan,   ///< unsolved plan, no maneuver, or a first maneuver with < 2 distinct points
};

/// Stable lower-case name ("not_needed", "connected", ...).
const char* to_string(ConnectionStatus s);

struct ConnectionResult {
  ConnectionStatus status = ConnectionStatus::InvalidPlan;
  /// Connected: the merged plan (first maneuver = simulated connection + untracked rest); any
  /// other status: the input plan unchanged.
  Plan plan;
  double start_distance = 0.0;  ///< [m] guidance point to the plan's first pose
  double start_beta = 0.0;      ///< [rad] |beta - beta_plan| at the start
  double start_delta = 0.0;     ///< [rad] |delta - delta_plan| at the start
  double length = 0.0;          ///< [m] truck travel of the simulated connection
  double merge_s = 0.0;         ///< [m] guidance arc of the first maneuver where it merged
  /// Connected: the first this many samples of the first maneuver are the simulated connection
  /// (the last of them is the merging pose); the rest is the plan's untracked part.
  std::size_t simulated_samples = 0;
  int collision_checks = 0;
};

/// Closed-loop steering connection (4.5, Figure 4.13). Planners leave a start residual (IAM a
/// junction residual, CL-RRT a start tolerance), and the real truck may have moved since the
/// plan was made. When the truck's pose is off the plan's first pose by more than the
/// thresholds, the path-following controller of the first maneuver's direction (forward:
/// adaptive pure pursuit on the truck rear axle (5.2)-(5.5); reverse: pure pursuit + LQ on the
/// trailer axle (5.6)-(5.15)) is simulated on the kinematic model (3.1) from the real pose,
/// referencing the first maneuver, until the pose error is under the merge tolerances. The
/// simulated states replace the tracked part of the first maneuver; the rest is kept. The
/// vehicle first steers at standstill (6.3.1) to the controller's first command, so the
/// simulated steering stays within alpha_max and alpha_rate_max. The connection is swept
/// collision-checked through the StateValidityChecker. The merged plan is continuous in pose
/// and curvature along the simulated part; the merging point keeps a jump below the merge
/// tolerances, which the beta-spline smoothing (4.6) removes. Deterministic and const.
class ClosedLoopConnection {
 public:
  explicit ClosedLoopConnection(const VehicleParams& vehicle,
                                ClosedLoopConnectionParams params = {});

  /// Connects `actual` (trailer-axle form) to maneuver `maneuver` of `plan` (0: the vehicle's
  /// pose to the plan's start; k > 0: the end pose of maneuver k - 1 to maneuver k, for a
  /// planner that leaves its residual at a maneuver junction, as IAM does at P2). "First
  /// maneuver" in this class's comments means that maneuver; the others are kept. `checker` may
  /// be null (no collision check). A maneuver index beyond the plan is InvalidPlan.
  ConnectionResult connect(const Plan& plan, const TrailerAxleState& actual,
                           const StateValidityChecker* checker, std::size_t maneuver = 0) const;

  const ClosedLoopConnectionParams& params() const { return params_; }

 private:
  VehicleParams vehicle_;
  ClosedLoopConnectionParams params_;
};

}  // namespace dockpilot
