#include "dockpilot/execution/PlanExecutor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../planning/PlanningTestScenes.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/planning/IamPlanner.hpp"
#include "dockpilot/trajectory/BetaSplineSmoother.hpp"
#include "dockpilot/trajectory/SpeedProfile.hpp"

namespace dockpilot {
namespace {

// A docking row as in the standard set (slots along the top wall facing down).
Scenario dock() {
  Scenario sc;
  sc.workspace = {0.0, 0.0, 100.0, 60.0};
  for (int i = 0; i < 3; ++i) {
    ParkingSlot s;
    s.id = "S" + std::to_string(i);
    s.width = 4.0;
    s.pose = {47.75 + 4.0 * i, 56.4, -M_PI / 2};
    sc.slots.push_back(s);
  }
  sc.target_slot = "S1";
  StaticObstacle o;
  o.id = "parked";
  o.type = ObstacleType::Truck;
  o.shape = OrientedBox{{47.75, 52.0, M_PI / 2}, 16.0, 2.6};
  sc.obstacles.push_back(o);
  sc.initial = {0.0073694960711589985, 0.15420739032300546, 39.434135899552516, 22.51701057174465};
  return sc;
}

TEST(PlanExecutor, DrivesAnIamPlanIntoTheSlotOnTheLaggedPlant) {
  const Scenario sc = dock();
  TwoLevelCollisionChecker chk(sc);
  PlanningRequest req(sc, chk);
  IamPlanner iam(sc.vehicle);
  Plan plan = iam.plan(req);
  ASSERT_TRUE(plan.solved()) << to_string(plan.status);
  const SmoothingResult sm = BetaSplineSmoother(sc.vehicle).smooth(plan, &chk);
  ASSERT_NE(sm.status, SmoothingStatus::Rejected);
  plan = sm.plan;
  apply_speed_profile(plan, SpeedLimits{});
  ExecutionParams ep;  // lagged plant: steering lag 0.2 s, dead time 0.1 s
  ASSERT_GT(ep.plant.dead_time, 0.0);
  ASSERT_GT(ep.plant.steering_lag_tau, 0.0);
  const ExecutionResult r = PlanExecutor(sc.vehicle, ep).run(plan, sc.initial);
  ASSERT_EQ(r.status, ExecutionStatus::Completed);
  // 5.1 criteria, and the precise stop in the slot.
  EXPECT_LT(r.metrics.ef_lat_m, 0.10);
  EXPECT_LT(r.metrics.ef_beta_deg, 3.0);
  EXPECT_LT(r.metrics.ef_delta_deg, 3.0);
  EXPECT_LT(r.metrics.mo_lat_m, 0.4);
  EXPECT_LT(r.metrics.mae_lat_m, 0.10);
  EXPECT_TRUE(r.metrics.success);
  const PlanSample& last = r.driven.back().sample;
  EXPECT_LT(std::hypot(last.x_trailer - 51.75, last.y_trailer - 56.4), 0.15);
  // The state machine: steering at standstill before each maneuver, both directions driven,
  // never beyond the steering and hitch limits, speed sign per direction, stop between.
  bool saw_steer = false, saw_brake = false;
  for (const auto& d : r.driven) {
    saw_steer |= d.phase == DrivePhase::SteeringAtStandstill;
    saw_brake |= d.phase == DrivePhase::Braking;
    EXPECT_LE(std::abs(d.sample.steering), sc.vehicle.alpha_max + 1e-12);
    EXPECT_LE(std::abs(wrap_angle(d.sample.beta - d.sample.delta)), sc.vehicle.gamma_max);
    if (d.phase == DrivePhase::SteeringAtStandstill) {
      EXPECT_EQ(d.sample.v, 0.0);
    }
    const bool fwd =
        plan.maneuvers[static_cast<std::size_t>(d.maneuver)].direction == Direction::Forward;
    if (fwd) {
      EXPECT_GE(d.sample.v, 0.0);
      EXPECT_LE(d.sample.v, 2.78 * 1.05);
    } else {
      EXPECT_LE(d.sample.v, 0.0);
      EXPECT_GE(d.sample.v, -1.39 * 1.05);
    }
  }
  EXPECT_TRUE(saw_steer);
  EXPECT_TRUE(saw_brake);
}

TEST(PlanExecutor, RefusesAnUnsolvedPlan) {
  Plan p;
  p.status = PlanStatus::NoSolution;
  EXPECT_EQ(PlanExecutor(VehicleParams{}).run(p, {}).status, ExecutionStatus::InvalidPlan);
}

}  // namespace
}  // namespace dockpilot

