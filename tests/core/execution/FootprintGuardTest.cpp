#include "dockpilot/execution/FootprintGuard.hpp"

#include <gtest/gtest.h>

#include "../planning/PlanningTestScenes.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {
namespace {

// An empty yard 100 m x 40 m; the truck drives towards its east edge.
Scenario yard() {
  return testing_scenes::open_yard(30.0, {0.0, 0.0, 50.0, 20.0});
}

TEST(FootprintGuard, PredictsTheWorkspaceEdgeAheadAndWhenItIsReached) {
  const Scenario s = yard();
  const TwoLevelCollisionChecker chk(s);
  const FootprintGuard guard(s.vehicle, chk);
  // Truck front bumper at x = rear axle + (length - rear_overhang) = x + 5: 2 m from the edge.
  const TruckAxleState x{0.0, 0.0, 93.0, 20.0};
  ASSERT_TRUE(chk.is_valid(x));
  auto hit = guard.check(x, 0.0, 2.0, 50.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_GT(hit->distance, 1.7);  // the contact is 2 m ahead, found within one 0.2 m step
  EXPECT_LT(hit->distance, 2.3);
  EXPECT_NEAR(hit->time, hit->distance / 2.0, 1e-9);
  // The maneuver ends before the edge: the truck stops there, nothing to predict beyond.
  EXPECT_FALSE(guard.check(x, 0.0, 2.0, 1.5).has_value());
  // Reversing away, standing still, or too slow to get there within the horizon: no contact.
  EXPECT_FALSE(guard.check(x, 0.0, -2.0, 50.0).has_value());
  EXPECT_FALSE(guard.check(x, 0.0, 0.0, 50.0).has_value());
  EXPECT_FALSE(guard.check(x, 0.0, 1.0, 50.0).has_value());  // 1.5 m in 1.5 s
  // Steering hard left turns the bumper away from the edge.
  EXPECT_FALSE(guard.check({0.0, 0.0, 90.0, 20.0}, 0.6, 2.0, 50.0).has_value());
  EXPECT_TRUE(guard.check({0.0, 0.0, 90.0, 20.0}, 0.0, 4.0, 50.0).has_value());  // 6 m
}

TEST(FootprintGuard, AFootprintAlreadyInAZoneIsAContactNow) {
  Scenario s = yard();
  StaticObstacle o;
  o.id = "crate";
  o.type = ObstacleType::Generic;
  o.shape = OrientedBox{{60.0, 20.0, 0.0}, 1.0, 1.0};
  s.obstacles.push_back(o);
  const TwoLevelCollisionChecker chk(s);
  const FootprintGuard guard(s.vehicle, chk);
  auto hit = guard.check({0.0, 0.0, 57.0, 20.0}, 0.0, 0.0, 0.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->time, 0.0);
  // Reversing towards it: the trailer's rear bumper 1 m from the crate's 0.3 m zone.
  const VehicleParams& v = s.vehicle;
  const double truck_x = 60.5 + 0.3 + 1.0 + (v.L1 - v.H) + v.trailer.rear_overhang;
  const TruckAxleState behind{0.0, 0.0, truck_x, 20.0};
  ASSERT_TRUE(chk.is_valid(behind));
  auto rev = guard.check(behind, 0.0, -1.39, 50.0);
  ASSERT_TRUE(rev.has_value());
  EXPECT_NEAR(rev->distance, 1.0, 0.25);
  EXPECT_FALSE(guard.check(behind, 0.0, 1.39, 50.0).has_value());
}

}  // namespace
}  // namespace dockpilot
