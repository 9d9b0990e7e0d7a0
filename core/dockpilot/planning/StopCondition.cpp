#include "dockpilot/planning/StopCondition.hpp"

#include <utility>

namespace dockpilot {

StopCondition StopCondition::deadline(std::function<bool()> expired) {
  StopCondition c;
  if (expired) c.checks_.push_back({StopReason::Deadline, std::move(expired)});
  return c;
}

StopCondition StopCondition::cancel_flag(const std::atomic<bool>& flag) {
  StopCondition c;
  c.checks_.push_back({StopReason::Cancelled, [&flag] { return flag.load(); }});
  return c;
}

StopCondition StopCondition::cancelled_when(std::function<bool()> cancelled) {
  StopCondition c;
  if (cancelled) c.checks_.push_back({StopReason::Cancelled, std::move(cancelled)});
  return c;
}

StopCondition operator||(StopCondition a, const StopCondition& b) {
  a.checks_.insert(a.checks_.end(), b.checks_.begin(), b.checks_.end());
  return a;
}

StopReason StopCondition::reason() const {
  for (const Check& c : checks_)
    if (c.reason == StopReason::Cancelled && c.fires()) return StopReason::Cancelled;
  for (const Check& c : checks_)
    if (c.reason == StopReason::Deadline && c.fires()) return StopReason::Deadline;
  return StopReason::None;
}

PlanStatus StopCondition::stopped_status() const {
  for (const Check& c : checks_)
    if (c.reason == StopReason::Cancelled && c.fires()) return PlanStatus::Cancelled;
  return PlanStatus::TimeBudgetSpent;
}

}  // namespace dockpilot
