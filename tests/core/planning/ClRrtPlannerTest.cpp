#include "dockpilot/planning/ClRrtPlanner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "PlanningTestScenes.hpp"
#include "dockpilot/model/KinematicModel.hpp"

namespace dockpilot {
namespace {

using testing_scenes::aligned;
using testing_scenes::box;
using testing_scenes::dock_scene;

// Scene and its checker together (the problem points into the scene).
struct Case {
  Scenario scene;
  TwoLevelCollisionChecker checker;
  ClRrtProblem problem;
  explicit Case(Scenario s)
      : scene(std::move(s)), checker(scene), problem(make_clrrt_problem(scene)) {}
};

// Every pose collision-free, steering and its rate within the limits, hitch within the bound,
// each step reproduced by the model (3.1) driven in the plan's direction, the last pose exactly
// in the slot and the first within the goal tolerance of the start.
void expect_plan_invariants(const ClRrtResult& r, const ClRrtPlanner& planner,
                            const StateValidityChecker& checker, const ClRrtProblem& pb) {
  ASSERT_TRUE(r.solved());
  ASSERT_FALSE(r.maneuvers.empty());
  const VehicleParams& vp = planner.vehicle();
  const BranchSimulatorParams& sp = planner.params().simulation;
  const KinematicModel model(vp);
  for (std::size_t m = 0; m < r.maneuvers.size(); ++m) {
    const ClRrtManeuver& man = r.maneuvers[m];
    if (m > 0) {
      EXPECT_NE(man.direction, r.maneuvers[m - 1].direction);
      const TruckAxleState& a = r.maneuvers[m - 1].states.back();
      const TruckAxleState& b = man.states.front();
      EXPECT_NEAR(a.x, b.x, 1e-9);
      EXPECT_NEAR(a.y, b.y, 1e-9);
    }
    ASSERT_EQ(man.states.size(), man.steering.size());
    ASSERT_GE(man.states.size(), 2u);
    // The plan's maneuver was grown in the opposite direction; its step is that direction's.
    const bool plan_fwd = man.direction == Direction::Forward;
    const double dt = plan_fwd ? sp.dt_reverse : sp.dt_forward;
    const double v = plan_fwd ? -sp.speed_reverse : -sp.speed_forward;
    for (std::size_t i = 0; i < man.states.size(); ++i) {
      const TruckAxleState& s = man.states[i];
      EXPECT_TRUE(checker.is_valid(s)) << "maneuver " << m << " pose " << i;
      EXPECT_LE(std::abs(man.steering[i]), vp.alpha_max + 1e-12);
      EXPECT_LE(std::abs(hitch_angle(s.beta, s.delta)), vp.gamma_max + 1e-12);
      if (i == 0) continue;
      EXPECT_LE(std::abs(man.steering[i] - man.steering[i - 1]), vp.alpha_rate_max * dt + 1e-9);
      const TruckAxleState p = model.step(man.states[i - 1], v, man.steering[i], dt, 2);
      EXPECT_NEAR(p.x, s.x, 1e-6);
      EXPECT_NEAR(p.y, s.y, 1e-6);
      EXPECT_NEAR(p.beta, s.beta, 1e-6);
      EXPECT_NEAR(p.delta, s.delta, 1e-5);
    }
  }
  const TrailerAxleState end = to_trailer_axle(r.maneuvers.back().states.back(), vp);
  EXPECT_NEAR(end.x, pb.slot_root.x, 1e-9);
  EXPECT_NEAR(end.y, pb.slot_root.y, 1e-9);
  EXPECT_NEAR(end.delta, pb.slot_root.delta, 1e-9);
  EXPECT_NEAR(end.beta, pb.slot_root.beta, 1e-9);
  // The first maneuver is driven opposite to the goal run's tree direction.
  const bool goal_run_forward = r.maneuvers.front().direction == Direction::Reverse;
  const ClRrtGoalTolerance& tol =
      goal_run_forward ? planner.params().goal_forward : planner.params().goal_reverse;
  EXPECT_LE(r.start_error_distance, tol.distance + 1e-12);
  EXPECT_LE(r.start_error_beta, tol.beta + 1e-12);
  EXPECT_LE(r.start_error_delta, tol.delta + 1e-12);
  EXPECT_NEAR(r.start_error_beta,
              std::abs(wrap_angle(r.maneuvers.front().states.front().beta - pb.truck_target.beta)), 1e-12);
  EXPECT_GT(r.stats.cost, 0.0);
  EXPECT_LE(r.stats.cost, r.stats.cost_before_optimization + 1e-9);
}

TEST(ClRrtPlanner, DockingPlansSatisfyInvariants) {
  ClRrtPlanner planner(VehicleParams{});
  int solved = 0;
  for (const auto& st : {aligned(20.0, 35.0, 0.0), aligned(70.0, 38.0, std::numbers::pi),
                         aligned(30.0, 42.0, 0.3)}) {
    const Case c(dock_scene(st));
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const ClRrtResult r = planner.solve(c.problem, c.checker, seed);
      if (!r.solved()) continue;
      ++solved;
      expect_plan_invariants(r, planner, c.checker, c.problem);
    }
  }
  EXPECT_GE(solved, 11);
}

// OnlineClRrt's tree: every plan ends with root_straight of straight reverse travel into the
// slot (hitch angle and steering zero), and no pose driven in reverse has a hitch angle beyond
// max_reverse_driven_hitch; the plans still satisfy every invariant.
TEST(ClRrtPlanner, StraightSlotApproachAndGentleReverseCurves) {
  ClRrtParams p;
  p.root_straight = 20.0;
  p.max_reverse_driven_hitch = 0.22;
  ClRrtPlanner planner(VehicleParams{}, p);
  int solved = 0;
  for (const auto& st : {aligned(20.0, 35.0, 0.0), aligned(70.0, 38.0, std::numbers::pi)}) {
    const Case c(dock_scene(st));
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const ClRrtResult r = planner.solve(c.problem, c.checker, seed);
      if (!r.solved()) continue;
      ++solved;
      expect_plan_invariants(r, planner, c.checker, c.problem);
      const ClRrtManeuver& last = r.maneuvers.back();
      ASSERT_EQ(last.direction, Direction::Reverse);
      const TruckAxleState& end = last.states.back();
      double straight = 0.0;
      for (std::size_t i = last.states.size(); i-- > 1;) {
        const TruckAxleState& s = last.states[i];
        if (std::abs(hitch_angle(s.beta, s.delta)) > 1e-9 || std::abs(last.steering[i]) > 1e-12)
          break;
        straight = std::hypot(s.x - end.x, s.y - end.y);
        if (i + 1 < last.states.size()) {
          // On the slot's axis.
          EXPECT_NEAR(std::sin(end.beta) * (s.x - end.x) - std::cos(end.beta) * (s.y - end.y), 0.0,
                      1e-9);
        }
      }
      EXPECT_GE(straight, 19.0) << "seed " << seed;
      for (const ClRrtManeuver& m : r.maneuvers) {
        if (m.direction != Direction::Reverse) continue;
        for (const TruckAxleState& s : m.states)
          EXPECT_LE(std::abs(hitch_angle(s.beta, s.delta)), 0.22 + 1e-12);
      }
    }
  }
  EXPECT_GE(solved, 4);
}

