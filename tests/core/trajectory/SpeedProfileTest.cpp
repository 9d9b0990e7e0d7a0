#include "dockpilot/trajectory/SpeedProfile.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../plan/PlanTestUtil.hpp"

namespace dockpilot {
namespace {

TEST(SpeedProfile, RespectsLimitsOnEveryInstant) {
  SpeedLimits lim;
  for (double L : {0.3, 2.0, 8.0, 25.0, 120.0}) {
    for (double cap : {1.39, 2.78}) {
      for (double kmax : {0.0, 0.08, 0.22}) {
        const SpeedProfile p = SpeedProfile::make(L, cap, kmax, lim);
        ASSERT_GT(p.duration(), 0.0);
        EXPECT_NEAR(p.distance_at(p.duration()), L, 1e-9);
        EXPECT_EQ(p.speed_at(0.0), 0.0);
        EXPECT_EQ(p.speed_at(p.duration()), 0.0);
        double prev_s = 0.0;
        for (int i = 0; i <= 2000; ++i) {
          const double t = p.duration() * i / 2000.0;
          EXPECT_LE(p.speed_at(t), cap + 1e-12);
          EXPECT_LE(std::abs(p.accel_at(t)), lim.a_max + 1e-9);
          EXPECT_LE(std::abs(p.jerk_at(t)), lim.jerk_max + 1e-9);
          if (kmax > 0.0 && p.cruise_speed() > 0.0) {
            // (4.24) as a bound on the acceleration
            EXPECT_LE(std::abs(p.accel_at(t)),
                      lim.jerk_lat_max / kmax / (3.0 * p.cruise_speed()) + 1e-9);
          }
          const double s = p.distance_at(t);
          EXPECT_GE(s, prev_s - 1e-12);
          prev_s = s;
        }
      }
    }
  }
}

TEST(SpeedProfile, ReachesCapOnLongManeuverAndInvertsTime) {
  SpeedLimits lim;
  const SpeedProfile p = SpeedProfile::make(100.0, 2.78, 0.0, lim);
  EXPECT_DOUBLE_EQ(p.cruise_speed(), 2.78);
  // T = max(sqrt(6 dv / u), 1.5 dv / a) = max(2.357, 2.78)
  EXPECT_NEAR(p.transition_time(), 2.78, 1e-12);
  EXPECT_NEAR(p.speed_at(p.transition_time() * 0.5), 1.39, 1e-12);
  for (double s : {0.1, 3.0, 50.0, 99.9}) EXPECT_NEAR(p.distance_at(p.time_at(s)), s, 1e-9);
}

TEST(SpeedProfile, AppliedToPlanZeroAtEveryDirectionChangeAndCaps) {
  VehicleParams vp;
  using testing::Piece;
  Plan plan;
  plan.vehicle = vp;
  plan.maneuvers.push_back(
      testing::drive({0, 0, 0, 0}, Direction::Forward, {{0.0, 10}, {0.05, 15}, {0.0, 5}}, vp));
  plan.maneuvers.push_back(testing::drive(plan.maneuvers[0].samples.back().truck_state(),
                                          Direction::Reverse, {{-0.06, 20}, {0.0, 8}}, vp));
  plan.maneuvers.push_back(testing::drive(plan.maneuvers[1].samples.back().truck_state(),
                                          Direction::Forward, {{0.0, 1.5}}, vp));
  SpeedLimits lim;
  apply_speed_profile(plan, lim);
  double prev_t = -1.0;
  for (const auto& m : plan.maneuvers) {
    EXPECT_EQ(m.samples.front().v, 0.0);
    EXPECT_EQ(m.samples.back().v, 0.0);
    const bool fwd = m.direction == Direction::Forward;
    for (std::size_t i = 0; i < m.samples.size(); ++i) {
      const auto& s = m.samples[i];
      EXPECT_GE(s.t, prev_t);
      prev_t = s.t;
      if (fwd) {
        EXPECT_GE(s.v, 0.0);
        EXPECT_LE(s.v, 2.78 + 1e-12);
      } else {
        EXPECT_LE(s.v, 0.0);
        EXPECT_GE(s.v, -1.39 - 1e-12);
      }
      EXPECT_LE(s.v * s.v * std::abs(s.curvature), lim.a_lat_max + 1e-9);
      if (i > 0) {
        const auto& a = m.samples[i - 1];
        const double dt = s.t - a.t;
        ASSERT_GT(dt, 0.0);
        // Finite-difference acceleration stays within the comfort limit.
        EXPECT_LE(std::abs(s.v - a.v) / dt, lim.a_max * 1.02 + 1e-6);
      }
    }
  }
}

TEST(SpeedProfile, GivenCruiseCapsReplaceTheSteeringRateCap) {
  VehicleParams vp;
  Plan plan;
  plan.vehicle = vp;
  // A fast steering change: the steering-rate cap binds well below the forward limit.
  plan.maneuvers.push_back(testing::drive({0, 0, 0, 0}, Direction::Forward,
                                          {{0.0, 10}, {0.1, 10}, {-0.1, 10}, {0.0, 10}}, vp));
  SpeedLimits lim;
  auto vmax = [](const Plan& p) {
    double v = 0.0;
    for (const auto& s : p.maneuvers[0].samples) v = std::max(v, std::abs(s.v));
    return v;
  };
  Plan geometric = plan;
  apply_speed_profile(geometric, lim);
  Plan capped = plan;
  apply_speed_profile(capped, lim, std::vector<double>{0.6});
  Plan high = plan;
  apply_speed_profile(high, lim, std::vector<double>{10.0});
  EXPECT_NEAR(vmax(capped), 0.6, 0.02);
  EXPECT_GT(vmax(high), vmax(geometric) + 0.1);  // no steering-rate cap ...
  for (const auto& s : high.maneuvers[0].samples)  // ... but lateral acceleration still
    EXPECT_LE(s.v * s.v * std::abs(s.curvature), lim.a_lat_max + 1e-9);
  EXPECT_THROW(apply_speed_profile(capped, lim, std::vector<double>{}), std::invalid_argument);
}

}  // namespace
}  // namespace dockpilot
