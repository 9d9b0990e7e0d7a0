// The contract every Planner keeps on the same problems (status semantics, plan shape). Each
// planner on main is listed in planners(); add new ones there.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "PlanningTestScenes.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/planning/AlgorithmSelector.hpp"
#include "dockpilot/planning/CascadePlanner.hpp"
#include "dockpilot/planning/ClRrtPathPlanner.hpp"
#include "dockpilot/planning/IamPlanner.hpp"
#include "dockpilot/planning/Planner.hpp"

namespace dockpilot {
namespace {

using testing_scenes::aligned;
using testing_scenes::dock_scene;

// A start in dock_scene() that every planner on main solves: IAM's driver-like scheme (forward
// past the slot, one reverse maneuver in) included, so the contract is checked for each of them.
const TrailerAxleState kSolvableStart = aligned(20.0, 21.0, 0.0);

// A selector that takes IAM for starts around kSolvableStart in dock_scene() (the fitted model in
// data/selector_v1.json is loaded at the edge; core tests do not read it).
SelectorModel selector_around_solvable_start() {
  const Scenario sc = dock_scene(kSolvableStart);
  SelectorModel m;
  m.start_mean = AlgorithmSelector::relative_start(sc.initial, sc.slots[0]);
  m.start_cov = Eigen::Vector4d(25.0, 25.0, 0.1, 0.1).asDiagonal();
  m.box_mean = Eigen::Vector4d(0.0, -20.0, 30.0, 20.0);
  m.box_cov = Eigen::Vector4d(0.01, 0.01, 0.01, 0.01).asDiagonal();
  return m;
}

struct Factory {
  const char* name;
  std::function<std::unique_ptr<Planner>()> make;
  /// Plan::planner of a solved plan: the planner itself, or the one a cascade delegated to.
  std::vector<std::string> producers;
};

std::vector<Factory> planners() {
  return {
      {"clrrt", [] { return std::make_unique<ClRrtPathPlanner>(); }, {"clrrt"}},
      {"clrrt_parallel",
       [] { return std::make_unique<ClRrtPathPlanner>(ClRrtParams{}, 2, 2, "clrrt_parallel"); },
       {"clrrt_parallel"}},
      {"iam", [] { return std::make_unique<IamPlanner>(VehicleParams{}); }, {"iam"}},
      {"cascade",
       [] {
         return std::make_unique<CascadePlanner>(
             AlgorithmSelector(selector_around_solvable_start()),
             std::make_unique<IamPlanner>(VehicleParams{}), std::make_unique<ClRrtPathPlanner>());
       },
       {"iam", "clrrt"}},
  };
}

class PlannerContract : public ::testing::TestWithParam<std::size_t> {
 protected:
  Factory f() const { return planners()[GetParam()]; }
};

TEST_P(PlannerContract, SolvedPlanEndsInTheSlotAndIsConsistent) {
  const Scenario scene = dock_scene(kSolvableStart);
  const TwoLevelCollisionChecker checker(scene);
  auto planner = f().make();
  PlanningRequest req(scene, checker);
  req.seed = 3;
  const Plan plan = planner->plan(req);
  ASSERT_TRUE(plan.solved()) << to_string(plan.status);
  const auto& producers = f().producers;
  EXPECT_NE(std::find(producers.begin(), producers.end(), plan.planner), producers.end())
      << plan.planner;
  ASSERT_FALSE(plan.maneuvers.empty());
  const PlanSample& last = plan.maneuvers.back().samples.back();
  EXPECT_NEAR(last.x_trailer, 45.0, 1e-6);
  EXPECT_NEAR(last.y_trailer, 6.0, 1e-6);
  EXPECT_NEAR(wrap_angle(last.delta - std::numbers::pi / 2), 0.0, 1e-6);
  EXPECT_NEAR(wrap_angle(last.beta - std::numbers::pi / 2), 0.0, 1e-6);
  for (std::size_t m = 0; m < plan.maneuvers.size(); ++m) {
    const Maneuver& man = plan.maneuvers[m];
    if (m > 0) {
      EXPECT_NE(man.direction, plan.maneuvers[m - 1].direction);
    }
    double prev_s = -1.0;
    for (const PlanSample& s : man.samples) {
      EXPECT_GE(s.s, prev_s);
      prev_s = s.s;
      EXPECT_LE(std::abs(s.steering), plan.vehicle.alpha_max + 1e-9);
      EXPECT_NEAR(s.curvature, std::tan(s.steering) / plan.vehicle.L2, 1e-9);
      EXPECT_TRUE(checker.is_valid(s.truck_state()));
    }
  }
  EXPECT_NEAR(plan.stats.cost, plan.path_cost(), 1e-9);
}

TEST_P(PlannerContract, StatusSemantics) {
  auto planner = f().make();
  {
    const Scenario scene = dock_scene();
    const TwoLevelCollisionChecker checker(scene);
    PlanningRequest req(scene, checker);
    req.target_slot = "no_such_slot";
    EXPECT_EQ(planner->plan(req).status, PlanStatus::InvalidInput);
  }
  {
    const Scenario scene = dock_scene(aligned(41.0, 8.0, std::numbers::pi / 2));
    const TwoLevelCollisionChecker checker(scene);
    const Plan p = planner->plan(PlanningRequest(scene, checker));
    EXPECT_EQ(p.status, PlanStatus::StartInCollision);
    EXPECT_TRUE(p.maneuvers.empty());
  }
  {
    Scenario scene = dock_scene();
    scene.obstacles.push_back(
        testing_scenes::box("pallet", ObstacleType::Generic, 45.0, 10.0, 0.0, 1.2, 1.2));
    const TwoLevelCollisionChecker checker(scene);
    EXPECT_EQ(planner->plan(PlanningRequest(scene, checker)).status, PlanStatus::GoalInCollision);
  }
  {
    const Scenario scene = dock_scene();
    const TwoLevelCollisionChecker checker(scene);
    PlanningRequest req(scene, checker);
    req.stop = StopCondition::deadline([] { return true; });
    const Plan p = planner->plan(req);
    // A planner may return a plan it had before polling; otherwise the budget is spent.
    EXPECT_TRUE(p.status == PlanStatus::TimeBudgetSpent || p.solved()) << to_string(p.status);
  }
  {
    // Cancel and deadline are told apart: a cancelled call says so.
    const Scenario scene = dock_scene();
    const TwoLevelCollisionChecker checker(scene);
    PlanningRequest req(scene, checker);
    const std::atomic<bool> cancel{true};
    req.stop = StopCondition::cancel_flag(cancel);
    const Plan p = planner->plan(req);
    EXPECT_TRUE(p.status == PlanStatus::Cancelled || p.solved()) << to_string(p.status);
  }
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerContract,
                         ::testing::Range<std::size_t>(0, planners().size()),
                         [](const auto& info) { return std::string(planners()[info.param].name); });

}  // namespace
}  // namespace dockpilot