// Item 3 of issue 13: the cost counts reverse metres twice (k_rev = 1). Among the same tree's
// solutions the cheaper one by length + reverse length never reverses more than the cheapest by
// length, so over seeds the plans reverse less than with the thesis's (4.12) (k_rev = 0).
TEST(ClRrtPlanner, ReverseMetresCostMoreThanForwardOnes) {
  auto reverse_length = [](const ClRrtResult& r) {
    double rev = 0.0;
    for (const ClRrtManeuver& m : r.maneuvers)
      if (m.direction == Direction::Reverse)
        for (std::size_t i = 1; i < m.states.size(); ++i)
          rev += std::hypot(m.states[i].x - m.states[i - 1].x, m.states[i].y - m.states[i - 1].y);
    return rev;
  };
  ClRrtParams weighted;
  weighted.root_straight = 20.0;
  ClRrtParams thesis = weighted;
  thesis.k_rev = 0.0;
  ASSERT_EQ(weighted.k_rev, 1.0);
  const Case c(dock_scene(aligned(70.0, 38.0, std::numbers::pi)));
  double rev_weighted = 0.0, rev_thesis = 0.0;
  int both = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const ClRrtResult a = ClRrtPlanner(VehicleParams{}, weighted).solve(c.problem, c.checker, seed);
    const ClRrtResult b = ClRrtPlanner(VehicleParams{}, thesis).solve(c.problem, c.checker, seed);
    if (!a.solved() || !b.solved()) continue;
    ++both;
    rev_weighted += reverse_length(a);
    rev_thesis += reverse_length(b);
  }
  ASSERT_GE(both, 4);
  EXPECT_LE(rev_weighted, rev_thesis);
  std::printf("reverse length over %d seeds: k_rev 1 %.1f m, k_rev 0 %.1f m\n", both,
              rev_weighted, rev_thesis);
}

