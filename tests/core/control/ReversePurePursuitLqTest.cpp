// The reverse cascade's additions to the thesis: the centred turn-round for a goal behind the
// trailer, the actuator-delay cap on Q and the steering-hold limit of the reference hitch angle.
#include "dockpilot/control/ReversePurePursuitLq.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dockpilot/control/BenchmarkGains.hpp"
#include "dockpilot/control/ClosedLoopSimulator.hpp"

namespace dockpilot {
namespace {

constexpr double kPi = std::numbers::pi;

// The Astolfi set-up of Table 6.8 (issue 2): L1 = L2 = 5 m, H = -2.5 m, a CCW circle of radius
// 25 m, the rig on it backing clockwise (the wrong way round), v = -1 m/s, 500 s, Table 6.8
// circle gains with L_u = 10 m and gamma_ref <= 0.95 gamma_max (benchmark_gains::circle_reverse,
// the bench's circle_reverse row).
struct CircleCase {
  VehicleParams vehicle;
  ReferencePath path;
  TruckAxleState start;
  SimulationOptions options;
  ReversePurePursuitLqParams gains;
};

CircleCase wrong_way_circle() {
  CircleCase c;
  c.vehicle.L1 = 5.0;
  c.vehicle.L2 = 5.0;
  c.vehicle.H = -2.5;
  const double R = 25.0, lap = 2.0 * kPi * R;
  c.path = paths::arc(R, 0.0, kPi / 2, R, 5.0 * lap);
  const PathSample q = c.path.at(lap);
  const ReferencePath wrong = paths::arc(q.x, q.y, q.heading + kPi, -R, 10.0);
  c.start = state_from_path_error(wrong, 0.0, Direction::Reverse, c.vehicle, 0.0, 0.0, 0.0);
  c.options.speed = -1.0;
  c.options.max_time = 500.0;
  c.options.stop_at_path_end = false;
  c.options.start_s = lap;
  c.options.max_lateral_error = 60.0;
  c.options.record_every = 10;
  c.gains = benchmark_gains::circle_reverse();
  return c;
}

// Starting on the path facing the wrong way, MO_lat (the largest |e_lat| of the run, as the
// start is on the path) contains the turn-round. Centred on the path, the loop keeps it near one
// tightest turning radius r; turning straight towards the goal costs about a diameter.
TEST(ReversePurePursuitLq, CentredTurnRoundMeetsTheThesisCircleFigures) {
  CircleCase c = wrong_way_circle();
  ReversePurePursuitLq ctl(c.vehicle, c.gains);
  const double r =
      1.0 /
      std::abs(HitchLinearization(c.vehicle).trailer_curvature_for_hitch(ctl.gamma_ref_max()));
  const auto res = ClosedLoopSimulator(c.vehicle, c.options).run(ctl, c.path, c.start);
  ASSERT_EQ(res.status, RunStatus::Converged);
  EXPECT_LE(res.metrics.t_converge, 80.0);  // Table 6.8: 80 s
  EXPECT_LE(res.metrics.mo_lat, 9.9);       // Table 6.8: 9.9 m, issue definition
  EXPECT_LE(res.metrics.ess_lat, 0.12);     // Table 6.8: 0.12 m
  EXPECT_LT(res.metrics.mo_lat, 1.15 * r);
  EXPECT_LT(res.metrics.max_abs_gamma, c.vehicle.gamma_max);
  // Both sides of the path are used: the swerve goes one way, the loop the other.
  double e_min = 0.0, e_max = 0.0;
  for (const auto& p : res.trajectory) {
    e_min = std::min(e_min, p.lateral_error);
    e_max = std::max(e_max, p.lateral_error);
  }
  EXPECT_GT(std::min(-e_min, e_max), 0.7 * r);

  c.gains.centred_turn_round = false;
  ReversePurePursuitLq direct(c.vehicle, c.gains);
  const auto res_direct = ClosedLoopSimulator(c.vehicle, c.options).run(direct, c.path, c.start);
  EXPECT_GT(res_direct.metrics.mo_lat, 1.8 * r);
}

TEST(ReversePurePursuitLq, TurnRoundPhasesAndReset) {
  CircleCase c = wrong_way_circle();
  ReversePurePursuitLq ctl(c.vehicle, c.gains);
  PlantModel plant(c.vehicle, c.options.plant, c.start, 0.0, c.options.speed);
  ctl.reset(c.path, 0.0, c.options.start_s);
  bool swerved = false, looped = false;
  double swerve_ref = 0.0, loop_ref = 0.0;
  for (int k = 0; k < 8000; ++k) {
    const ControlOutput out = ctl.update({plant.measured(), plant.steering(), plant.speed(), 0.01});
    if (ctl.turn_round() == ReversePurePursuitLq::TurnRound::Swerve) {
      EXPECT_FALSE(looped) << "swerve after the loop, step " << k;
      swerved = true;
      swerve_ref = out.gamma_ref;
    } else if (ctl.turn_round() == ReversePurePursuitLq::TurnRound::Loop) {
      EXPECT_TRUE(swerved);
      looped = true;
      loop_ref = out.gamma_ref;
    }
    EXPECT_LE(std::abs(out.gamma_ref), ctl.gamma_ref_max() + 1e-12);
    plant.step({out.steering, c.options.speed});
  }
  EXPECT_TRUE(swerved);
  EXPECT_TRUE(looped);
  EXPECT_EQ(ctl.turn_round(), ReversePurePursuitLq::TurnRound::None);  // goal in front again
  EXPECT_NEAR(swerve_ref, -loop_ref, 1e-12);
  EXPECT_NEAR(std::abs(loop_ref), ctl.gamma_ref_max(), 1e-12);
  // A fresh maneuver starts outside the turn-round.
  ctl.reset(c.path, 0.0, c.options.start_s);
  EXPECT_EQ(ctl.turn_round(), ReversePurePursuitLq::TurnRound::None);
}

// The Pradalier set-up of Table 6.8 on the lagged plant (0.2 s lag, 0.1 s dead time) at a
// steering-rate limit of 10 deg/s: the scheduled Q of up to 10.5 makes the inner loop too fast
// for the delayed actuator and it jackknifes; told the delay, the stabiliser caps Q and converges.
TEST(ReversePurePursuitLq, ActuatorDelayCapStabilisesTheLaggedSmallRig) {
  VehicleParams v;
  v.L1 = 1.2;
  v.L2 = 1.2;
  v.H = -0.45;
  v.alpha_rate_max = 10.0 * kPi / 180.0;
  const ReferencePath path = paths::straight(0.0, 0.0, 0.0, 60.0);
  const auto s0 = state_from_path_error(path, 0.0, Direction::Reverse, v, 0.0, 0.0, 1.0);
  ReversePurePursuitLqParams g = benchmark_gains::straight_reverse();
  SimulationOptions o;
  o.speed = -0.5;
  o.max_time = 180.0;
  o.start_s = 0.0;
  o.plant = PlantOptions::lagged();
  {
    ReversePurePursuitLq ctl(v, g);
    EXPECT_EQ(ClosedLoopSimulator(v, o).run(ctl, path, s0).status, RunStatus::Jackknife);
  }
  g.actuator_delay = o.plant.steering_lag_tau + o.plant.dead_time;
  ReversePurePursuitLq ctl(v, g);
  const auto r = ClosedLoopSimulator(v, o).run(ctl, path, s0);
  ASSERT_EQ(r.status, RunStatus::Converged);
  EXPECT_LE(r.metrics.mo_lat, 0.09);
  EXPECT_LE(r.metrics.ess_lat, 0.004);
  // Every logged Q respects the bandwidth cap at the logged linearisation point.
  const HitchLinearization lin(v);
  for (const auto& p : r.trajectory) {
    if (std::abs(p.v) < 0.1) continue;
    const double ae = lin.steering_for_hitch(p.gamma_ref);
    const double A = lin.a_bar(p.gamma_ref, ae), B = lin.b_bar(p.gamma_ref, ae);
    const double pole = std::abs(p.v) * std::sqrt(A * A + B * B * p.q);
    EXPECT_LE(pole,
              std::max(g.bandwidth_delay_product / g.actuator_delay, std::abs(p.v * A)) + 1e-9)
        << "t " << p.t;
  }
}

TEST(ReversePurePursuitLq, ReferenceHitchLeavesSteeringToHoldIt) {
  VehicleParams v;  // Table 5.1, but a steering system of only 0.2 rad
  v.alpha_max = 0.2;
  ReversePurePursuitLqParams g;
  const ReversePurePursuitLq ctl(v, g);
  const HitchLinearization lin(v);
  EXPECT_LT(ctl.gamma_ref_max(), g.gamma_ref_fraction * v.gamma_max);
  EXPECT_NEAR(lin.steering_for_hitch(ctl.gamma_ref_max()), g.steering_hold_fraction * v.alpha_max,
              1e-9);
  // Table 5.1 as it is: the hitch bound binds, not the steering.
  const ReversePurePursuitLq t51(VehicleParams{}, g);
  EXPECT_DOUBLE_EQ(t51.gamma_ref_max(), g.gamma_ref_fraction * VehicleParams{}.gamma_max);

  ReversePurePursuitLqParams bad = g;
  bad.actuator_delay = -0.1;
  EXPECT_THROW(ReversePurePursuitLq(v, bad), std::invalid_argument);
  bad = g;
  bad.steering_hold_fraction = 0.0;
  EXPECT_THROW(ReversePurePursuitLq(v, bad), std::invalid_argument);
  bad = g;
  bad.gamma_ref_fraction = 1.0;  // the thesis cascade: allowed
  EXPECT_NO_THROW(ReversePurePursuitLq(v, bad));
}

}  // namespace
}  // namespace dockpilot
