#include "dockpilot/scene/SceneGeometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace dockpilot {
namespace {

std::vector<Point2> square(double x0, double y0, double size) {
  return {{x0, y0}, {x0 + size, y0}, {x0 + size, y0 + size}, {x0, y0 + size}};
}

TEST(SceneGeometry, TrailerFootprintAtTheTrailerAxleAlongDelta) {
  const VehicleParams p;
  const TrailerAxleState s{0.0, 0.0, 10.0, 5.0};
  const auto c = trailer_corners(s, p);
  EXPECT_NEAR(c[0].x, 10.0 - 3.1, 1e-12);
  EXPECT_NEAR(c[0].y, 5.0 - 1.275, 1e-12);
  EXPECT_NEAR(c[2].x, 10.0 - 3.1 + 13.6, 1e-12);
  EXPECT_NEAR(c[2].y, 5.0 + 1.275, 1e-12);
}

TEST(SceneGeometry, TruckFootprintFromTheTruckRearAxleAlongBeta) {
  const VehicleParams p;
  // Straight: truck rear axle at L1 - H = 8.4 m ahead of the trailer axle.
  auto c = truck_corners({0.0, 0.0, 0.0, 0.0}, p);
  EXPECT_NEAR(c[0].x, 8.4 - 1.0, 1e-12);
  EXPECT_NEAR(c[1].x, 8.4 + 5.0, 1e-12);
  // Jack-knifed by 90 deg: hitch at (9, 0), truck axle H behind it along beta = pi/2.
  c = truck_corners({std::numbers::pi / 2, 0.0, 0.0, 0.0}, p);
  EXPECT_NEAR(c[0].x, 9.0 + 1.275, 1e-12);
  EXPECT_NEAR(c[0].y, -0.6 - 1.0, 1e-12);
}

TEST(SceneGeometry, SlotRectangleFollowsBackOffset) {
  ParkingSlot s;
  s.pose = {10.0, 36.4, -std::numbers::pi / 2};
  s.width = 4.0;
  s.depth = 18.0;
  s.back_offset = 3.6;
  double ymin = 1e9, ymax = -1e9, xmin = 1e9, xmax = -1e9;
  for (const auto& c : slot_corners(s)) {
    ymin = std::min(ymin, c.y);
    ymax = std::max(ymax, c.y);
    xmin = std::min(xmin, c.x);
    xmax = std::max(xmax, c.x);
  }
  EXPECT_NEAR(ymax, 40.0, 1e-9);
  EXPECT_NEAR(ymin, 22.0, 1e-9);
  EXPECT_NEAR(xmax - xmin, 4.0, 1e-9);
}

TEST(SceneGeometry, SelfIntersection) {
  EXPECT_FALSE(polygon_self_intersects(square(0, 0, 1)));
  EXPECT_TRUE(polygon_self_intersects({{0, 0}, {1, 1}, {1, 0}, {0, 1}}));  // bow tie
  EXPECT_TRUE(polygon_self_intersects({{0, 0}, {1, 0}, {1, 0}, {0, 1}}));  // repeated vertex
  EXPECT_TRUE(polygon_self_intersects({{0, 0}, {2, 0}, {1, 0}}));          // folds back
  // A vertex touching a non-adjacent edge.
  EXPECT_TRUE(polygon_self_intersects({{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}}));
  // Concave but simple.
  EXPECT_FALSE(polygon_self_intersects({{0, 0}, {4, 0}, {4, 4}, {2, 1}, {0, 4}}));
}

TEST(SceneGeometry, DistanceAndContainment) {
  EXPECT_NEAR(polygon_distance(square(0, 0, 1), square(3, 0, 1)), 2.0, 1e-12);
  EXPECT_NEAR(polygon_distance(square(0, 0, 1), square(2, 2, 1)), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(polygon_distance(square(0, 0, 2), square(1, 1, 2)), 0.0);
  // Wholly inside: no edge crosses, still overlapping.
  EXPECT_EQ(polygon_distance(square(0, 0, 10), square(4, 4, 1)), 0.0);
  EXPECT_EQ(polygon_distance(square(4, 4, 1), square(0, 0, 10)), 0.0);
}

TEST(SceneGeometry, DynamicPoseInterpolatesAndHolds) {
  DynamicObstacle o;
  o.pose = {1, 2, 0};
  EXPECT_EQ(pose_at(o, 5.0).x, 1.0);
  o.prediction = {{0.0, {0, 0, 3.0}}, {2.0, {4, 2, -3.0}}};
  EXPECT_NEAR(pose_at(o, 1.0).x, 2.0, 1e-12);
  EXPECT_NEAR(pose_at(o, 1.0).y, 1.0, 1e-12);
  // Yaw takes the short way through pi.
  EXPECT_NEAR(wrap_angle(pose_at(o, 1.0).yaw), wrap_angle(std::numbers::pi), 1e-9);
  EXPECT_EQ(pose_at(o, -1.0).x, 0.0);
  EXPECT_EQ(pose_at(o, 9.0).x, 4.0);
}

}  // namespace
}  // namespace dockpilot