namespace dockpilot {
namespace {

// A straight 30 m reverse in an open yard with a crate put on the path after planning: with
// the scene's checker the executor's footprint guard brakes the truck before the trailer enters
// the crate's zone; without it the truck drives into it.
TEST(PlanExecutor, TheFootprintGuardStopsBeforeAPredictedContact) {
  Scenario sc = testing_scenes::open_yard(20.0, {0.0, 0.0, 50.0, 20.0});
  Plan plan;
  plan.status = PlanStatus::Solved;
  plan.vehicle = sc.vehicle;
  Maneuver m;
  m.direction = Direction::Reverse;
  for (int i = 0; i <= 300; ++i) {
    const TrailerAxleState t{0.0, 0.0, 50.0 - 0.1 * i, 20.0};
    m.samples.push_back(make_sample(to_truck_axle(t, sc.vehicle), sc.vehicle, 0.1 * i, 0.0));
  }
  plan.maneuvers.push_back(m);
  apply_speed_profile(plan, SpeedLimits{});
  StaticObstacle crate;
  crate.id = "crate";
  crate.type = ObstacleType::Generic;  // 0.3 m zone: the zone ends at x = 35.8
  crate.shape = OrientedBox{{35.0, 20.0, 0.0}, 1.0, 1.0};
  sc.obstacles.push_back(crate);
  const TwoLevelCollisionChecker chk(sc);

  const PlanExecutor ex(sc.vehicle);
  const ExecutionResult guarded = ex.run(plan, sc.initial, &chk);
  EXPECT_EQ(guarded.status, ExecutionStatus::StoppedForContact);
  EXPECT_NE(guarded.stop_reason.find("predicted contact"), std::string::npos);
  EXPECT_FALSE(guarded.metrics.success);
  for (const DrivenSample& d : guarded.driven)
    ASSERT_TRUE(chk.is_valid(d.sample.truck_state())) << d.sample.x_trailer;
  EXPECT_NEAR(guarded.driven.back().sample.v, 0.0, 0.02);

  const ExecutionResult blind = ex.run(plan, sc.initial);
  EXPECT_EQ(blind.status, ExecutionStatus::Completed);
  bool touched = false;
  for (const DrivenSample& d : blind.driven) touched |= !chk.is_valid(d.sample.truck_state());
  EXPECT_TRUE(touched);
}

}  // namespace
}  // namespace dockpilot

#include "dockpilot/planning/ClRrtPathPlanner.hpp"
#include "dockpilot/planning/ClRrtPlanner.hpp"
#include "dockpilot/planning/PlanPostProcessor.hpp"

namespace dockpilot {
namespace {

// The post-processed plan is the controllers' closed-loop rollout along their reference
// (Maneuver::reference). Driven on the model the rollout used, following that reference
// reproduces the planned states; following the planned states themselves makes pure pursuit
// cut their curves a second time.
TEST(PlanExecutor, FollowsTheReferenceTheRolloutWasMadeFrom) {
  const Scenario scene = testing_scenes::dock_scene();
  const TwoLevelCollisionChecker chk(scene);
  ClRrtParams p;
  p.root_straight = 20.0;
  p.max_reverse_driven_hitch = 0.35;
  const Plan raw = ClRrtPathPlanner::to_plan(
      ClRrtPlanner(scene.vehicle, p).solve(make_clrrt_problem(scene), chk, 1), scene.vehicle,
      "clrrt");
  ASSERT_TRUE(raw.solved());
  const PostProcessed pp = PlanPostProcessor().process(raw, chk, scene.initial);
  ASSERT_TRUE(pp.drivable) << pp.why;
  for (const Maneuver& m : pp.plan.maneuvers) ASSERT_GE(m.reference.size(), 2u);

  ExecutionParams kinematic;
  kinematic.plant = PlantOptions{};
  const ExecutionResult with_ref = PlanExecutor(scene.vehicle, kinematic).run(pp.plan, scene.initial);
  ASSERT_EQ(with_ref.status, ExecutionStatus::Completed);
  Plan samples_only = pp.plan;
  for (Maneuver& m : samples_only.maneuvers) m.reference.clear();
  const ExecutionResult without =
      PlanExecutor(scene.vehicle, kinematic).run(samples_only, scene.initial);
  ASSERT_EQ(without.status, ExecutionStatus::Completed);

  // Only the discretisation (100 Hz plant vs. the rollout's steps) and the profiled speeds
  // separate the drive from its prediction.
  EXPECT_LT(with_ref.metrics.mo_lat_m, 0.05);
  EXPECT_LT(with_ref.metrics.mae_lat_m, 0.01);
  EXPECT_GT(without.metrics.mo_lat_m, 2.0 * with_ref.metrics.mo_lat_m);
  EXPECT_TRUE(with_ref.metrics.success);
}

}  // namespace
}  // namespace dockpilot
