#pragma once
// Shared by `dockpilot plan`, `run`, `bench plan` and `calibrate`: planner construction, the
// caller-owned time budget, and the post-processing chain of 1.4 (smoothing + re-check, speed
// profile).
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
  SmoothingStatus smoothing = SmoothingStatus::Rejected;
};

/// Smoothing (4.6) with re-collision-check (repair or keep the checked raw plan), then the
/// jerk-optimal speed profile (4.7).
PostProcessed post_process(const Plan& raw, const StateValidityChecker& chk);

/// {status, maneuvers (driven samples + e_lat + phase), metrics} of one executed run.
nlohmann::json execution_to_json(const Plan& plan, const ExecutionResult& r);

}  // namespace dockpilot::cli
