#include "dockpilot/execution/PlanFollower.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dockpilot/trajectory/SpeedProfile.hpp"

namespace dockpilot {
namespace {

// Straight forward maneuver along +x from x0 to x0 + length, then a straight reverse one back:
// the truck heading stays 0, so the plan is exact for the kinematic model.
Plan forward_then_reverse(const VehicleParams& v, double length) {
  Plan p;
  p.status = PlanStatus::Solved;
  p.vehicle = v;
  for (int dir = 0; dir < 2; ++dir) {
    Maneuver m;
    m.direction = dir == 0 ? Direction::Forward : Direction::Reverse;
    for (int i = 0; i <= static_cast<int>(length * 10); ++i) {
      const double s = 0.1 * i;
      const double x = dir == 0 ? s : length - s;
      m.samples.push_back(make_sample({0.0, 0.0, x, 0.0}, v, s, 0.0));
    }
    p.maneuvers.push_back(m);
  }
  apply_speed_profile(p, SpeedLimits{});
  return p;
}

// A truck that does exactly what it is told (kinematic plant, no lag): the follower alone.
struct Truck {
  PlantModel plant;
  Truck(const VehicleParams& v, const TruckAxleState& s0)
      : plant(v, PlantOptions{}, s0, 0.0, 0.0) {}
  FollowerFeedback feedback() const { return {plant.measured(), plant.steering(), plant.speed()}; }
  void apply(const FollowerCommand& c) {
    PlantCommand pc;
    pc.steering = c.steering;
    pc.use_accel = true;
    pc.gear = c.gear;
    pc.accel = c.accel;
    plant.step(pc);
  }
};

TEST(PlanFollower, DrivesBothManeuversWithTheStateMachineAndStopsInTheGoal) {
  const VehicleParams v;
  const Plan plan = forward_then_reverse(v, 20.0);
  ExecutionParams ep;
  ep.plant = PlantOptions{};
  PlanFollower f(v, ep, plan);
  // Start 0.3 m left of the path: the controllers must pull the truck in.
  Truck truck(v, {0.0, 0.0, 0.0, 0.3});
  const double dt = 0.01;
  int last_maneuver = 0;
  bool saw_standstill_before_reverse = false, saw_braking = false;
  double prev_steer = 0.0;
  int steps = 0;
  for (; steps < 200000 && !f.finished(); ++steps) {
    const FollowerCommand c = f.step(truck.feedback(), dt);
    if (f.finished()) break;
    EXPECT_LE(std::abs(c.steering), v.alpha_max + 1e-12);
    if (c.phase != DrivePhase::SteeringAtStandstill && steps > 0) {
      EXPECT_LE(std::abs(c.steering - prev_steer), v.alpha_rate_max * dt + 1e-9);
    }
    prev_steer = c.steering;
    if (c.phase == DrivePhase::SteeringAtStandstill) {
      EXPECT_EQ(c.gear, 0);
      EXPECT_EQ(c.accel, 0.0);
      saw_standstill_before_reverse |= c.maneuver == 1;
    } else {
      EXPECT_EQ(c.gear, c.maneuver == 0 ? 1 : -1);
      EXPECT_GE(c.v_ref * c.gear, 0.0);
    }
    saw_braking |= c.braking;
    EXPECT_GE(c.maneuver, last_maneuver);
    last_maneuver = c.maneuver;
    truck.apply(c);
  }
  ASSERT_TRUE(f.finished());
  EXPECT_EQ(f.status(), ExecutionStatus::Completed);
  EXPECT_EQ(last_maneuver, 1);
  EXPECT_TRUE(saw_standstill_before_reverse);
  EXPECT_TRUE(saw_braking);
  const TrailerAxleState end = truck.plant.truth_trailer();
  const PlanSample& goal = plan.maneuvers.back().samples.back();
  EXPECT_NEAR(end.x, goal.x_trailer, 0.1);
  EXPECT_NEAR(end.y, goal.y_trailer, 0.1);
  const ExecutionMetrics m = f.metrics(truck.plant.truth(), truck.plant.time());
  EXPECT_GT(m.mo_lat_m, 0.0);
  EXPECT_LT(m.ef_lat_m, 0.10);
  EXPECT_GT(m.iae_lat, 0.0);
  EXPECT_NEAR(m.duration_s, steps * dt, 1e-6);
  // After the end it only holds the truck.
  const FollowerCommand hold = f.step(truck.feedback(), dt);
  EXPECT_EQ(hold.gear, 0);
  EXPECT_EQ(hold.accel, 0.0);
}

// Drives the straight plan from `start` and returns the metrics and the e_lat of every driving
// command, per maneuver.
struct DrivenErrors {
  ExecutionMetrics m;
  std::vector<std::vector<double>> e;
};
DrivenErrors drive_errors(const VehicleParams& v, const TruckAxleState& start) {
  const Plan plan = forward_then_reverse(v, 30.0);
  ExecutionParams ep;
  ep.plant = PlantOptions{};
  PlanFollower f(v, ep, plan);
  Truck truck(v, start);
  DrivenErrors out;
  out.e.resize(plan.maneuvers.size());
  for (int i = 0; i < 200000 && !f.finished(); ++i) {
    const FollowerCommand c = f.step(truck.feedback(), 0.01);
    if (f.finished()) break;
    if (c.phase != DrivePhase::SteeringAtStandstill)
      out.e[static_cast<std::size_t>(c.maneuver)].push_back(c.e_lat);
    truck.apply(c);
  }
  EXPECT_EQ(f.status(), ExecutionStatus::Completed);
  out.m = f.metrics(truck.plant.truth(), truck.plant.time());
  return out;
}

double max_abs(const std::vector<double>& e, std::size_t from = 0) {
  double m = 0.0;
  for (std::size_t i = from; i < e.size(); ++i) m = std::max(m, std::abs(e[i]));
  return m;
}

TEST(PlanFollower, MoLatCountsFromTheRiseOfEachManeuverAsIn51) {
  const VehicleParams v;
  // On the path: MO_lat is the largest |e_lat| of any maneuver.
  const DrivenErrors on = drive_errors(v, {0.0, 0.0, 0.0, 0.0});
  ASSERT_EQ(on.e.size(), 2u);
  ASSERT_LE(std::abs(on.e[0].front()), 0.05);
  EXPECT_NEAR(on.m.mo_lat_m, std::max(max_abs(on.e[0]), max_abs(on.e[1])), 1e-12);
  // 0.6 m off: the pull-in is not an overshoot; MO_lat of the forward maneuver is the largest
  // |e_lat| after the first crossing of the path (or the whole maneuver if it never crosses).
  const DrivenErrors off = drive_errors(v, {0.0, 0.0, 0.0, 0.6});
  const auto& e = off.e[0];
  ASSERT_GT(e.front(), 0.5);
  std::size_t cross = e.size();
  for (std::size_t i = 0; i < e.size(); ++i)
    if (e[i] * e.front() <= 0.0) {
      cross = i;
      break;
    }
  const double mo_fwd = cross < e.size() ? max_abs(e, cross) : max_abs(e);
  // The reverse maneuver starts where the forward one stopped, on the path.
  ASSERT_LE(std::abs(off.e[1].front()), 0.05);
  EXPECT_NEAR(off.m.mo_lat_m, std::max(mo_fwd, max_abs(off.e[1])), 1e-12);
  ASSERT_LT(cross, e.size());  // the pure pursuit overshoots the line a little
  EXPECT_LT(off.m.mo_lat_m, 0.3);
  // ef_lat is the final pose's offset from the last maneuver's path (here the line y = 0).
  EXPECT_LT(off.m.ef_lat_m, 0.10);
}

TEST(PlanFollower, AStuckTruckTimesOutAfterTheLimitDerivedFromThePlan) {
  const VehicleParams v;
  ExecutionParams ep;
  ep.plant = PlantOptions{};
  ep.maneuver_time_factor = 2.0;
  ep.maneuver_time_margin = 1.0;
  const Plan plan = forward_then_reverse(v, 20.0);
  const double planned = plan.maneuvers[0].duration();
  ASSERT_GT(planned, 5.0);
  PlanFollower f(v, ep, plan);
  EXPECT_DOUBLE_EQ(f.maneuver_time_limit(0), 2.0 * planned + 1.0);
  FollowerFeedback fb;  // never moves, wheels straight
  int n = 0;
  while (!f.finished() && n < 100000) {
    f.step(fb, 0.01);
    ++n;
  }
  EXPECT_EQ(f.status(), ExecutionStatus::Timeout);
  // the standstill steering check + the derived limit of driving
  EXPECT_NEAR(n * 0.01, 2.0 * planned + 1.0 + 0.01 * 2, 0.05);
  EXPECT_FALSE(f.metrics(fb.measured, n * 0.01).success);
}

TEST(PlanFollower, ALongManeuverIsNotCutShortByAFixedLimit) {
  // A 300 m maneuver at a 1.39 m/s cruise takes over 200 s: the old fixed 180 s limit ended
  // such runs 25-80 m short of the slot.
  const VehicleParams v;
  const Plan plan = forward_then_reverse(v, 300.0);
  ASSERT_GT(plan.maneuvers[1].duration(), 180.0);
  PlanFollower f(v, ExecutionParams{}, plan);
  EXPECT_GT(f.maneuver_time_limit(1), 2.0 * plan.maneuvers[1].duration());
}

TEST(PlanFollower, AMeasuredJackknifeOrDivergenceEndsTheRun) {
  const VehicleParams v;
  ExecutionParams ep;
  ep.plant = PlantOptions{};
  for (int kind = 0; kind < 2; ++kind) {
    PlanFollower f(v, ep, forward_then_reverse(v, 20.0));
    FollowerFeedback fb;
    for (int i = 0; i < 5; ++i) f.step(fb, 0.01);  // standstill, then driving
    ASSERT_FALSE(f.finished());
    ASSERT_NE(f.phase(), DrivePhase::SteeringAtStandstill);
    if (kind == 0)
      fb.measured.beta = v.gamma_max + 0.05;  // hitch angle beyond the bound
    else
      fb.measured.y = ep.max_lateral_error + 1.0;
    f.step(fb, 0.01);                 // the divergence is seen on this command...
    if (kind == 1) f.step(fb, 0.01);  // ...and ends the run on the next period
    ASSERT_TRUE(f.finished());
    EXPECT_EQ(f.status(), kind == 0 ? ExecutionStatus::Jackknife : ExecutionStatus::Diverged);
    EXPECT_FALSE(f.metrics(fb.measured, 1.0).success);
  }
}

TEST(PlanFollower, AnUnsolvedPlanFinishesAtOnce) {
  Plan p;
  p.status = PlanStatus::NoSolution;
  PlanFollower f(VehicleParams{}, ExecutionParams{}, p);
  EXPECT_TRUE(f.finished());
  EXPECT_EQ(f.status(), ExecutionStatus::InvalidPlan);
  EXPECT_EQ(f.step({}, 0.01).gear, 0);
}

}  // namespace
}  // namespace dockpilot

