// core/dockpilot/planning/PlanPostProcessor: the chain of 1.4 on a CL-RRT plan of the test dock scene.
// (The same chain through its server/io name on an IAM plan of the standard set:
// tests/io/PlanningPipelineTest.)
#include "dockpilot/planning/PlanPostProcessor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "PlanningTestScenes.hpp"
#include "dockpilot/planning/ClRrtPathPlanner.hpp"
#include "dockpilot/planning/ClRrtPlanner.hpp"

namespace dockpilot {
namespace {

using testing_scenes::dock_scene;

struct Fixture {
  Scenario scene = dock_scene();
  TwoLevelCollisionChecker checker{scene};
  Plan raw;
  Fixture() {
    ClRrtParams p;  // the product's tree (io::drivable_clrrt_params)
    p.root_straight = 20.0;
    p.max_reverse_driven_hitch = 0.35;
    const ClRrtPlanner planner(scene.vehicle, p);
    const ClRrtResult r = planner.solve(make_clrrt_problem(scene), checker, 1);
    raw = ClRrtPathPlanner::to_plan(r, scene.vehicle, "clrrt");
  }
};

double plan_duration(const Plan& p) {
  return p.maneuvers.back().samples.back().t;
}

TEST(PlanPostProcessor, ConnectsFromAnOffsetPoseSmoothsAndProfiles) {
  const Fixture f;
  ASSERT_TRUE(f.raw.solved());
  // The truck stands 0.4 m to the side of the plan's start (trailer-axle form).
  const PlanSample& s0 = f.raw.maneuvers.front().samples.front();
  TrailerAxleState pose = s0.trailer_state();
  pose.x += 0.4 * -std::sin(pose.delta);
  pose.y += 0.4 * std::cos(pose.delta);
  const PostProcessed pp = PlanPostProcessor().process(f.raw, f.checker, pose);
  ASSERT_TRUE(pp.drivable) << pp.why;
  EXPECT_EQ(pp.connection, ConnectionStatus::Connected);
  EXPECT_EQ(pp.rollout.status, RolloutStatus::Ok);
  const PlanSample& p0 = pp.plan.maneuvers.front().samples.front();
  EXPECT_NEAR(p0.x_trailer, pose.x, 1e-6);
  EXPECT_NEAR(p0.y_trailer, pose.y, 1e-6);
  // The end in the slot is kept within the rollout's acceptance; every maneuver starts and ends
  // at standstill and time runs on.
  const PlanSample& end = pp.plan.maneuvers.back().samples.back();
  const PlanSample& slot = f.raw.maneuvers.back().samples.back();
  EXPECT_LE(std::hypot(end.x_trailer - slot.x_trailer, end.y_trailer - slot.y_trailer),
            RolloutAcceptance{}.end_distance);
  double t_prev = -1.0;
  for (const Maneuver& m : pp.plan.maneuvers) {
    EXPECT_EQ(m.samples.front().v, 0.0);
    EXPECT_EQ(m.samples.back().v, 0.0);
    for (const PlanSample& s : m.samples) {
      EXPECT_GE(s.t, t_prev);
      t_prev = s.t;
      EXPECT_TRUE(f.checker.is_valid(s.truck_state()));
    }
  }
}

TEST(PlanPostProcessor, UsesItsSpeedLimits) {
  // The default leaves the controllers 60 % of the steering rate; a processor allowed 80 % drives
  // the same path faster, one allowed 20 % slower.
  const Fixture f;
  ASSERT_TRUE(f.raw.solved());
  const TrailerAxleState pose = f.raw.maneuvers.front().samples.front().trailer_state();
  EXPECT_DOUBLE_EQ(PlanPostProcessor::default_limits().steering_rate_fraction, 0.4);
  auto duration_with = [&](double fraction) {
    SpeedLimits l = PlanPostProcessor::default_limits();
    l.steering_rate_fraction = fraction;
    return plan_duration(PlanPostProcessor(l).process(f.raw, f.checker, pose).plan);
  };
  const double d2 = duration_with(0.2), d4 = duration_with(0.4), d8 = duration_with(0.8);
  EXPECT_GT(d2, d4);
  EXPECT_GT(d4, d8);
  EXPECT_DOUBLE_EQ(plan_duration(PlanPostProcessor().process(f.raw, f.checker, pose).plan), d4);
}

TEST(PlanPostProcessor, APlanEndingOffTheSlotOrCollidingIsNotDrivableAndSaysWhy) {
  const Fixture f;
  ASSERT_TRUE(f.raw.solved());
  // A truck 3 m beside the start: the rollout cannot reach the plan in time.
  TrailerAxleState pose = f.raw.maneuvers.front().samples.front().trailer_state();
  pose.x += 3.0 * -std::sin(pose.delta);
  pose.y += 3.0 * std::cos(pose.delta);
  const PostProcessed pp = PlanPostProcessor().process(f.raw, f.checker, pose);
  EXPECT_FALSE(pp.drivable);
  EXPECT_NE(pp.why.find("rollout"), std::string::npos) << pp.why;
}

TEST(PlanPostProcessor, UnsolvedPlanIsNotDrivable) {
  const Fixture f;
  ASSERT_TRUE(f.raw.solved());
  Plan none = f.raw;
  none.status = PlanStatus::NoSolution;
  const PostProcessed np = PlanPostProcessor().process(
      none, f.checker, none.maneuvers.front().samples.front().trailer_state());
  EXPECT_FALSE(np.drivable);
  EXPECT_NE(np.why.find("not solved"), std::string::npos) << np.why;
  EXPECT_EQ(np.plan.sample_count(), f.raw.sample_count());
}

}  // namespace
}  // namespace dockpilot
