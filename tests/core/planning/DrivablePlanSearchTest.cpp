// core/dockpilot/planning/DrivablePlanSearch: a plan is a result only when it is drivable. The planners
// here are small Planner implementations with known plans (the interface's contract), so that
// which attempt wins is known exactly.
#include "dockpilot/planning/DrivablePlanSearch.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "PlanningTestScenes.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/trajectory/SpeedProfile.hpp"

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
  // The counters are the test's record of the calls, not planner state (plan() is const).
  Plan plan(const PlanningRequest& req, PlannerData* = nullptr) const override {
    ++calls;
    seeds.push_back(req.seed);
    Plan p;
    p.planner = "straight";
    p.status = status_;
    p.vehicle = req.scenario.vehicle;
    if (status_ != PlanStatus::Solved) return p;
    p.maneuvers.push_back(reverse(req, y_offset_, p.vehicle));
    // Further solutions offered in turn, as the CL-RRT offers those of its tree.
    if (!alternative_offsets.empty() && req.accept && !req.accept(p))
      for (double dy : alternative_offsets) {
        Plan alt = p;
        alt.maneuvers = {reverse(req, dy, p.vehicle)};
        if (req.accept(alt)) return alt;
      }
    return p;
  }
  static Maneuver reverse(const PlanningRequest& req, double dy, const VehicleParams& vp) {
    Maneuver m;
    m.direction = Direction::Reverse;
    const double x0 = req.start.x, y = req.start.y + dy;
    for (int i = 0; i <= 300; ++i) {
      const double x = x0 - (x0 - 30.0) * i / 300.0;
      const TrailerAxleState t{0.0, 0.0, x, y};
      m.samples.push_back(make_sample(to_truck_axle(t, vp), vp, (x0 - x), 0.0));
    }
    return m;
  }
  std::vector<double> alternative_offsets;  ///< lateral offsets of further solutions [m]
  mutable int calls = 0;
  mutable std::vector<std::uint64_t> seeds;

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

  // The stop condition fires after the first call: no further attempt.
  StraightReverse off(6.0);
  int polls = 0;
  req.stop = StopCondition::deadline([&polls] { return ++polls > 0; });
  const DrivablePlanResult spent =
      DrivablePlanSearch({{&off, true}, {&good, true}}).search(req, s.initial);
  EXPECT_FALSE(spent.found());
  EXPECT_EQ(spent.attempts, 1);
  EXPECT_EQ(spent.processed.plan.status, PlanStatus::NoSolution);

  // A deterministic planner runs once however many rounds.
  StraightReverse det(6.0);
  req.stop = StopCondition();
  (void)DrivablePlanSearch({{&det, false}}, PlanPostProcessor(), 5).search(req, s.initial);
  EXPECT_EQ(det.calls, 1);
}

TEST(DrivablePlanSearch, APlannersFurtherSolutionsAreTriedBeforeAnotherAttempt) {
  const Scenario s = yard();
  const TwoLevelCollisionChecker chk(s);
  StraightReverse first(6.0);
  first.alternative_offsets = {5.0, 0.0, 0.0};  // the second alternative is drivable
  StraightReverse good(0.0);
  PlanningRequest req(s, chk);
  const DrivablePlanResult r =
      DrivablePlanSearch({{&first, true}, {&good, true}}).search(req, s.initial);
  ASSERT_TRUE(r.found());
  EXPECT_EQ(r.accepted_attempt, 0);
  EXPECT_EQ(r.attempts, 1);
  EXPECT_EQ(good.calls, 0);
  ASSERT_EQ(r.failures.size(), 2u);  // the best and the first alternative
  EXPECT_NE(r.failures[1].find("solution 2"), std::string::npos) << r.failures[1];
  // The plan driven is the accepted alternative's (on the truck's line), not the best one's.
  EXPECT_NEAR(r.raw.maneuvers.front().samples.front().y_trailer, s.initial.y, 1e-9);
  EXPECT_NEAR(r.processed.plan.maneuvers.back().samples.back().y_trailer, s.initial.y, 0.05);
}