namespace dockpilot {

TEST(MetricsAccumulator, CombinesFollowersOfOneRunAs51Would) {
  ParkingSuccessCriteria c;
  // Two followers: 10 s driving with IAE 0.5 m s and MO 0.2 m, then the last with 5 s driving,
  // IAE 0.4 m s, MO 0.1 m and the final errors.
  ExecutionMetrics first;
  first.mo_lat_m = 0.2;
  first.iae_lat = 0.5;
  first.mae_lat_m = 0.05;
  ExecutionMetrics last;
  last.mo_lat_m = 0.1;
  last.iae_lat = 0.4;
  last.mae_lat_m = 0.08;
  last.ef_lat_m = 0.5 * c.ef_lat;
  MetricsAccumulator acc;
  acc.add(first);
  const ExecutionMetrics m = acc.combined(last, true, c);
  EXPECT_DOUBLE_EQ(m.mo_lat_m, 0.2);
  EXPECT_DOUBLE_EQ(m.iae_lat, 0.9);
  EXPECT_DOUBLE_EQ(m.mae_lat_m, 0.9 / 15.0);
  EXPECT_DOUBLE_EQ(m.ef_lat_m, 0.5 * c.ef_lat);
  EXPECT_TRUE(m.success);
  // Not completed: never a success; an earlier overshoot beyond MO_lat fails the run too.
  EXPECT_FALSE(acc.combined(last, false, c).success);
  ExecutionMetrics wild = first;
  wild.mo_lat_m = 2.0 * c.mo_lat;
  acc.add(wild);
  EXPECT_FALSE(acc.combined(last, true, c).success);
  EXPECT_DOUBLE_EQ(acc.combined(last, true, c).mo_lat_m, 2.0 * c.mo_lat);
}

}  // namespace dockpilot
