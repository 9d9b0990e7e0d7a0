#include "dockpilot/planning/StopCondition.hpp"

#include <gtest/gtest.h>

#include <atomic>

namespace dockpilot {
namespace {

TEST(StopCondition, DefaultNeverStops) {
  const StopCondition never;
  EXPECT_TRUE(never.never());
  EXPECT_FALSE(never.stop_requested());
  EXPECT_EQ(never.reason(), StopReason::None);
  // An empty check is no check.
  EXPECT_TRUE(StopCondition::deadline({}).never());
  EXPECT_TRUE(StopCondition::cancelled_when({}).never());
}

TEST(StopCondition, DeadlineIsTheCallersClock) {
  bool expired = false;
  const StopCondition c = StopCondition::deadline([&expired] { return expired; });
  EXPECT_FALSE(c.stop_requested());
  expired = true;
  EXPECT_TRUE(c.stop_requested());
  EXPECT_EQ(c.reason(), StopReason::Deadline);
  EXPECT_EQ(c.stopped_status(), PlanStatus::TimeBudgetSpent);
}

TEST(StopCondition, CancelFlag) {
  std::atomic<bool> cancel{false};
  const StopCondition c = StopCondition::cancel_flag(cancel);
  EXPECT_FALSE(c.stop_requested());
  cancel.store(true);
  EXPECT_EQ(c.reason(), StopReason::Cancelled);
  EXPECT_EQ(c.stopped_status(), PlanStatus::Cancelled);
}

TEST(StopCondition, OrCombinationAndCancelWins) {
  std::atomic<bool> cancel{false};
  bool expired = false;
  const StopCondition c =
      StopCondition::deadline([&expired] { return expired; }) || StopCondition::cancel_flag(cancel);
  EXPECT_FALSE(c.stop_requested());
  expired = true;
  EXPECT_EQ(c.reason(), StopReason::Deadline);
  EXPECT_EQ(c.stopped_status(), PlanStatus::TimeBudgetSpent);
  // Both fired: the caller cancelled, whatever its clock says.
  cancel.store(true);
  EXPECT_EQ(c.reason(), StopReason::Cancelled);
  EXPECT_EQ(c.stopped_status(), PlanStatus::Cancelled);
  expired = false;
  EXPECT_EQ(c.reason(), StopReason::Cancelled);
}

TEST(StopCondition, CopiesShareTheTargets) {
  std::atomic<bool> cancel{false};
  const StopCondition a = StopCondition::cancel_flag(cancel);
  const StopCondition b = a || StopCondition();
  cancel.store(true);
  EXPECT_TRUE(a.stop_requested());
  EXPECT_TRUE(b.stop_requested());
}

}  // namespace
}  // namespace dockpilot
