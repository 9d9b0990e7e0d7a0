#include "dockpilot/planning/IamPlanner.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <algorithm>
#include <array>
#include <functional>
#include <numbers>

#include "PlanningTestScenes.hpp"
#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/model/KinematicModel.hpp"

namespace dockpilot {
namespace {

using testing_scenes::BoxChecker;
using Box = testing_scenes::Box;

// A docking row as in the standard set: slots along the top wall facing down (-y), the target's
// neighbours occupied by parked trailers.
struct Dock {
  VehicleParams vp;
  Workspace ws{0.0, 0.0, 100.0, 60.0};
  TrailerAxleState slot{-M_PI / 2, -M_PI / 2, 51.75, 56.4};
  std::vector<Box> boxes{{47.75, 52.0, M_PI / 2, 16.0, 2.6}, {55.75, 52.0, M_PI / 2, 16.0, 2.6}};
};
const TrailerAxleState kStart{0.0073694960711589985, 0.15420739032300546, 39.434135899552516,
                              22.51701057174465};

Scenario dock_scenario(const Dock& d, const TrailerAxleState& start) {
  Scenario sc;
  sc.name = "dock";
  sc.workspace = d.ws;
  ParkingSlot s;
  s.id = "A";
  s.width = 4.0;
  s.pose = {d.slot.x, d.slot.y, d.slot.delta};
  sc.slots.push_back(s);
  sc.target_slot = "A";
  sc.initial = start;
  sc.vehicle = d.vp;
  return sc;
}

Plan run(const Dock& d, const TrailerAxleState& start, std::vector<Box> extra = {},
         std::function<bool()> stop = {}) {
  auto boxes = d.boxes;
  boxes.insert(boxes.end(), extra.begin(), extra.end());
  BoxChecker chk(d.vp, d.ws, boxes);
  const Scenario sc = dock_scenario(d, start);
  PlanningRequest req(sc, chk);
  req.stop = StopCondition::deadline(std::move(stop));
  IamPlanner iam(d.vp);
  return iam.plan(req);
}

TrailerAxleState moved(TrailerAxleState s, double dx, double dy, double dyaw) {
  s.x += dx;
  s.y += dy;
  s.beta += dyaw;
  s.delta += dyaw;
  return s;
}

TEST(IamPlanner, FormulasOfTheThesis) {
  // (4.5) with w_park 3.5, w_truck 2.55, h_park 18
  EXPECT_NEAR(IamPlanner::k4_max(3.5, 2.55, 18.0), 0.95 / (0.25 * (12.25 - 6.5025) + 324.0), 1e-15);
  VehicleParams vp;
  IamPlanner iam(vp);
  // (4.6) limit for K -> 0 and a regular value
  EXPECT_NEAR(iam.escape_length(0.0), vp.L1 + vp.L2 - vp.H, 1e-12);
  EXPECT_NEAR(iam.escape_length(0.05), std::asin(0.05 * 12.0) / 0.05, 1e-12);
  // alpha_max,all: the steady-state hitch angle of K3,max is gamma_max (6.3).
  KinematicModel km(vp);
  EXPECT_NEAR(km.equilibrium_hitch(iam.k3_max()), vp.gamma_max, 1e-9);
}

TEST(IamPlanner, SolvesADockingRowWithZeroFinalError) {
  Dock d;
  const TrailerAxleState start = kStart;
  const Plan p = run(d, start);
  ASSERT_EQ(p.status, PlanStatus::Solved);
  ASSERT_EQ(p.maneuvers.size(), 2u);
  EXPECT_EQ(p.maneuvers[0].direction, Direction::Forward);
  EXPECT_EQ(p.maneuvers[1].direction, Direction::Reverse);
  const PlanSample& last = p.maneuvers[1].samples.back();
  EXPECT_NEAR(last.x_trailer, d.slot.x, 1e-9);
  EXPECT_NEAR(last.y_trailer, d.slot.y, 1e-9);
  EXPECT_NEAR(last.beta, d.slot.beta, 1e-12);
  EXPECT_NEAR(last.delta, d.slot.delta, 1e-12);
  const PlanSample& first = p.maneuvers[0].samples.front();
  EXPECT_NEAR(first.x_trailer, start.x, 1e-9);
  EXPECT_NEAR(first.y_trailer, start.y, 1e-9);
  EXPECT_NEAR(first.delta, start.delta, 1e-12);
  // The junction: forward end vs reverse start within the solve tolerances.
  const PlanSample& a = p.maneuvers[0].samples.back();
  const PlanSample& b = p.maneuvers[1].samples.front();
  EXPECT_LT(std::hypot(a.x_truck - b.x_truck, a.y_truck - b.y_truck), 0.021);
  EXPECT_NEAR(wrap_angle(a.beta - b.beta), 0.0, 1e-9);
  EXPECT_NEAR(wrap_angle((a.beta - a.delta) - (b.beta - b.delta)), 0.0, 0.151);
  // Every sample valid, within the hitch and curvature bounds; kinematically consistent.
  BoxChecker chk(d.vp, d.ws, d.boxes);
  IamPlanner iam(d.vp);
  for (const auto& m : p.maneuvers) {
    for (std::size_t i = 0; i < m.samples.size(); ++i) {
      const auto& s = m.samples[i];
      EXPECT_TRUE(chk.is_valid(s.truck_state()));
      EXPECT_LE(std::abs(wrap_angle(s.beta - s.delta)), d.vp.gamma_max + 1e-12);
      EXPECT_LE(std::abs(s.curvature), iam.k3_max() * (1 + 1e-12));
      EXPECT_NEAR(std::tan(s.steering) / d.vp.L2, s.curvature, 1e-12);
      if (i > 0) {
        EXPECT_GT(m.samples[i].s, m.samples[i - 1].s);
      }
    }
  }
  EXPECT_GT(p.stats.iterations, 0);
  EXPECT_GT(p.stats.evaluations, 0);
  EXPECT_GT(p.stats.collision_checks, 0);
  EXPECT_NEAR(p.stats.cost, p.path_cost(), 1e-12);
}

TEST(IamPlanner, ForwardManeuverReplaysOpenLoopOnTheModel) {
  Dock d;
  const Plan p = run(d, kStart);
  ASSERT_TRUE(p.solved());
  KinematicModel km(d.vp);
  const auto& f = p.maneuvers[0].samples;
  TruckAxleState s = f.front().truck_state();
  for (std::size_t i = 1; i < f.size(); ++i) {
    const double ds = f[i].s - f[i - 1].s;
    s = km.step(s, 1.0, f[i - 1].steering, ds, 8);
  }
  EXPECT_NEAR(s.x, f.back().x_truck, 1e-6);
  EXPECT_NEAR(s.y, f.back().y_truck, 1e-6);
  EXPECT_NEAR(s.delta, f.back().delta, 1e-6);
}

TEST(IamPlanner, SameInputSameOutputBitForBit) {
  Dock d;
  const Plan a = run(d, kStart);
  const Plan b = run(d, kStart);
  ASSERT_TRUE(a.solved());
  ASSERT_EQ(a.sample_count(), b.sample_count());
  for (std::size_t k = 0; k < a.maneuvers.size(); ++k)
    for (std::size_t i = 0; i < a.maneuvers[k].samples.size(); ++i) {
      const auto& x = a.maneuvers[k].samples[i];
      const auto& y = b.maneuvers[k].samples[i];
      EXPECT_EQ(x.x_truck, y.x_truck);
      EXPECT_EQ(x.y_truck, y.y_truck);
      EXPECT_EQ(x.delta, y.delta);
      EXPECT_EQ(x.curvature, y.curvature);
    }
  EXPECT_EQ(a.stats.evaluations, b.stats.evaluations);
}

TEST(IamPlanner, NearbyInputsGiveNearbyPlans) {
  Dock d;
  const Plan a = run(d, kStart);
  ASSERT_TRUE(a.solved());
  for (auto dp : {std::array<double, 3>{0.05, 0.0, 0.0}, {0.0, -0.05, 0.0}, {0.0, 0.0, 0.01}}) {
    TrailerAxleState s = moved(kStart, dp[0], dp[1], dp[2]);
    const Plan b = run(d, s);
    ASSERT_TRUE(b.solved());
    ASSERT_EQ(b.maneuvers.size(), a.maneuvers.size());
    for (std::size_t k = 0; k < a.maneuvers.size(); ++k) {
      const auto& ma = a.maneuvers[k];
      const auto& mb = b.maneuvers[k];
      EXPECT_NEAR(ma.length(), mb.length(), 1.0);
      // Poses at the same fraction of the maneuver stay close.
      for (double frac : {0.1, 0.3, 0.5, 0.7, 0.9}) {
        const auto& pa = ma.samples[static_cast<std::size_t>(frac * (ma.samples.size() - 1))];
        const auto& pb = mb.samples[static_cast<std::size_t>(frac * (mb.samples.size() - 1))];
        EXPECT_LT(std::hypot(pa.x_trailer - pb.x_trailer, pa.y_trailer - pb.y_trailer), 0.6);
        EXPECT_LT(std::abs(wrap_angle(pa.delta - pb.delta)), 0.05);
      }
    }
  }
}

TEST(IamPlanner, StatusesSayWhyNot) {
  Dock d;
  // Start overlapping a box.
  EXPECT_EQ(run(d, kStart, {{42.0, 23.0, 0.0, 3.0, 3.0}}).status, PlanStatus::StartInCollision);
  // A wall across the slot entrance: no escape.
  EXPECT_EQ(run(d, kStart, {{51.75, 41.0, 0.0, 12.0, 1.0}}).status, PlanStatus::NoEscape);
  // Facing the left wall 1.6 m ahead: the escape exists, but no forward M1/M2 reaches P2.
  const Plan blocked = run(d, TrailerAxleState{M_PI, M_PI, 15.0, 22.5});
  EXPECT_EQ(blocked.status, PlanStatus::NoSolution) << to_string(blocked.status);
  // The caller's budget is already spent.
  EXPECT_EQ(run(d, kStart, {}, [] { return true; }).status, PlanStatus::TimeBudgetSpent);
  // Unknown slot.
  BoxChecker chk(d.vp, d.ws, d.boxes);
  Scenario sc = dock_scenario(d, kStart);
  sc.target_slot = "nope";
  PlanningRequest req(sc, chk);
  EXPECT_EQ(IamPlanner(d.vp).plan(req).status, PlanStatus::InvalidInput);
}

TEST(IamPlanner, TwoArcSolveHitsTheTargetExactly) {
  VehicleParams vp;
  IamPlanner iam(vp);
  const TruckAxleState from{0.2, 0.1, 0.0, 0.0};
  // Target reached by two known arcs, so a solution exists.
  HitchAngleSolution hs(vp);
  auto drive = [&](TruckAxleState p, double K, double L) {
    const double th = K * L;
    const double c = std::abs(th) < 1e-9 ? L : 2.0 * std::sin(0.5 * th) / K;
    const double g = hs.propagate(p.beta - p.delta, K, L);
    p.x += c * std::cos(p.beta + 0.5 * th);
    p.y += c * std::sin(p.beta + 0.5 * th);
    p.beta += th;
    p.delta = p.beta - g;
    return p;
  };
  const TruckAxleState to = drive(drive(from, 0.03, 12.0), -0.06, 15.0);
  int evals = 0;
  const auto sols = iam.solve_two_arcs(from, to, &evals);
  ASSERT_FALSE(sols.empty());
  EXPECT_GT(evals, 0);
  const auto& s = sols.front();
  HitchAngleSolution h(vp);
  // Replay the arcs in closed form.
  auto arc = [](TruckAxleState p, double K, double L) {
    const double th = K * L;
    const double c = std::abs(th) < 1e-9 ? L : 2.0 * std::sin(0.5 * th) / K;
    p.x += c * std::cos(p.beta + 0.5 * th);
    p.y += c * std::sin(p.beta + 0.5 * th);
    p.beta += th;
    return p;
  };
  TruckAxleState p = arc(from, s.K1, s.s1);
  p = arc(p, s.K2, s.s2);
  const double g = h.propagate(h.propagate(from.beta - from.delta, s.K1, s.s1), s.K2, s.s2);
  EXPECT_NEAR(p.x, to.x, 0.01);
  EXPECT_NEAR(p.y, to.y, 0.01);
  EXPECT_NEAR(wrap_angle(p.beta - to.beta), 0.0, 1e-9);
  EXPECT_NEAR(g, to.beta - to.delta, 0.15);
  EXPECT_GE(s.s1, 0.0);
  EXPECT_GE(s.s2, 0.0);
  EXPECT_LE(std::abs(s.K1), iam.k3_max());
  EXPECT_LE(std::abs(s.K2), iam.k3_max());
}

}  // namespace
}  // namespace dockpilot
