#pragma once

#include <atomic>
#include <functional>
#include <vector>

#include "dockpilot/plan/Plan.hpp"

namespace dockpilot {

/// Why a StopCondition fires.
enum class StopReason {
  None,       ///< not asked to stop
  Cancelled,  ///< the caller cancelled the call (OMPL's ABORT)
  Deadline,   ///< the caller's time budget is spent (OMPL's TIMEOUT)
};

/// When a planning call has to stop: a value of checks any one of which ends the call (OMPL's
/// PlannerTerminationCondition and plannerOrTerminationCondition). Core reads no clock, so a
/// deadline is a check the caller supplies (the edge compares its own clock with its deadline
/// inside it); a cancel flag is an atomic the caller owns. Planners poll stop_requested()
/// between iterations and, stopped before a plan was found, return stopped_status(). Copies
/// share the checks' targets (flags, clocks) and nothing else; polling from several threads is
/// safe when the checks are (an atomic load, a steady-clock read).
class StopCondition {
 public:
  /// Never stops.
  StopCondition() = default;

  /// Fires once `expired` returns true: the caller's time source against its deadline.
  static StopCondition deadline(std::function<bool()> expired);
  /// Fires once `flag` is set. The flag must outlive the condition and its copies.
  static StopCondition cancel_flag(const std::atomic<bool>& flag);
  /// Fires once `cancelled` returns true (a cancel that is not a plain flag).
  static StopCondition cancelled_when(std::function<bool()> cancelled);

  /// Fires when either fires (OMPL's plannerOrTerminationCondition).
  friend StopCondition operator||(StopCondition a, const StopCondition& b);

  /// True once any check fires.
  bool stop_requested() const { return reason() != StopReason::None; }
  /// Which check fires now. A cancel wins over a deadline that has passed as well: a caller that
  /// cancelled wants to hear "cancelled" whatever its clock says.
  StopReason reason() const;
  /// The status of a call this condition ended before a plan was found: PlanStatus::Cancelled
  /// after a cancel, PlanStatus::TimeBudgetSpent otherwise (the deadline, or a check that has
  /// stopped firing since).
  PlanStatus stopped_status() const;
  /// True for a condition without checks (never stops).
  bool never() const { return checks_.empty(); }

 private:
  struct Check {
    StopReason reason = StopReason::Deadline;
    std::function<bool()> fires;
  };
  std::vector<Check> checks_;
};

}  // namespace dockpilot
