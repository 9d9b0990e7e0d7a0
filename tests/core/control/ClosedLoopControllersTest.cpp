// Closed-loop behaviour of both controllers on the kinematic plant (PlantOptions defaults).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dockpilot/control/ClosedLoopSimulator.hpp"
#include "dockpilot/control/ForwardPurePursuit.hpp"
#include "dockpilot/control/ReversePurePursuitLq.hpp"
#include "dockpilot/model/KinematicModel.hpp"

namespace dockpilot {
namespace {

constexpr double kPi = std::numbers::pi;

// Every recorded step: commanded angle within +-alpha_max, change within rate * dt.
void expect_saturation_held(const SimulationResult& r, const VehicleParams& p, double dt,
                            double initial_steering = 0.0) {
  double prev = initial_steering;
  for (const auto& q : r.trajectory) {
    ASSERT_LE(std::abs(q.steering_cmd), p.alpha_max) << "t " << q.t;
    ASSERT_LE(std::abs(q.steering_cmd - prev), p.alpha_rate_max * dt + 1e-12) << "t " << q.t;
    ASSERT_LE(std::abs(q.steering), p.alpha_max);
    prev = q.steering_cmd;
  }
  EXPECT_LE(r.metrics.max_abs_steering, p.alpha_max);
  EXPECT_LE(r.metrics.max_abs_steering_rate, p.alpha_rate_max + 1e-9);
}

TEST(ReversePurePursuitLq, ConvergesToAStraightLineWithinLimits) {
  const VehicleParams p;  // Table 5.1, Table 5.2 gains
  const ReferencePath path = paths::straight(0.0, 0.0, 0.0, 80.0);
  SimulationOptions o;
  o.speed = -1.39;
  o.max_time = 120.0;
  o.start_s = 0.0;
  for (const double e0 : {-3.0, 1.0, 2.5}) {
    ReversePurePursuitLq ctl(p);
    const auto s0 = state_from_path_error(path, 0.0, Direction::Reverse, p, 0.0, 0.0, e0);
    const auto r = ClosedLoopSimulator(p, o).run(ctl, path, s0);
    EXPECT_EQ(r.status, RunStatus::Converged) << "e0 " << e0;
    EXPECT_LT(r.metrics.ef_lat, 0.01);
    EXPECT_LT(r.metrics.ef_delta, 0.01);
    EXPECT_LT(r.metrics.max_abs_gamma, p.gamma_max);
    expect_saturation_held(r, p, o.plant.dt);
  }
}

// On a circle the reverse cascade settles at the closed-form equilibrium: trailer body-frame
// curvature -1/R (it backs round a CCW circle), gamma_e from the corrected (5.7), and the steady
// steering (5.14).
TEST(ReversePurePursuitLq, SettlesAtTheClosedFormEquilibriumOnACircle) {
  const VehicleParams p;
  const double R = 30.0;
  // Extended past the measured 200 m so the look-ahead at the end still sees the circle.
  const ReferencePath path = paths::arc(0.0, 0.0, 0.0, R, 200.0).with_extension(20.0);
  SimulationOptions o;
  o.stop_s = 200.0;
  o.speed = -1.0;
  o.max_time = 400.0;
  o.start_s = 0.0;
  ReversePurePursuitLq ctl(p);
  const auto s0 = state_from_path_error(path, 0.0, Direction::Reverse, p, 0.0, 0.0, 0.5);
  const auto r = ClosedLoopSimulator(p, o).run(ctl, path, s0);
  ASSERT_EQ(r.status, RunStatus::Converged);
  const double k = -1.0 / R;
  const double ge = std::atan(k * p.L1) - std::asin(k * p.H / std::sqrt(1 + k * k * p.L1 * p.L1));
  const auto& last = r.trajectory.back();
  EXPECT_NEAR(last.gamma, ge, 1e-3);
  EXPECT_NEAR(last.steering, std::atan2(p.L2 * std::sin(ge), p.L1 - p.H * std::cos(ge)), 2e-3);
  EXPECT_LT(std::abs(last.lateral_error), 5e-3);
}

TEST(ReversePurePursuitLq, JackknifeEndsTheRunAsAFailure) {
  VehicleParams p;
  p.alpha_rate_max = 0.01;  // a steering system too slow to catch the trailer
  const ReferencePath path = paths::straight(0.0, 0.0, 0.0, 80.0);
  SimulationOptions o;
  o.speed = -1.39;
  o.max_time = 100.0;
  o.start_s = 0.0;
  ReversePurePursuitLq ctl(p);
  const TrailerAxleState t0{kPi + 0.6, kPi, 0.0, 0.0};  // hitch 34 deg
  const auto r = ClosedLoopSimulator(p, o).run(ctl, path, to_truck_axle(t0, p));
  EXPECT_EQ(r.status, RunStatus::Jackknife);
  EXPECT_FALSE(r.metrics.converged);
  ASSERT_GE(r.trajectory.size(), 2u);
  EXPECT_GT(std::abs(r.trajectory.back().gamma), p.gamma_max);
  EXPECT_LE(std::abs(r.trajectory[r.trajectory.size() - 2].gamma), p.gamma_max);
  EXPECT_LT(r.trajectory.back().t, 100.0);
}

TEST(ForwardPurePursuit, ConvergesToAStraightLineFromLargeErrorsWithoutJackknife) {
  const VehicleParams p;  // Table 5.1, Table 5.2 gains
  const ReferencePath path = paths::straight(0.0, 0.0, 0.0, 120.0);
  SimulationOptions o;
  o.speed = 1.39;
  o.max_time = 150.0;
  o.start_s = 0.0;
  for (const double y : {-10.0, 4.0}) {
    for (const double b : {-kPi / 2, 0.3, kPi / 2}) {
      ForwardPurePursuit ctl(p);
      const auto r = ClosedLoopSimulator(p, o).run(ctl, path, TruckAxleState{b, b, 0.0, y});
      EXPECT_EQ(r.status, RunStatus::Converged) << "y " << y << " beta " << b;
      EXPECT_LT(r.metrics.ef_lat, 0.01);
      EXPECT_LT(r.metrics.max_abs_gamma, p.gamma_max);
      expect_saturation_held(r, p, o.plant.dt);
    }
  }
}

TEST(ForwardPurePursuit, SettlesOnACircleAtTheModelsEquilibriumHitch) {
  const VehicleParams p;
  const double R = 25.0;
  const ReferencePath path = paths::arc(0.0, 0.0, 0.0, R, 250.0).with_extension(20.0);
  SimulationOptions o;
  o.stop_s = 250.0;
  o.speed = 2.0;
  o.max_time = 200.0;
  o.start_s = 0.0;
  ForwardPurePursuit ctl(p);
  const auto r = ClosedLoopSimulator(p, o).run(ctl, path, TruckAxleState{0.0, 0.0, 0.0, -1.0});
  ASSERT_EQ(r.status, RunStatus::Converged);
  const auto& last = r.trajectory.back();
  EXPECT_NEAR(last.gamma, KinematicModel(p).equilibrium_hitch(1.0 / R), 1e-3);
  EXPECT_NEAR(std::tan(last.steering) / p.L2, 1.0 / R, 2e-4);
  EXPECT_LT(std::abs(last.lateral_error), 0.01);
}

TEST(ClosedLoopSimulator, RejectsMisuse) {
  const VehicleParams p;
  const ReferencePath path = paths::straight(0.0, 0.0, 0.0, 10.0);
  SimulationOptions o;
  o.speed = 1.0;
  ReversePurePursuitLq rev(p);
  EXPECT_THROW(ClosedLoopSimulator(p, o).run(rev, path, TruckAxleState{}), std::invalid_argument);
  o.speed = 0.0;
  EXPECT_THROW(ClosedLoopSimulator(p, o), std::invalid_argument);
  ForwardPurePursuit fwd(p);
  EXPECT_THROW(fwd.update(ControlInput{}), std::logic_error);
}

// The plan executor switches controllers per maneuver; reset() must forget the previous one.
TEST(PathFollowingController, ResetStartsAFreshManeuver) {
  const VehicleParams p;
  const ReferencePath a = paths::straight(0.0, 0.0, 0.0, 50.0);
  const ReferencePath b = paths::straight(100.0, 5.0, kPi / 2, 50.0);
  ForwardPurePursuit ctl(p);
  ctl.reset(a, 0.0, 0.0);
  ControlInput in{TruckAxleState{0.0, 0.0, 10.0, 1.0}, 0.0, 1.0, 0.01};
  for (int i = 0; i < 200; ++i) ctl.update(in);
  EXPECT_LT(ctl.previous_command(), -0.05);  // steering right towards the line
  ctl.reset(b, 0.0);
  EXPECT_DOUBLE_EQ(ctl.previous_command(), 0.0);
  in.measured = TruckAxleState{kPi / 2, kPi / 2, 100.0, 10.0};
  const ControlOutput out = ctl.update(in);
  EXPECT_NEAR(out.s, 5.0, 1e-9);  // projected on the new path, not near the old hint
  EXPECT_NEAR(out.lateral_error, 0.0, 1e-9);
}

}  // namespace
}  // namespace dockpilot
