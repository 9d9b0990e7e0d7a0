#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot::cli {

/// One attempt of one planner on one case.
struct PeerAttempt {
  std::string planner, case_name;
  int run = 0;
  bool solved = false;
  double ms = 0.0;
  double cost = 0.0;  ///< (4.12) of the plan
  int maneuvers = 0;
  int nodes = 0;
};

/// The summary row of one planner (the `planners[]` entry of `dockpilot bench plan --json`).
struct PeerRow {
  std::string name;
  int cases = 0, attempts = 0, solved = 0;
  double success_rate = 0.0, mean_ms = 0.0, p50_ms = 0.0, p95_ms = 0.0;
  double mean_cost = 0.0, max_cost = 0.0, mean_nodes = 0.0;
};

/// Runs the CL-RRT rows (`clrrt`, `clrrt_midpoint`) and the OMPL rows (`ompl_rrt`,
/// `ompl_kpiece1`, `ompl_sst`) of the planning benchmark: each named planner on every case,
/// `runs` times with seeds 1..runs, each attempt bounded by `budget_ms` of wall time. Progress
/// goes to stderr. For `dockpilot bench plan` (and `dockpilot bench clrrt`).
std::vector<PeerRow> run_peer_rows(const std::vector<std::string>& planners,
                                   const std::vector<std::pair<std::string, Scenario>>& cases,
                                   int runs, double budget_ms, std::vector<PeerAttempt>& attempts);

nlohmann::json peer_row_json(const PeerRow& r);

}  // namespace dockpilot::cli
