#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/path/ReferencePath.hpp"

namespace dockpilot {

/// One dense sample of a planned (or driven) maneuver. World frame ENU [m], yaw CCW from +x
/// [rad].
struct PlanSample {
  double s = 0.0;          ///< [m] arc length travelled by the truck rear axle since the
                           ///< maneuver start (>= 0, non-decreasing, in either direction)
  double t = 0.0;          ///< [s] time since the start of the plan (0 until a speed profile
                           ///< has been applied)
  double x_truck = 0.0;    ///< [m] truck rear axle x
  double y_truck = 0.0;    ///< [m] truck rear axle y
  double x_trailer = 0.0;  ///< [m] trailer axle x
  double y_trailer = 0.0;  ///< [m] trailer axle y
  double beta = 0.0;       ///< [rad] truck yaw
  double delta = 0.0;      ///< [rad] trailer yaw
  double curvature = 0.0;  ///< [1/m] truck curvature K = tan(steering) / L2 (3.1), i.e.
                           ///< d(beta)/d(signed travel); > 0 turns the truck left when driving
                           ///< forward
  double steering = 0.0;   ///< [rad] road-wheel steering angle
  double v = 0.0;          ///< [m/s] truck speed, > 0 forward, < 0 reverse

  TruckAxleState truck_state() const { return {beta, delta, x_truck, y_truck}; }
  TrailerAxleState trailer_state() const { return {beta, delta, x_trailer, y_trailer}; }
};

/// Fills a sample's poses from the truck-axle form (exact conversion).
PlanSample make_sample(const TruckAxleState& s, const VehicleParams& p, double arc,
                       double curvature);

/// One maneuver: a single driving direction between two standstills.
struct Maneuver {
  Direction direction = Direction::Forward;
  /// What the truck does: the states to drive through, checked collision-free.
  std::vector<PlanSample> samples;
  /// What the controllers follow, when `samples` is their closed-loop prediction along it
  /// (ClosedLoopRollout, 4.3): following this reference from the maneuver's start reproduces
  /// `samples` on model (3.1), whereas following `samples` themselves would cut their curves a
  /// second time (pure pursuit converges inside a curve it is given). Empty: the samples are
  /// the reference. The lateral error of (5.1) is always measured to `samples`.
  std::vector<PlanSample> reference;

  double length() const { return samples.empty() ? 0.0 : samples.back().s; }
  double duration() const {
    return samples.size() < 2 ? 0.0 : samples.back().t - samples.front().t;
  }
};

/// Why a planner did (not) produce a plan: the one status vocabulary of every planner (IAM,
/// CL-RRT, cascade, drivable search). Expected outcomes are values, not exceptions. "Start" is
/// the truck-trailer's configuration and "goal" the one in the slot, whichever way a planner
/// searches (the CL-RRT grows its tree from the slot).
enum class PlanStatus {
  Solved,            ///< a collision-free plan ending exactly in the slot
  StartInCollision,  ///< the initial configuration is not valid (in collision, outside the
                     ///< workspace or beyond the hitch bound)
  GoalInCollision,   ///< the final configuration in the slot is not valid
  NoEscape,          ///< IAM: no collision-free escape maneuver M4 from the slot
  NoSolution,        ///< no M1/M2 (IAM) or no path (sampling) within the bounds
  TimeBudgetSpent,   ///< the caller's deadline passed before a plan was found
  Cancelled,         ///< the caller cancelled the call before a plan was found
  NotSelected,       ///< cascade: the selector chose a planner that is not available
  InvalidInput,      ///< the request is malformed (unknown target slot, ...)
};

/// Stable lower-case name of a status ("solved", "start_in_collision", ...).
const char* to_string(PlanStatus s);

/// Effort and quality figures of one planning call. Wall-clock time is not measured in core (no
/// clock); the edge fills planning_ms.
struct PlanStats {
  int iterations = 0;        ///< outer iterations (IAM: K3 levels tried; RRT: expansions)
  int evaluations = 0;       ///< cost-function / simulation evaluations
  int collision_checks = 0;  ///< StateValidityChecker calls
  int nodes = 0;             ///< tree nodes (sampling planners), 0 for IAM
  double cost = 0.0;         ///< path cost: total truck arc length [m] plus direction-change
                             ///< penalty (see Plan::path_cost)
  double final_error = 0.0;  ///< residual start-pose error the plan leaves to the steering
                             ///< connection [m + rad] (IAM: sqrt of the M1/M2 cost)
  double planning_ms = 0.0;  ///< [ms] wall-clock planning time, filled by the caller
  // Selector figures of the cascade (NaN when the cascade was not used).
  double mu_l = 0.0;        ///< (4.3) likelihood figure
  double rho_obs = 0.0;     ///< (4.4) obstacle density
  bool iam_chosen = false;  ///< the cascade selector chose IAM
};

/// A plan: maneuvers in driving order (first maneuver starts at the vehicle, last ends in the
/// slot), the planner that made it, its status and statistics, and the vehicle it is for.
struct Plan {
  std::string planner;
  PlanStatus status = PlanStatus::NoSolution;
  PlanStats stats;
  VehicleParams vehicle;
  std::vector<Maneuver> maneuvers;

  bool solved() const { return status == PlanStatus::Solved; }
  /// Total truck arc length [m], reverse metres counted twice (half the cruise speed, 6.3), + 5 m
  /// per direction change (a stop and re-steer costs time): ClRrtParams' k_rev = 1, k_c = 5.
  double path_cost() const;
  std::size_t sample_count() const;
};

/// The reference a controller follows in maneuver m: truck rear axle forward, trailer axle in
/// reverse (5.1), arc length and heading along the direction of travel. Consecutive duplicate
/// points are dropped. Throws std::invalid_argument when fewer than two distinct points remain.
ReferencePath reference_path(const Maneuver& m);

/// The path the controllers follow in maneuver m: reference_path of m.reference when the
/// maneuver carries one, else of its samples. Same throws.
ReferencePath controller_path(const Maneuver& m);

}  // namespace dockpilot
