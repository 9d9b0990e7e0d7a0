#include "dockpilot/control/SteeringLimiter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace dockpilot {
namespace {

TEST(SteeringLimiter, NeverExceedsAngleOrRateOnRandomDemands) {
  SteeringLimiter lim(0.68, 0.6);
  lim.reset(0.3);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> demand(-3.0, 3.0);
  double prev = lim.last();
  for (int i = 0; i < 100000; ++i) {
    const double dt = i % 3 == 0 ? 0.01 : 0.02;
    const double a = lim.apply(demand(rng), dt);
    ASSERT_LE(std::abs(a), 0.68);
    ASSERT_LE(std::abs(a - prev), 0.6 * dt + 1e-15);
    prev = a;
  }
}

TEST(SteeringLimiter, ReachesAReachableDemandExactlyAndHoldsOnNaN) {
  SteeringLimiter lim(0.68, 0.6);
  lim.reset(2.0);  // clamped to the bound
  EXPECT_DOUBLE_EQ(lim.last(), 0.68);
  EXPECT_DOUBLE_EQ(lim.apply(0.675, 0.01), 0.675);
  EXPECT_DOUBLE_EQ(lim.apply(0.0, 0.01), 0.675 - 0.006);
  EXPECT_DOUBLE_EQ(lim.apply(NAN, 0.01), 0.675 - 0.006);
  EXPECT_THROW(SteeringLimiter(0.0, 0.6), std::invalid_argument);
  EXPECT_THROW(SteeringLimiter(0.68, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace dockpilot
