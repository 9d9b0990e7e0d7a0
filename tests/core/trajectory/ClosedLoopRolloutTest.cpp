// core/dockpilot/trajectory/ClosedLoopRollout: the drivability contract of issue 13 on CL-RRT plans of the
// test dock scene rolled out from the truck's pose (exact start, continuous junctions, model
// (3.1) between samples, steering limits, collision-free by the exact reference).
#include "dockpilot/trajectory/ClosedLoopRollout.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../planning/PlanningTestScenes.hpp"
#include "dockpilot/collision/ExactCollisionReference.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/model/KinematicModel.hpp"
#include "dockpilot/planning/ClRrtPathPlanner.hpp"
#include "dockpilot/planning/ClRrtPlanner.hpp"

namespace dockpilot {
namespace {

using testing_scenes::dock_scene;
constexpr double kDeg = std::numbers::pi / 180.0;

Plan clrrt_plan(const Scenario& scene, const StateValidityChecker& chk, std::uint64_t seed) {
  ClRrtParams p;
  p.root_straight = 20.0;  // the product's settings (io::drivable_clrrt_params)
  p.max_reverse_driven_hitch = 0.35;
  const ClRrtPlanner planner(scene.vehicle, p);
  return ClRrtPathPlanner::to_plan(planner.solve(make_clrrt_problem(scene), chk, seed),
                                   scene.vehicle, "clrrt");
}

// Every property the issue asks of a plan handed to a run; ADD_FAILUREs name the first breach.
void expect_drivable(const Plan& plan, const TrailerAxleState& actual, const Scenario& scene) {
  const VehicleParams& v = scene.vehicle;
  ASSERT_TRUE(plan.solved());
  ASSERT_FALSE(plan.maneuvers.empty());
  const PlanSample& s0 = plan.maneuvers.front().samples.front();
  EXPECT_LE(std::hypot(s0.x_trailer - actual.x, s0.y_trailer - actual.y), 0.01);
  EXPECT_LE(std::abs(wrap_angle(s0.beta - actual.beta)), 0.1 * kDeg);
  EXPECT_LE(std::abs(wrap_angle(s0.delta - actual.delta)), 0.1 * kDeg);
  const ExactCollisionReference exact(scene);
  const KinematicModel model(v);
  for (std::size_t k = 0; k < plan.maneuvers.size(); ++k) {
    const Maneuver& m = plan.maneuvers[k];
    ASSERT_GE(m.samples.size(), 2u);
    if (k > 0) {
      const PlanSample& a = plan.maneuvers[k - 1].samples.back();
      const PlanSample& b = m.samples.front();
      EXPECT_LE(std::hypot(a.x_truck - b.x_truck, a.y_truck - b.y_truck), 0.01) << k;
      EXPECT_LE(std::hypot(a.x_trailer - b.x_trailer, a.y_trailer - b.y_trailer), 0.01) << k;
      EXPECT_LE(std::abs(wrap_angle(a.beta - b.beta)), 0.2 * kDeg) << k;
      EXPECT_LE(std::abs(wrap_angle(a.delta - b.delta)), 0.2 * kDeg) << k;
    }
    const double dir = m.direction == Direction::Forward ? 1.0 : -1.0;
    for (std::size_t i = 0; i < m.samples.size(); ++i) {
      const PlanSample& p = m.samples[i];
      ASSERT_LE(std::abs(p.steering), v.alpha_max + 1e-9) << k << "/" << i;
      ASSERT_LE(std::abs(hitch_angle(p.beta, p.delta)), v.gamma_max) << k << "/" << i;
      ASSERT_FALSE(exact.exact_collides(p.truck_state())) << k << "/" << i;
      if (i == 0) continue;
      // (3.1): the previous sample driven over the truck arc between them with its curvature.
      const PlanSample& q = m.samples[i - 1];
      const double ds = p.s - q.s;
      ASSERT_GT(ds, 0.0);
      const TruckAxleState x = model.step(q.truck_state(), dir, std::atan(q.curvature * v.L2), ds);
      ASSERT_LE(std::hypot(x.x - p.x_truck, x.y - p.y_truck), 0.01) << k << "/" << i;
      const TrailerAxleState t = to_trailer_axle(x, v);
      ASSERT_LE(std::hypot(t.x - p.x_trailer, t.y - p.y_trailer), 0.01) << k << "/" << i;
    }
  }
}

TEST(ClosedLoopRollout, PlansFromTheTrucksPoseMeetTheDrivabilityContract) {
  const Scenario scene = dock_scene();
  const TwoLevelCollisionChecker chk(scene);
  const ClosedLoopRollout rollout(scene.vehicle);
  int ok = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Plan raw = clrrt_plan(scene, chk, seed);
    ASSERT_TRUE(raw.solved()) << seed;
    // The CL-RRT's start tolerance (Table 6.3) leaves the raw plan off the truck.
    const RolloutResult r = rollout.roll_out(raw, scene.initial, &chk);
    if (r.status != RolloutStatus::Ok) {
      // Between the parked trailers some rollouts touch a safety zone: refused, never returned.
      EXPECT_TRUE(r.plan.maneuvers.empty());
      continue;
    }
    ++ok;
    SCOPED_TRACE(seed);
    expect_drivable(r.plan, scene.initial, scene);
    EXPECT_EQ(r.plan.maneuvers.size(), raw.maneuvers.size());
    for (std::size_t k = 0; k < raw.maneuvers.size(); ++k)
      EXPECT_EQ(r.plan.maneuvers[k].direction, raw.maneuvers[k].direction);
    // It ends where the plan does (the slot), within the acceptance of the post-processing.
    EXPECT_LT(r.end_distance, 0.04);
    EXPECT_LT(r.end_delta, 1.0 * kDeg);
  }
  // Seeds 2-4 of this scene roll out into the neighbours' 0.5 m safety zones (the search then
  // tries other seeds); at least one of four must be drivable.
  EXPECT_GE(ok, 1);
}

TEST(ClosedLoopRollout, AnOffsetTruckIsRolledOutFromWhereItStands) {
  const Scenario scene = dock_scene();
  const TwoLevelCollisionChecker chk(scene);
  const Plan raw = clrrt_plan(scene, chk, 1);
  ASSERT_TRUE(raw.solved());
  TrailerAxleState pose = raw.maneuvers.front().samples.front().trailer_state();
  pose.x += 0.5 * -std::sin(pose.delta);
  pose.y += 0.5 * std::cos(pose.delta);
  const RolloutResult r = ClosedLoopRollout(scene.vehicle).roll_out(raw, pose, &chk);
  ASSERT_EQ(r.status, RolloutStatus::Ok) << to_string(r.status);
  EXPECT_NEAR(r.start_offset, 0.5, 0.01);
  expect_drivable(r.plan, pose, scene);
}

TEST(ClosedLoopRollout, RefusesWhatCannotBeFollowed) {
  const Scenario scene = dock_scene();
  const TwoLevelCollisionChecker chk(scene);
  const Plan raw = clrrt_plan(scene, chk, 1);
  ASSERT_TRUE(raw.solved());
  const ClosedLoopRollout rollout(scene.vehicle);
  // Unsolved input.
  Plan unsolved = raw;
  unsolved.status = PlanStatus::NoSolution;
  EXPECT_EQ(rollout.roll_out(unsolved, scene.initial, &chk).status, RolloutStatus::InvalidPlan);
  // A truck 6 m beside the plan: the controller would have to leave the path far behind.
  TrailerAxleState far = raw.maneuvers.front().samples.front().trailer_state();
  far.x += 6.0 * -std::sin(far.delta);
  far.y += 6.0 * std::cos(far.delta);
  const RolloutResult r = rollout.roll_out(raw, far, &chk);
  EXPECT_NE(r.status, RolloutStatus::Ok);
  EXPECT_TRUE(r.plan.maneuvers.empty());
  EXPECT_GE(r.failed_maneuver, 0);
}

}  // namespace
}  // namespace dockpilot