TEST(ClRrtPlanner, SuccessRateOverSeeds) {
  // Statistical: 40 seeds from two starts; the planner must solve at least 90 %.
  ClRrtPlanner planner(VehicleParams{});
  int solved = 0, runs = 0;
  for (const auto& st : {aligned(20.0, 35.0, 0.0), aligned(60.0, 30.0, std::numbers::pi / 2)}) {
    const Case c(dock_scene(st));
    for (std::uint64_t seed = 100; seed < 120; ++seed, ++runs)
      solved += planner.solve(c.problem, c.checker, seed).solved() ? 1 : 0;
  }
  EXPECT_GE(solved, runs * 9 / 10) << solved << " of " << runs;
}

TEST(ClRrtPlanner, DeterministicForASeed) {
  ClRrtPlanner planner(VehicleParams{});
  const Case c(dock_scene());
  const ClRrtResult a = planner.solve(c.problem, c.checker, 7);
  const ClRrtResult b = planner.solve(c.problem, c.checker, 7);
  const ClRrtResult d = planner.solve(c.problem, c.checker, 8);
  ASSERT_TRUE(a.solved());
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  EXPECT_EQ(a.stats.nodes, b.stats.nodes);
  EXPECT_EQ(a.stats.cost, b.stats.cost);
  ASSERT_EQ(a.maneuvers.size(), b.maneuvers.size());
  for (std::size_t m = 0; m < a.maneuvers.size(); ++m) {
    ASSERT_EQ(a.maneuvers[m].states.size(), b.maneuvers[m].states.size());
    for (std::size_t i = 0; i < a.maneuvers[m].states.size(); ++i) {
      EXPECT_EQ(a.maneuvers[m].states[i].x, b.maneuvers[m].states[i].x);
      EXPECT_EQ(a.maneuvers[m].states[i].delta, b.maneuvers[m].states[i].delta);
    }
  }
  EXPECT_TRUE(d.stats.nodes != a.stats.nodes || d.stats.cost != a.stats.cost);
}

// A caller that rejects the best solution is offered the tree's further ones, cheapest first,
// each optimised and satisfying every invariant; without a predicate the result is unchanged.
TEST(ClRrtPlanner, RejectedSolutionsAreFollowedByTheTreesFurtherOnes) {
  ClRrtParams with;
  with.max_alternatives = 3;
  const ClRrtPlanner plain(VehicleParams{}), alt(VehicleParams{}, with);
  const Case c(dock_scene());
  int offered_more = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const ClRrtResult a = plain.solve(c.problem, c.checker, seed);
    const ClRrtResult b = alt.solve(c.problem, c.checker, seed);
    ASSERT_TRUE(a.solved());
    EXPECT_EQ(a.stats.cost, b.stats.cost);
    EXPECT_EQ(a.solution_rank, 0);
    EXPECT_TRUE(a.accepted);

    std::vector<double> costs;
    const ClRrtResult none = alt.solve(c.problem, c.checker, seed, {}, false,
                                       [&](const ClRrtResult& r) {
                                         EXPECT_EQ(r.solution_rank, static_cast<int>(costs.size()));
                                         expect_plan_invariants(r, alt, c.checker, c.problem);
                                         costs.push_back(r.stats.cost_before_optimization);
                                         return false;
                                       });
    ASSERT_TRUE(none.solved());
    EXPECT_FALSE(none.accepted);
    EXPECT_EQ(none.solution_rank, 0);  // the best comes back when every one is rejected
    EXPECT_EQ(none.maneuvers.front().states.front().x, a.maneuvers.front().states.front().x);
    EXPECT_EQ(none.stats.cost, a.stats.cost);  // the best one's cost, not the last offered
    EXPECT_EQ(static_cast<int>(costs.size()), std::min(a.stats.solutions, 1 + with.max_alternatives));
    for (std::size_t k = 1; k < costs.size(); ++k) EXPECT_LE(costs[k - 1], costs[k]);
    offered_more += costs.size() > 1;

    // Accepting the second: that one is returned.
    if (costs.size() > 1) {
      const ClRrtResult second = alt.solve(c.problem, c.checker, seed, {}, false,
                                           [](const ClRrtResult& r) { return r.solution_rank == 1; });
      EXPECT_TRUE(second.accepted);
      EXPECT_EQ(second.solution_rank, 1);
    }
  }
  EXPECT_GE(offered_more, 2);
  with.max_alternatives = -1;
  EXPECT_THROW(ClRrtPlanner(VehicleParams{}, with), std::invalid_argument);
}

