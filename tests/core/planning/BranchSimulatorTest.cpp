// core/dockpilot/planning/BranchSimulator: closed-loop branches and the forward steering reserve.
#include "dockpilot/planning/BranchSimulator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace dockpilot {
namespace {

// A forward guide that asks for more than full lock: a straight run-in, then 25 m at 1.2 K_max.
BranchGuide sharp_forward_guide(const VehicleParams& vp) {
  BranchGuide g;
  g.start = {0.0, 0.0, 0.0};
  g.pieces = {{0.0, 5.0}, {1.2 * vp.max_curvature(), 25.0}};
  return g;
}

// Largest |steering| the branch applied after its initial one.
double largest_steering(const BranchOutcome& o) {
  double m = 0.0;
  for (std::size_t i = 1; i < o.steering.size(); ++i) m = std::max(m, std::abs(o.steering[i]));
  return m;
}

TEST(BranchSimulator, ForwardBranchSaturatesAtFullLockWithoutReserve) {
  const VehicleParams vp;
  BranchSimulatorParams p;
  p.forward_steering_reserve = 0.0;
  const BranchSimulator sim(vp, p);
  const BranchOutcome o = sim.simulate(TruckAxleState{}, 0.0, Direction::Forward,
                                       sharp_forward_guide(vp), 30.0, nullptr);
  ASSERT_GT(o.steering.size(), 50u);
  EXPECT_NEAR(largest_steering(o), vp.alpha_max, 1e-9);
}

TEST(BranchSimulator, ForwardReserveLeavesSteeringAuthorityUnusedAndKeepsTheRateLimit) {
  const VehicleParams vp;
  const BranchSimulatorParams p;  // the default reserve, 0.04 rad
  ASSERT_DOUBLE_EQ(p.forward_steering_reserve, 0.04);
  const BranchSimulator sim(vp, p);
  const BranchOutcome o = sim.simulate(TruckAxleState{}, 0.0, Direction::Forward,
                                       sharp_forward_guide(vp), 30.0, nullptr);
  ASSERT_GT(o.steering.size(), 50u);
  for (std::size_t i = 1; i < o.steering.size(); ++i) {
    EXPECT_LE(std::abs(o.steering[i]), vp.alpha_max - 0.04 + 1e-12) << "step " << i;
    EXPECT_LE(std::abs(o.steering[i] - o.steering[i - 1]),
              vp.alpha_rate_max * p.dt_forward + 1e-9)
        << "step " << i;
  }
  // Without the reserve the same branch does steer beyond it (to full lock).
  BranchSimulatorParams full = p;
  full.forward_steering_reserve = 0.0;
  const BranchOutcome f = BranchSimulator(vp, full).simulate(
      TruckAxleState{}, 0.0, Direction::Forward, sharp_forward_guide(vp), 30.0, nullptr);
  EXPECT_GT(largest_steering(f), vp.alpha_max - 0.04 + 0.01);
}

}  // namespace
}  // namespace dockpilot
