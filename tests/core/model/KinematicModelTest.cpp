#include "dockpilot/model/KinematicModel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace dockpilot {
namespace {

TEST(KinematicModel, ConstantCurvatureLandsOnClosedFormArcWithin1mm) {
  const VehicleParams p;
  const KinematicModel m(p);
  for (const double alpha : {0.0, 0.05, -0.2, 0.4, 0.68}) {
    for (const double v : {2.78, -1.39}) {
      TruckAxleState s{0.3, 0.3, 5.0, -2.0};
      const double dt = 0.01;
      const int n = static_cast<int>(std::lround(50.0 / std::abs(v) / dt));
      for (int i = 0; i < n; ++i) s = m.step(s, v, alpha, dt);
      const double len = v * dt * n;  // signed arc length actually driven
      const double K = std::tan(alpha) / p.L2;
      double ex, ey;
      if (K == 0.0) {
        ex = 5.0 + len * std::cos(0.3);
        ey = -2.0 + len * std::sin(0.3);
      } else {
        // Centre of the circle, then rotate around it by K * len.
        const double cx = 5.0 - std::sin(0.3) / K, cy = -2.0 + std::cos(0.3) / K;
        const double b1 = 0.3 + K * len;
        ex = cx + std::sin(b1) / K;
        ey = cy - std::cos(b1) / K;
      }
      EXPECT_NEAR(s.x, ex, 1e-3) << "alpha " << alpha << " v " << v;
      EXPECT_NEAR(s.y, ey, 1e-3) << "alpha " << alpha << " v " << v;
      EXPECT_NEAR(s.beta, 0.3 + K * len, 1e-9);
    }
  }
}

TEST(KinematicModel, HitchConvergesToEquilibriumDrivingForward) {
  const VehicleParams p;
  const KinematicModel m(p);
  for (const double alpha : {0.1, -0.3, 0.35}) {
    TruckAxleState s{0.0, 0.0, 0.0, 0.0};
    for (int i = 0; i < 20000; ++i) s = m.step(s, 2.0, alpha, 0.01);  // 400 m
    const double gamma = s.beta - s.delta;
    // tan(alpha_e) = L2 sin(gamma_e) / (L1 - H cos(gamma_e)), parameters.md slip 2.
    EXPECT_NEAR(std::tan(alpha), p.L2 * std::sin(gamma) / (p.L1 - p.H * std::cos(gamma)), 1e-6);
    EXPECT_NEAR(m.equilibrium_steering(gamma), alpha, 1e-6);
    EXPECT_NEAR(m.equilibrium_hitch(std::tan(alpha) / p.L2), gamma, 1e-6);
  }
}

TEST(KinematicModel, NoEquilibriumBeyondTheCurvatureTheTrailerCanHold) {
  const KinematicModel m{VehicleParams{}};
  // K L1 > sqrt(1 + K^2 H^2): the trailer keeps turning relative to the truck.
  EXPECT_TRUE(std::isnan(m.equilibrium_hitch(std::tan(0.5) / 3.6)));
}

TEST(KinematicModel, EquilibriumIsAFixedPointOfTheHitchOde) {
  const VehicleParams p;
  const KinematicModel m(p);
  for (double g = -0.7; g <= 0.7; g += 0.1) {
    EXPECT_NEAR(m.gamma_rate(g, -1.39, m.equilibrium_steering(g)), 0.0, 1e-12);
  }
}

TEST(KinematicModel, RatesOfTrailerFormMatchFiniteDifferenceOfTruckForm) {
  // (3.1) and (3.2) describe the same motion: differentiate the exact conversion numerically.
  VehicleParams p;
  for (const double H : {0.6, -0.45}) {
    p.H = H;
    const KinematicModel m(p);
    const TruckAxleState s{0.4, 0.1, 3.0, 1.0};
    const double v = -1.2, alpha = 0.3, dt = 1e-6;
    const TrailerAxleState a = to_trailer_axle(s, p);
    const TrailerAxleState b = to_trailer_axle(m.step(s, v, alpha, dt), p);
    const TrailerAxleRates r = m.rates(a, v, alpha);
    EXPECT_NEAR((b.x - a.x) / dt, r.x, 1e-5);
    EXPECT_NEAR((b.y - a.y) / dt, r.y, 1e-5);
    EXPECT_NEAR((b.delta - a.delta) / dt, r.delta, 1e-5);
    EXPECT_NEAR((b.beta - a.beta) / dt, r.beta, 1e-5);
  }
}

TEST(KinematicModel, PositiveHitchOffsetPutsHitchAheadOfTruckAxle) {
  const VehicleParams p;  // H = 0.6
  const TruckAxleState s{0.0, 0.0, 10.0, 0.0};
  const Point2 h = hitch_point(s, p);
  EXPECT_NEAR(h.x, 10.6, 1e-12);
  const TrailerAxleState t = to_trailer_axle(s, p);
  EXPECT_NEAR(t.x, 10.6 - 9.0, 1e-12);
}

TEST(KinematicModel, ConversionsAreExactInverses) {
  VehicleParams p;
  p.H = -0.45;
  for (double b = -3.0; b < 3.0; b += 0.7) {
    const TrailerAxleState t{b, b - 0.3, -4.0, 7.5};
    const TrailerAxleState r = to_trailer_axle(to_truck_axle(t, p), p);
    EXPECT_NEAR(r.x, t.x, 1e-12);
    EXPECT_NEAR(r.y, t.y, 1e-12);
    EXPECT_EQ(r.beta, t.beta);
    EXPECT_EQ(r.delta, t.delta);
  }
}

TEST(KinematicModel, ReverseIsUnstableForwardIsStable) {
  const VehicleParams p;
  const KinematicModel m(p);
  EXPECT_LT(m.gamma_rate(0.1, 1.0, 0.0), 0.0);   // forward: hitch angle decays
  EXPECT_GT(m.gamma_rate(0.1, -1.0, 0.0), 0.0);  // reverse: it grows (jackknife)
}

TEST(WrapAngle, WrapsToHalfOpenInterval) {
  EXPECT_NEAR(wrap_angle(3.0 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(0.5), 0.5, 1e-15);
  EXPECT_NEAR(wrap_angle(-7.0), -7.0 + 2.0 * std::numbers::pi, 1e-12);
}

}  // namespace
}  // namespace dockpilot
