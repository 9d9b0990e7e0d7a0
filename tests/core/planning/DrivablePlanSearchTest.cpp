// core/planning/DrivablePlanSearch: a plan is a result only when it is drivable. The planners
// here are small Planner implementations with known plans (the interface's contract), so that
// which attempt wins is known exactly.
#include "planning/DrivablePlanSearch.hpp"

#include <gtest/gtest.h>

#include "PlanningTestScenes.hpp"
#include "collision/TwoLevelCollisionChecker.hpp"
#include "trajectory/SpeedProfile.hpp"

namespace dockpilot {
namespace {

// An empty yard; the slot's trailer axle at (30, 20) facing +x (the truck reverses in -x).
Scenario yard() {
  return testing_scenes::open_yard(30.0, {0.0, 0.0, 60.0, 20.0});
}

// A straight reverse from (start_x, y) to the slot, as a planner would return it.
class StraightReverse : public Planner {
 public:
  StraightReverse(double y_offset, PlanStatus status = PlanStatus::Solved)
      : y_offset_(y_offset), status_(status) {}
  std::string name() const override { return "straight" + std::to_string(calls); }
  Plan plan(const PlanningRequest& req) override {
    ++calls;
    seeds.push_back(req.seed);
    Plan p;
    p.planner = "straight";
    p.status = status_;
    p.vehicle = req.scenario.vehicle;
    if (status_ != PlanStatus::Solved) return p;
    Maneuver m;
    m.direction = Direction::Reverse;
    const double x0 = req.start.x, y = req.start.y + y_offset_;
    for (int i = 0; i <= 300; ++i) {
      const double x = x0 - (x0 - 30.0) * i / 300.0;
      const TrailerAxleState t{0.0, 0.0, x, y};
      m.samples.push_back(make_sample(to_truck_axle(t, p.vehicle), p.vehicle, (x0 - x), 0.0));
    }
    p.maneuvers.push_back(m);
    return p;
  }
  int calls = 0;
  std::vector<std::uint64_t> seeds;

 private:
  double y_offset_;
  PlanStatus status_;
};

TEST(DrivablePlanSearch, APlanThatCannotBeDrivenFromTheTruckIsNeverTheResult) {
  const Scenario s = yard();
  const TwoLevelCollisionChecker chk(s);
  StraightReverse off(6.0);  // 6 m beside the truck: the rollout cannot follow it
  StraightReverse good(0.0);
  const DrivablePlanSearch search({{&off, true}, {&good, true}});
  PlanningRequest req(s, chk);
  req.seed = 7;
  const DrivablePlanResult r = search.search(req, s.initial);
  ASSERT_TRUE(r.found());
  EXPECT_EQ(r.accepted_attempt, 1);
  EXPECT_EQ(r.attempts, 2);
  EXPECT_EQ(r.solved_attempts, 2);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_NE(r.failures[0].find("not drivable"), std::string::npos) << r.failures[0];
  EXPECT_TRUE(r.processed.plan.solved());
  const PlanSample& s0 = r.processed.plan.maneuvers.front().samples.front();
  EXPECT_NEAR(s0.x_trailer, s.initial.x, 1e-9);
  EXPECT_NEAR(s0.y_trailer, s.initial.y, 1e-9);
  EXPECT_GT(r.processed.plan.maneuvers.front().duration(), 0.0);  // speed profile applied
}

TEST(DrivablePlanSearch, OnlyUndrivablePlansGiveNoSolutionWithTheReason) {
  const Scenario s = yard();
  const TwoLevelCollisionChecker chk(s);
  StraightReverse off(6.0);
  const DrivablePlanSearch search({{&off, true}}, PlanPostProcessor(), 3);
  PlanningRequest req(s, chk);
  req.seed = 5;
  const DrivablePlanResult r = search.search(req, s.initial);
  EXPECT_FALSE(r.found());
  EXPECT_EQ(r.processed.plan.status, PlanStatus::NoSolution);
  EXPECT_TRUE(r.processed.plan.maneuvers.empty());
  EXPECT_NE(r.processed.why.find("no drivable plan after 3 attempts"), std::string::npos)
      << r.processed.why;
  // Every round another seed.
  ASSERT_EQ(off.seeds.size(), 3u);
  EXPECT_EQ(off.seeds[0], 5u);
  EXPECT_NE(off.seeds[1], off.seeds[0]);
  EXPECT_NE(off.seeds[2], off.seeds[1]);
}

TEST(DrivablePlanSearch, RequestFailuresAreNotRetriedAndTheBudgetIsKept) {
  const Scenario s = yard();
  const TwoLevelCollisionChecker chk(s);
  StraightReverse blocked(0.0, PlanStatus::StartInCollision);
  StraightReverse good(0.0);
  PlanningRequest req(s, chk);
  const DrivablePlanResult r =
      DrivablePlanSearch({{&blocked, true}, {&good, true}}).search(req, s.initial);
  EXPECT_FALSE(r.found());
  EXPECT_EQ(r.processed.plan.status, PlanStatus::StartInCollision);
  EXPECT_EQ(good.calls, 0);

  // should_stop fires after the first call: no further attempt.
  StraightReverse off(6.0);
  int polls = 0;
  req.should_stop = [&polls] { return ++polls > 0; };
  const DrivablePlanResult spent =
      DrivablePlanSearch({{&off, true}, {&good, true}}).search(req, s.initial);
  EXPECT_FALSE(spent.found());
  EXPECT_EQ(spent.attempts, 1);
  EXPECT_EQ(spent.processed.plan.status, PlanStatus::NoSolution);

  // A deterministic planner runs once however many rounds.
  StraightReverse det(6.0);
  req.should_stop = nullptr;
  (void)DrivablePlanSearch({{&det, false}}, PlanPostProcessor(), 5).search(req, s.initial);
  EXPECT_EQ(det.calls, 1);
}

}  // namespace
}  // namespace dockpilot
