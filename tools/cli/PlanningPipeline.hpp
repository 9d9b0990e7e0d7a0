#pragma once
// Shared by `dockpilot plan`, `run`, `bench plan` and `calibrate`: planner construction, the
// caller-owned time budget, and the post-processing chain of 1.4 (closed-loop steering
// connection, smoothing + re-check, speed profile).
#include <chrono>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include "collision/StateValidityChecker.hpp"
#include "execution/PlanExecutor.hpp"
#include "plan/Plan.hpp"
#include "planning/Planner.hpp"
#include "scene/Scenario.hpp"
#include "trajectory/BetaSplineSmoother.hpp"
#include "trajectory/ClosedLoopConnection.hpp"
#include "trajectory/SpeedProfile.hpp"

namespace dockpilot::cli {

/// `--seed` value: a non-negative integer. Throws std::invalid_argument naming the option.
std::uint64_t parse_seed_option(const std::string& value);
/// `--budget-ms` value: a finite number > 0. Throws std::invalid_argument naming the option.
double parse_budget_ms_option(const std::string& value);

/// "iam", "cascade" or "clrrt". Throws std::invalid_argument for another name or a bad selector
/// file (the message names the file and field).
std::unique_ptr<Planner> make_planner(const std::string& name, const VehicleParams& vehicle);

struct TimedPlan {
  Plan plan;
  double ms = 0.0;
};

/// Plans with a wall-clock budget (the deadline is checked through should_stop; core reads no
/// clock) and fills stats.planning_ms.
TimedPlan plan_with_budget(Planner& planner, const Scenario& sc, const StateValidityChecker& chk,
                           std::uint64_t seed, double budget_ms);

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
  /// False when the plan must not be driven from `vehicle_pose`: unsolved, or the steering
  /// connection from the vehicle collides or jackknifes.
  bool drivable = false;
};

/// The speed limits of post_process(): the comfort limits of 4.7 (SpeedLimits defaults), and
/// the cruise speed may demand at most 40 % of alpha_rate_max on the steepest curvature change
/// (SpeedLimits::steering_rate_fraction), leaving the controllers 60 %. On the lagged plant
/// (0.2 s steering lag + 0.1 s dead time) plans demanding 80 % let the forward controller fall
/// up to 0.3 m behind an M1/M2 curvature reversal at 2.45 m/s and 5 of 22 executed IAM plans
/// missed the field-test figures (`dockpilot bench plan`, docs/bench_plan.md); runs take about
/// 20 % longer.
SpeedLimits post_process_speed_limits();

/// The chain of 1.4 for a plan and the vehicle's real pose (trailer-axle form): closed-loop
/// steering connection (4.5) when the pose is off the plan's start (a connection that cannot
/// converge within the first maneuver leaves the plan unchanged for the controller to absorb;
/// one that collides or jackknifes makes the plan not drivable); the same connection at every
/// maneuver junction whose next maneuver does not start at the previous one's end pose (IAM
/// leaves its M1/M2 residual there; a junction connection that fails leaves the residual to
/// the controller, as before); smoothing (4.6) with
/// re-collision-check (repair or keep the checked plan), then the jerk-optimal speed profile
/// (4.7).
PostProcessed post_process(const Plan& raw, const StateValidityChecker& chk,
                           const TrailerAxleState& vehicle_pose);

/// `--start-offset dx,dy,dyaw`: the vehicle displaced from the scenario's start by (dx, dy) [m]
/// in the truck frame at the truck rear axle (x forward, y left) and rotated by dyaw [rad]
/// about it (truck and trailer together). Throws std::invalid_argument naming the option.
TrailerAxleState parse_start_offset_option(const std::string& value, const TrailerAxleState& start,
                                           const VehicleParams& vehicle);

/// {status, maneuvers (driven samples + e_lat + phase), metrics} of one executed run.
nlohmann::json execution_to_json(const Plan& plan, const ExecutionResult& r);

}  // namespace dockpilot::cli