TEST(ClRrtPlanner, StatusInvalidStartGoalCancelledNoSolution) {
  ClRrtPlanner planner(VehicleParams{});
  {
    // Start overlapping the parked trailer on the left.
    const Case c(dock_scene(aligned(41.0, 8.0, std::numbers::pi / 2)));
    EXPECT_EQ(planner.solve(c.problem, c.checker, 1).status, PlanStatus::StartInCollision);
  }
  {
    // Start folded beyond the hitch bound.
    TrailerAxleState folded = aligned(20.0, 35.0, 0.0);
    folded.beta = 1.0;
    const Case c(dock_scene(folded));
    EXPECT_EQ(planner.solve(c.problem, c.checker, 1).status, PlanStatus::StartInCollision);
  }
  {
    // Cancelled before any solution.
    const Case c(dock_scene());
    const auto r =
        planner.solve(c.problem, c.checker, 1, StopCondition::cancelled_when([] { return true; }));
    EXPECT_EQ(r.status, PlanStatus::Cancelled);
    EXPECT_TRUE(r.maneuvers.empty());
  }
  {
    // A pallet in the slot.
    Scenario s = dock_scene();
    s.obstacles.push_back(box("pallet", ObstacleType::Generic, 45.0, 10.0, 0.0, 1.2, 1.2));
    const Case c(std::move(s));
    EXPECT_EQ(planner.solve(c.problem, c.checker, 1).status, PlanStatus::GoalInCollision);
  }
  {
    // A wall across the yard: the start is unreachable; small budget -> NoSolution.
    Scenario s = dock_scene(aligned(20.0, 40.0, 0.0));
    s.obstacles.push_back(box("wall", ObstacleType::Generic, 45.0, 28.0, 0.0, 90.0, 1.0));
    const Case c(std::move(s));
    ClRrtParams p;
    p.iterations_per_tree = 150;
    p.max_trees = 2;
    const auto r = ClRrtPlanner(VehicleParams{}, p).solve(c.problem, c.checker, 1);
    EXPECT_EQ(r.status, PlanStatus::NoSolution);
    EXPECT_EQ(r.stats.trees, 2);
    EXPECT_EQ(r.stats.iterations, 300);
  }
}

TEST(ClRrtPlanner, CancelAfterASolutionReturnsIt) {
  ClRrtPlanner planner(VehicleParams{});
  const Case c(dock_scene());
  const ClRrtResult full = planner.solve(c.problem, c.checker, 3);
  ASSERT_TRUE(full.solved());
  // Stop once the iterations reach the full run's count, by which it had a solution: the
  // cancelled run returns a solved plan (the best so far) that satisfies the invariants.
  int polls = 0;
  const int limit = full.stats.iterations;
  const ClRrtResult r = planner.solve(c.problem, c.checker, 3,
                                        StopCondition::deadline([&] { return ++polls > limit; }));
  expect_plan_invariants(r, planner, c.checker, c.problem);
}

TEST(ClRrtPlanner, SamplingModesAllSolveOpenDock) {
  const Case c(dock_scene());
  for (ClRrtSampling mode :
       {ClRrtSampling::Standard, ClRrtSampling::Maze, ClRrtSampling::MidpointOnly}) {
    ClRrtParams p;
    p.sampling = mode;
    ClRrtPlanner planner(VehicleParams{}, p);
    int solved = 0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed)
      solved += planner.solve(c.problem, c.checker, seed).solved() ? 1 : 0;
    EXPECT_GE(solved, 4) << static_cast<int>(mode);
  }
}

TEST(ClRrtPlanner, RejectsBadParameters) {
  VehicleParams vp;
  ClRrtParams p;
  p.iterations_per_tree = 0;
  EXPECT_THROW(ClRrtPlanner(vp, p), std::invalid_argument);
  p = {};
  p.mu_b = 1.5;
  EXPECT_THROW(ClRrtPlanner(vp, p), std::invalid_argument);
  p = {};
  p.root_straight = -1.0;
  EXPECT_THROW(ClRrtPlanner(vp, p), std::invalid_argument);
  p = {};
  p.max_reverse_driven_hitch = 0.0;
  EXPECT_THROW(ClRrtPlanner(vp, p), std::invalid_argument);
}

TEST(ClRrtPlanner, ProblemFromScenario) {
  Scenario s;
  s.workspace = {0, 0, 50, 40};
  ParkingSlot slot;
  slot.id = "a";
  slot.pose = {10.0, 5.0, 1.5};
  s.slots.push_back(slot);
  s.target_slot = "a";
  s.initial = aligned(30.0, 30.0, 0.0);
  const ClRrtProblem p = make_clrrt_problem(s);
  EXPECT_EQ(p.slot_root.x, 10.0);
  EXPECT_EQ(p.slot_root.delta, 1.5);
  EXPECT_EQ(p.slot_root.beta, 1.5);
  EXPECT_EQ(p.truck_target.x, 30.0);
  s.target_slot = "b";
  EXPECT_THROW(make_clrrt_problem(s), std::invalid_argument);
}

}  // namespace
}  // namespace dockpilot
