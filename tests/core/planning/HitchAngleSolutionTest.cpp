#include "dockpilot/planning/HitchAngleSolution.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace dockpilot {
namespace {

double rk4(const HitchAngleSolution& h, double g, double K, double s, int n) {
  const double dh = s / n;
  for (int i = 0; i < n; ++i) {
    const double k1 = h.rate(g, K);
    const double k2 = h.rate(g + 0.5 * dh * k1, K);
    const double k3 = h.rate(g + 0.5 * dh * k2, K);
    const double k4 = h.rate(g + dh * k3, K);
    g += dh / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return g;
}

TEST(HitchAngleSolution, MatchesFineIntegrationForwardAndReverse) {
  VehicleParams vp;
  HitchAngleSolution h(vp);
  for (double K : {-0.2, -0.08, -0.01, 0.0, 1e-7, 0.03, 0.0824, 0.15, 0.2245}) {
    for (double g0 : {-0.6, -0.1, 0.0, 0.3, 0.7}) {
      for (double s : {-20.0, -3.0, 0.5, 7.0, 40.0}) {
        const double ref = rk4(h, g0, K, s, 20000);
        if (!std::isfinite(ref) || std::abs(ref) > 2.5) continue;  // jackknifed: out of scope
        EXPECT_NEAR(h.propagate(g0, K, s), ref, 1e-8) << "K=" << K << " g0=" << g0 << " s=" << s;
      }
    }
  }
}

TEST(HitchAngleSolution, ForwardConvergesToEquilibriumOfTheModel) {
  VehicleParams vp;
  HitchAngleSolution h(vp);
  const double K = 0.06;
  const double g = h.propagate(0.0, K, 400.0);
  EXPECT_NEAR(h.rate(g, K), 0.0, 1e-12);
  // Equilibrium of (3.1): sin g + K H cos g = K L1.
  EXPECT_NEAR(std::sin(g) + K * vp.H * std::cos(g), K * vp.L1, 1e-10);
}

TEST(HitchAngleSolution, IsInvertible) {
  VehicleParams vp;
  HitchAngleSolution h(vp);
  const double g1 = h.propagate(0.2, -0.05, 12.0);
  EXPECT_NEAR(h.propagate(g1, -0.05, -12.0), 0.2, 1e-10);
}

}  // namespace
}  // namespace dockpilot
