#include "dockpilot/planning/ParallelClRrt.hpp"

#include <gtest/gtest.h>

#include "PlanningTestScenes.hpp"

namespace dockpilot {
namespace {

using testing_scenes::aligned;
using testing_scenes::box;
using testing_scenes::dock_scene;

TEST(ParallelClRrt, SameResultForAnyThreadCountAndKeepsTheCheapest) {
  const Scenario scene = dock_scene();
  const TwoLevelCollisionChecker checker(scene);
  ClRrtParams p;
  p.iterations_per_tree = 400;
  ClRrtPlanner planner(VehicleParams{}, p);
  const ClRrtProblem pb = make_clrrt_problem(scene);
  const ClRrtResult one = ParallelClRrt(planner, 3, 1).solve(pb, checker, 9);
  const ClRrtResult two = ParallelClRrt(planner, 3, 2).solve(pb, checker, 9);
  ASSERT_TRUE(one.solved());
  EXPECT_EQ(one.stats.cost, two.stats.cost);
  EXPECT_EQ(one.stats.nodes, two.stats.nodes);
  EXPECT_EQ(one.stats.iterations, two.stats.iterations);
  ASSERT_EQ(one.maneuvers.size(), two.maneuvers.size());
  EXPECT_EQ(one.maneuvers.back().states.size(), two.maneuvers.back().states.size());

  // The pick is the cheapest of the individual trees, and the statistics are their sums.
  double cheapest = 1e300;
  int nodes = 0;
  for (int k = 0; k < 3; ++k) {
    const ClRrtResult r = planner.solve(pb, checker, ParallelClRrt::tree_seed(9, k));
    nodes += r.stats.nodes;
    if (r.solved()) cheapest = std::min(cheapest, r.stats.cost);
  }
  EXPECT_EQ(one.stats.cost, cheapest);
  EXPECT_EQ(one.stats.nodes, nodes);
}

TEST(ParallelClRrt, StatusWhenNoTreeSolves) {
  Scenario scene = dock_scene(aligned(20.0, 40.0, 0.0));
  scene.obstacles.push_back(box("wall", ObstacleType::Generic, 45.0, 28.0, 0.0, 90.0, 1.0));
  const TwoLevelCollisionChecker checker(scene);
  ClRrtParams p;
  p.iterations_per_tree = 60;
  p.max_trees = 1;
  ClRrtPlanner planner(VehicleParams{}, p);
  const ClRrtProblem pb = make_clrrt_problem(scene);
  EXPECT_EQ(ParallelClRrt(planner, 2, 2).solve(pb, checker, 1).status, PlanStatus::NoSolution);
  const StopCondition cancelled = StopCondition::cancelled_when([] { return true; });
  EXPECT_EQ(ParallelClRrt(planner, 2, 2).solve(pb, checker, 1, cancelled).status,
            PlanStatus::Cancelled);
  const StopCondition expired = StopCondition::deadline([] { return true; });
  EXPECT_EQ(ParallelClRrt(planner, 2, 2).solve(pb, checker, 1, expired).status,
            PlanStatus::TimeBudgetSpent);
  EXPECT_THROW(ParallelClRrt(planner, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace dockpilot