TEST(DrivablePlanSearch, ASearchThatFoundNothingIsNotRepeatedNorItsTighterVariant) {
  const Scenario s = yard();
  const TwoLevelCollisionChecker chk(s);
  StraightReverse loose(0.0, PlanStatus::NoSolution);
  StraightReverse tight(0.0, PlanStatus::NoSolution);
  StraightReverse last(6.0);  // solved, never drivable
  PlanningRequest req(s, chk);
  const DrivablePlanResult r =
      DrivablePlanSearch({{&loose, true}, {&tight, true, 0}, {&last, true}}, PlanPostProcessor(), 4)
          .search(req, s.initial);
  EXPECT_FALSE(r.found());
  EXPECT_EQ(loose.calls, 1);  // round 0 only
  EXPECT_EQ(tight.calls, 0);  // pointless after `loose` found nothing
  EXPECT_EQ(last.calls, 4);   // every round
  EXPECT_EQ(r.processed.plan.status, PlanStatus::NoSolution);

  // The last attempt keeps trying with new seeds even when it finds nothing.
  StraightReverse only(0.0, PlanStatus::NoSolution);
  (void)DrivablePlanSearch({{&only, true}}, PlanPostProcessor(), 3).search(req, s.initial);
  EXPECT_EQ(only.calls, 3);

  // A solution of the loose search keeps the tight one in play.
  StraightReverse loose_solved(6.0);
  StraightReverse tight_good(0.0);
  const DrivablePlanResult t =
      DrivablePlanSearch({{&loose_solved, true}, {&tight_good, true, 0}}).search(req, s.initial);
  ASSERT_TRUE(t.found());
  EXPECT_EQ(t.accepted_attempt, 1);

  // pointless_after must name an earlier attempt.
  EXPECT_THROW(DrivablePlanSearch({{&loose, true, 0}}), std::invalid_argument);
}


// Spins until the request's stop condition fires (the budget or the search's cancel).
class UntilStopped : public Planner {
 public:
  std::string name() const override { return "until-stopped"; }
  // The counters are the test's record of the calls, not planner state (plan() is const).
  Plan plan(const PlanningRequest& req, PlannerData* = nullptr) const override {
    ++calls;
    while (!req.stop.stop_requested()) std::this_thread::yield();
    Plan p;
    p.status = PlanStatus::TimeBudgetSpent;
    return p;
  }
  mutable std::atomic<int> calls{0};
};

// threads 2: the attempt after the running one runs beside it. The search concludes attempts
// in the same order (same result, failures and seeds as one thread), and an attempt started
// beside one that is accepted is cancelled through its stop condition, not waited for.
TEST(DrivablePlanSearch, ASecondThreadChangesNothingButTheWallTime) {
  const Scenario s = yard();
  const TwoLevelCollisionChecker chk(s);
  const TwoLevelCollisionChecker margin(s);
  PlanningRequest req(s, chk);
  req.seed = 11;
  DrivablePlanResult r[2];
  for (int threads : {1, 2}) {
    StraightReverse loose(0.0, PlanStatus::NoSolution);
    StraightReverse tight(0.0, PlanStatus::NoSolution);
    StraightReverse off(6.0);
    StraightReverse good(0.0);
    good.alternative_offsets = {3.0};
    r[threads - 1] = DrivablePlanSearch({{&loose, true}, {&tight, true, 0}, {&off, true},
                                         {&good, true}},
                                        PlanPostProcessor(), 3, threads)
                         .search(req, s.initial, &margin);
  }
  EXPECT_EQ(r[0].found(), r[1].found());
  EXPECT_EQ(r[0].attempts, r[1].attempts);
  EXPECT_EQ(r[0].failures, r[1].failures);
  EXPECT_EQ(r[0].accepted_attempt, r[1].accepted_attempt);
  EXPECT_EQ(r[0].accepted_seed, r[1].accepted_seed);
  EXPECT_EQ(r[1].accepted_attempt, 3);

  StraightReverse first(0.0);
  UntilStopped spinner;
  const DrivablePlanResult c =
      DrivablePlanSearch({{&first, true}, {&spinner, true}}, PlanPostProcessor(), 8, 2)
          .search(req, s.initial);
  ASSERT_TRUE(c.found());
  EXPECT_EQ(c.accepted_attempt, 0);
  EXPECT_EQ(c.attempts, 1);
  EXPECT_LE(spinner.calls.load(), 1);  // started beside `first` at most, then cancelled

  EXPECT_THROW(DrivablePlanSearch({{&first, true}}, PlanPostProcessor(), 8, 3),
               std::invalid_argument);
}

}  // namespace
}  // namespace dockpilot
