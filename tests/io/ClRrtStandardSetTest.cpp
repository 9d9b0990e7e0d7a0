// CL-RRT on cases of the committed standard scenario set (docking, construction site, maze):
// a statistical success threshold over seeds, and the plan invariants on every solution.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "io/ScenarioJson.hpp"
#include "dockpilot/planning/ClRrtPlanner.hpp"

namespace dockpilot {
namespace {

Scenario load(const std::string& name) {
  return load_scenario_file(std::string(DOCKPILOT_SOURCE_DIR) + "/tests/data/scenarios/standard/" +
                            name + ".json");
}

class ClRrtStandardSet : public ::testing::TestWithParam<const char*> {};

TEST_P(ClRrtStandardSet, SolvesMostSeedsAndEveryPlanIsValid) {
  const Scenario scene = load(GetParam());
  const TwoLevelCollisionChecker checker(scene);
  const ClRrtProblem pb = make_clrrt_problem(scene);
  ClRrtParams params;
  if (scene.layout == Layout::Maze) params.sampling = ClRrtSampling::Maze;
  const ClRrtPlanner planner(scene.vehicle, params);
  const VehicleParams& vp = scene.vehicle;
  int solved = 0;
  const int seeds = 8;
  for (int seed = 1; seed <= seeds; ++seed) {
    const ClRrtResult r = planner.solve(pb, checker, static_cast<std::uint64_t>(seed));
    if (!r.solved()) continue;
    ++solved;
    for (const ClRrtManeuver& m : r.maneuvers) {
      for (std::size_t i = 0; i < m.states.size(); ++i) {
        ASSERT_TRUE(checker.is_valid(m.states[i])) << GetParam() << " seed " << seed;
        ASSERT_LE(std::abs(m.steering[i]), vp.alpha_max + 1e-12);
        ASSERT_LE(std::abs(hitch_angle(m.states[i].beta, m.states[i].delta)), vp.gamma_max);
      }
    }
    const TrailerAxleState end = to_trailer_axle(r.maneuvers.back().states.back(), vp);
    EXPECT_NEAR(end.x, pb.slot_root.x, 1e-9);
    EXPECT_NEAR(end.y, pb.slot_root.y, 1e-9);
    EXPECT_LE(r.start_error_distance, params.goal_reverse.distance + 1e-12);
  }
  EXPECT_GE(solved, seeds - 1) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Cases, ClRrtStandardSet,
                         ::testing::Values("docking_s1_p1_e01_c1", "docking_s1_p4_e05_c3",
                                           "construction_s1_p2_e02_c2", "maze_s1_p1_e01_c1"));

}  // namespace
}  // namespace dockpilot
