#include "dockpilot/trajectory/ClosedLoopConnection.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../plan/PlanTestUtil.hpp"
#include "../planning/PlanningTestScenes.hpp"
#include "dockpilot/model/KinematicModel.hpp"

namespace dockpilot {
namespace {

using testing::drive;
using testing::Piece;
using testing_scenes::Box;
using testing_scenes::BoxChecker;

// Forward along +x from the origin (straight, then a gentle left turn), then reverse straight.
Plan forward_plan(const VehicleParams& vp, double first_length = 40.0) {
  Plan p;
  p.planner = "test";
  p.status = PlanStatus::Solved;
  p.vehicle = vp;
  p.maneuvers.push_back(
      drive({0, 0, 0, 0}, Direction::Forward, {{0.0, first_length}, {0.02, 15.0}}, vp));
  const PlanSample& e = p.maneuvers[0].samples.back();
  p.maneuvers.push_back(drive(e.truck_state(), Direction::Reverse, {{0.0, 20.0}}, vp));
  return p;
}

// Reverse along -x (truck facing +x, trailer leading backwards) from truck axle at the origin.
Plan reverse_plan(const VehicleParams& vp) {
  Plan p;
  p.planner = "test";
  p.status = PlanStatus::Solved;
  p.vehicle = vp;
  p.maneuvers.push_back(drive({0, 0, 0, 0}, Direction::Reverse, {{0.0, 45.0}}, vp));
  return p;
}

BoxChecker open_yard(const VehicleParams& vp, std::vector<Box> boxes = {}) {
  return BoxChecker(vp, Workspace{-80.0, -40.0, 120.0, 60.0}, std::move(boxes));
}

// A pose whose guidance point is `lateral` left of the plan's first pose, yawed by `dyaw`.
TrailerAxleState offset_start(const Plan& p, const VehicleParams& vp, double lateral, double dyaw) {
  const PlanSample& s = p.maneuvers.front().samples.front();
  TruckAxleState t = s.truck_state();
  t.y += lateral;
  t.beta += dyaw;
  t.delta += dyaw;
  return to_trailer_axle(t, vp);
}

// Invariants of a connected plan: it starts at the vehicle, each simulated step is the
// kinematic model under the recorded steering within the actuator limits, the merging pose is
// on the original path within the tolerances, the untracked rest is the plan's own, and the
// whole first maneuver is collision-free.
void expect_valid_connection(const ConnectionResult& r, const Plan& original,
                             const TrailerAxleState& actual, const VehicleParams& vp,
                             const StateValidityChecker& chk,
                             const ClosedLoopConnectionParams& cp) {
  ASSERT_EQ(r.status, ConnectionStatus::Connected);
  const Maneuver& m = r.plan.maneuvers.front();
  const Maneuver& o = original.maneuvers.front();
  ASSERT_GE(r.simulated_samples, 2u);
  ASSERT_LT(r.simulated_samples, m.samples.size());
  const bool fwd = m.direction == Direction::Forward;
  // Starts exactly at the vehicle.
  const TrailerAxleState s0 = to_trailer_axle(m.samples.front().truck_state(), vp);
  EXPECT_NEAR(s0.x, actual.x, 1e-9);
  EXPECT_NEAR(s0.y, actual.y, 1e-9);
  EXPECT_NEAR(s0.beta, actual.beta, 1e-12);
  EXPECT_NEAR(s0.delta, actual.delta, 1e-12);
  // Kinematic steps within the steering limits.
  const KinematicModel km(vp);
  const double v = fwd ? cp.speed_forward : cp.speed_reverse;
  for (std::size_t i = 0; i + 1 < r.simulated_samples; ++i) {
    const PlanSample& a = m.samples[i];
    const PlanSample& b = m.samples[i + 1];
    EXPECT_LE(std::abs(a.steering), vp.alpha_max + 1e-12);
    if (i > 0) {
      EXPECT_LE(std::abs(a.steering - m.samples[i - 1].steering), vp.alpha_rate_max * cp.dt + 1e-9);
    }
    const TruckAxleState next = km.step(a.truck_state(), v, a.steering, cp.dt);
    EXPECT_NEAR(next.x, b.x_truck, 1e-9);
    EXPECT_NEAR(next.y, b.y_truck, 1e-9);
    EXPECT_NEAR(next.delta, b.delta, 1e-9);
    EXPECT_GE(b.s, a.s);
  }
  // The merging pose is on the original path.
  const PlanSample& mp = m.samples[r.simulated_samples - 1];
  const ReferencePath path = reference_path(o);
  const Point2 g = fwd ? Point2{mp.x_truck, mp.y_truck} : Point2{mp.x_trailer, mp.y_trailer};
  const PathProjection pr = path.project_global(g.x, g.y);
  EXPECT_LE(std::abs(pr.lateral_error), cp.merge_lateral + 1e-9);
  EXPECT_NEAR(pr.s, r.merge_s, 0.05);
  const double body = fwd ? mp.beta : wrap_angle(mp.delta + M_PI);
  EXPECT_LE(std::abs(wrap_angle(body - pr.foot.heading)), cp.merge_heading + 0.005);
  // The untracked rest: the plan's own truck poses from the merging point on.
  const PlanSample& last = m.samples.back();
  EXPECT_DOUBLE_EQ(last.x_truck, o.samples.back().x_truck);
  EXPECT_DOUBLE_EQ(last.y_truck, o.samples.back().y_truck);
  const PlanSample& first_rest = m.samples[r.simulated_samples];
  EXPECT_LT(std::hypot(first_rest.x_truck - mp.x_truck, first_rest.y_truck - mp.y_truck), 0.3);
  for (const auto& s : m.samples) EXPECT_TRUE(chk.is_valid(s.truck_state()));
  // The later maneuvers are untouched.
  ASSERT_EQ(r.plan.maneuvers.size(), original.maneuvers.size());
  for (std::size_t k = 1; k < original.maneuvers.size(); ++k)
    EXPECT_EQ(r.plan.maneuvers[k].samples.size(), original.maneuvers[k].samples.size());
}

TEST(ClosedLoopConnection, DoesNothingBelowTheThresholds) {
  const VehicleParams vp;
  const Plan p = forward_plan(vp);
  const BoxChecker chk = open_yard(vp);
  const ClosedLoopConnection c(vp);
  for (double lat : {0.0, 0.03, -0.045}) {
    const ConnectionResult r = c.connect(p, offset_start(p, vp, lat, 0.01), &chk);
    EXPECT_EQ(r.status, ConnectionStatus::NotNeeded) << lat;
    ASSERT_EQ(r.plan.maneuvers.front().samples.size(), p.maneuvers.front().samples.size());
    EXPECT_EQ(r.plan.maneuvers.front().samples[3].x_truck, p.maneuvers.front().samples[3].x_truck);
    EXPECT_NEAR(r.start_distance, std::abs(lat), 1e-9);
  }
  // Just above the position threshold, or a heading error alone, it operates.
  EXPECT_EQ(c.connect(p, offset_start(p, vp, 0.06, 0.0), &chk).status, ConnectionStatus::Connected);
  EXPECT_EQ(c.connect(p, offset_start(p, vp, 0.0, 0.05), &chk).status, ConnectionStatus::Connected);
}

TEST(ClosedLoopConnection, ForwardConnectionEndsOnThePathWithinTheLimits) {
  const VehicleParams vp;
  const Plan p = forward_plan(vp);
  const BoxChecker chk = open_yard(vp);
  const ClosedLoopConnection c(vp);
  for (double lat : {0.5, -1.5, 3.0}) {
    for (double yaw : {0.0, 0.12, -0.2}) {
      SCOPED_TRACE(::testing::Message() << "lateral " << lat << " yaw " << yaw);
      const TrailerAxleState a = offset_start(p, vp, lat, yaw);
      const ConnectionResult r = c.connect(p, a, &chk);
      expect_valid_connection(r, p, a, vp, chk, c.params());
      EXPECT_GT(r.length, 0.0);
      EXPECT_GT(r.collision_checks, 0);
      // A connected plan is connected: the second pass has nothing to do.
      EXPECT_EQ(c.connect(r.plan, a, &chk).status, ConnectionStatus::NotNeeded);
      // Forward, the trailer of the rest follows the truck path from the merged hitch angle:
      // the hitch ODE is stable, so by the maneuver end it is back on the plan's.
      const PlanSample& end = r.plan.maneuvers.front().samples.back();
      EXPECT_NEAR(wrap_angle(end.delta - p.maneuvers.front().samples.back().delta), 0.0, 0.02);
    }
  }
}

TEST(ClosedLoopConnection, ReverseConnectionMatchesTheHitchAngleToo) {
  const VehicleParams vp;
  const Plan p = reverse_plan(vp);
  const BoxChecker chk = open_yard(vp);
  const ClosedLoopConnection c(vp);
  for (double lat : {0.3, -0.8}) {
    SCOPED_TRACE(lat);
    const TrailerAxleState a = offset_start(p, vp, lat, 0.04);
    const ConnectionResult r = c.connect(p, a, &chk);
    expect_valid_connection(r, p, a, vp, chk, c.params());
    const PlanSample& mp = r.plan.maneuvers.front().samples[r.simulated_samples - 1];
    EXPECT_LE(std::abs(hitch_angle(mp.beta, mp.delta)), c.params().merge_hitch + 1e-9);
    // Reverse: the untracked rest is kept sample for sample.
    const auto& o = p.maneuvers.front().samples;
    const auto& m = r.plan.maneuvers.front().samples;
    EXPECT_DOUBLE_EQ(m[m.size() - 5].delta, o[o.size() - 5].delta);
  }
}

TEST(ClosedLoopConnection, ConnectsALaterManeuverFromThePreviousEndPose) {
  // IAM's residual sits at the junction: the reverse maneuver is connected from where the
  // forward one ends (here 0.25 m and a hitch mismatch away from the reverse start).
  const VehicleParams vp;
  Plan p = reverse_plan(vp);  // straight back from the origin, hitch angle 0 throughout
  p.maneuvers.insert(p.maneuvers.begin(),
                     drive({0, 0, -30.0, 0}, Direction::Forward, {{0.0, 30.0}}, vp));
  const BoxChecker chk = open_yard(vp);
  TruckAxleState end = p.maneuvers[0].samples.back().truck_state();
  end.y += 0.25;
  end.delta += 0.03;
  const TrailerAxleState a = to_trailer_axle(end, vp);
  const ClosedLoopConnection c(vp);
  const ConnectionResult r = c.connect(p, a, &chk, 1);
  ASSERT_EQ(r.status, ConnectionStatus::Connected);
  // Maneuver 0 untouched, maneuver 1 starts at the given pose and merges onto its path.
  ASSERT_EQ(r.plan.maneuvers[0].samples.size(), p.maneuvers[0].samples.size());
  EXPECT_EQ(r.plan.maneuvers[0].samples.back().y_truck, p.maneuvers[0].samples.back().y_truck);
  const Maneuver& m = r.plan.maneuvers[1];
  EXPECT_NEAR(m.samples.front().x_trailer, a.x, 1e-9);
  EXPECT_NEAR(m.samples.front().y_trailer, a.y, 1e-9);
  const PlanSample& mp = m.samples[r.simulated_samples - 1];
  const PathProjection pr =
      reference_path(p.maneuvers[1]).project_global(mp.x_trailer, mp.y_trailer);
  EXPECT_LE(std::abs(pr.lateral_error), c.params().merge_lateral + 1e-9);
  EXPECT_EQ(m.samples.back().x_trailer, p.maneuvers[1].samples.back().x_trailer);
  EXPECT_EQ(c.connect(p, a, &chk, 2).status, ConnectionStatus::InvalidPlan);
}

TEST(ClosedLoopConnection, RefusesAConnectionThroughAnObstacle) {
  const VehicleParams vp;
  const Plan p = forward_plan(vp);
  const TrailerAxleState a = offset_start(p, vp, 3.0, 0.0);
  // Free without the box: connected.
  const BoxChecker free_yard = open_yard(vp);
  ASSERT_EQ(ClosedLoopConnection(vp).connect(p, a, &free_yard).status, ConnectionStatus::Connected);
  // A box beside the plan (the plan's bodies stay within |y| < 1.3 m) in the way of the truck
  // converging from y = 3 m.
  const BoxChecker blocked = open_yard(vp, {Box{8.0, 4.0, 0.0, 2.0, 2.0}});
  for (const auto& s : p.maneuvers.front().samples) ASSERT_TRUE(blocked.is_valid(s.truck_state()));
  ASSERT_TRUE(blocked.is_valid(to_truck_axle(a, vp)));
  const ConnectionResult r = ClosedLoopConnection(vp).connect(p, a, &blocked);
  EXPECT_EQ(r.status, ConnectionStatus::Collision);
  EXPECT_EQ(r.plan.maneuvers.front().samples.size(), p.maneuvers.front().samples.size());
}

TEST(ClosedLoopConnection, ReportsAFirstManeuverTooShortToConverge) {
  const VehicleParams vp;
  const Plan p = forward_plan(vp, 3.0);  // 18 m in all
  const BoxChecker chk = open_yard(vp);
  const ConnectionResult r =
      ClosedLoopConnection(vp).connect(p, offset_start(p, vp, 4.0, 0.3), &chk);
  EXPECT_EQ(r.status, ConnectionStatus::NotConverged);
}

TEST(ClosedLoopConnection, IsDeterministicAndRefusesUnsolvedPlans) {
  const VehicleParams vp;
  const Plan p = forward_plan(vp);
  const BoxChecker chk = open_yard(vp);
  const TrailerAxleState a = offset_start(p, vp, 1.0, 0.1);
  const ConnectionResult r1 = ClosedLoopConnection(vp).connect(p, a, &chk);
  const ConnectionResult r2 = ClosedLoopConnection(vp).connect(p, a, &chk);
  ASSERT_EQ(r1.plan.maneuvers.front().samples.size(), r2.plan.maneuvers.front().samples.size());
  for (std::size_t i = 0; i < r1.plan.maneuvers.front().samples.size(); ++i) {
    EXPECT_EQ(r1.plan.maneuvers.front().samples[i].x_trailer,
              r2.plan.maneuvers.front().samples[i].x_trailer);
  }
  Plan bad = p;
  bad.status = PlanStatus::NoSolution;
  EXPECT_EQ(ClosedLoopConnection(vp).connect(bad, a, &chk).status, ConnectionStatus::InvalidPlan);
  EXPECT_EQ(ClosedLoopConnection(vp).connect(Plan{}, a, nullptr).status,
            ConnectionStatus::InvalidPlan);
}

}  // namespace
}  // namespace dockpilot
