#pragma once
// Shared by `dockpilot plan`, `run`, `bench plan` and `calibrate`: option parsing, planner
// construction and the caller-owned time budget. Planner construction and the post-processing
// chain of 1.4 (closed-loop steering connection, smoothing + re-check, speed profile) live in
// server/io/PlanningPipeline, which the daemon uses too.
#include <chrono>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include "ArgCursor.hpp"
#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/execution/PlanExecutor.hpp"
#include "io/PlanningPipeline.hpp"
#include "dockpilot/plan/Plan.hpp"
#include "dockpilot/planning/Planner.hpp"
#include "dockpilot/scene/Scenario.hpp"
#include "dockpilot/trajectory/SpeedProfile.hpp"

namespace dockpilot::cli {

/// "iam", "cascade" or "clrrt" (io::make_planner). Throws std::invalid_argument naming --planner
/// for another name, or the file and field of a bad selector file.
std::unique_ptr<Planner> make_planner(const std::string& name, const VehicleParams& vehicle);

struct TimedPlan {
  Plan plan;
  double ms = 0.0;
};

/// Plans with a wall-clock budget (io::steady_deadline as the request's stop condition; core
/// reads no clock) and fills stats.planning_ms.
TimedPlan plan_with_budget(Planner& planner, const Scenario& sc, const StateValidityChecker& chk,
                           std::uint64_t seed, double budget_ms);

/// The command line that `plan` and `run` share.
struct PlanOptions {
  std::string scenario;             ///< SCENARIO.json (the positional argument)
  std::string planner = "cascade";  ///< --planner iam|cascade|clrrt
  std::uint64_t seed = 1;           ///< --seed
  double budget_ms = 2000.0;        ///< --budget-ms [ms] of wall-clock time
  int search_threads = 1;           ///< --search-threads 1|2 (DrivablePlanSearch)
};
/// Takes the current argument when it belongs to PlanOptions; false when it does not.
bool take_plan_option(ArgCursor& c, PlanOptions& o);
/// Loads nothing: plans `sc` under `o` (planner, seed, budget), before post-processing.
TimedPlan plan_scenario(const PlanOptions& o, const Scenario& sc, const StateValidityChecker& chk);

/// A drivable plan (io::make_drivable_planning, DrivablePlanSearch) for `o` within its budget:
/// planned from the scenario's start, post-processed from `vehicle_pose`. `ms` is the whole
/// search including post-processing (the end-to-end planning time).
struct DrivableTimedPlan {
  DrivablePlanResult result;
  double ms = 0.0;
};
DrivableTimedPlan plan_drivable(const PlanOptions& o, const Scenario& sc,
                                const StateValidityChecker& chk,
                                const TrailerAxleState& vehicle_pose);


/// `--start-offset dx,dy,dyaw`: the vehicle displaced from the scenario's start by (dx, dy) [m]
/// in the truck frame at the truck rear axle (x forward, y left) and rotated by dyaw [rad]
/// about it (truck and trailer together). Throws std::invalid_argument naming the option.
TrailerAxleState parse_start_offset_option(const std::string& value, const TrailerAxleState& start,
                                           const VehicleParams& vehicle);

/// {status, maneuvers (driven samples + e_lat + phase), metrics} of one executed run.
nlohmann::json execution_to_json(const Plan& plan, const ExecutionResult& r);

}  // namespace dockpilot::cli
