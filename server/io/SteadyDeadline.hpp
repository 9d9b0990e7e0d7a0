#pragma once
// The edge's clock for the planners of core (which read none): every wall-clock budget of the
// command line and the daemon is one of these StopConditions.
#include <chrono>

#include "dockpilot/planning/StopCondition.hpp"

namespace dockpilot::io {

/// Fires once std::chrono::steady_clock reaches `until` (StopReason::Deadline).
StopCondition steady_deadline(std::chrono::steady_clock::time_point until);

/// Fires once `budget_s` [s] of steady-clock time have passed since `from`.
StopCondition steady_deadline(double budget_s, std::chrono::steady_clock::time_point from);

}  // namespace dockpilot::io
