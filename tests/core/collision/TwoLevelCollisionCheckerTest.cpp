#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dockpilot/collision/ExactCollisionReference.hpp"

namespace dockpilot {
namespace {

// Default vehicle (VehicleParams): truck 6 m x 2.55 m, rear overhang 1 m; trailer 13.6 m x 2.55 m,
// rear overhang 3.1 m; H = 0.6 m, L1 = 9 m. Aligned along +x with the truck axle at (x, y):
// truck from x - 1 to x + 5, trailer axle at x + 0.6 - 9 = x - 8.4, trailer from x - 11.5 to
// x + 2.1; both bodies from y - 1.275 to y + 1.275.
constexpr double kHalfWidth = 1.275;
constexpr double kFront = 5.0;   // truck front bumper ahead of the truck axle
constexpr double kRear = -11.5;  // trailer rear bumper relative to the truck axle

Scenario open_site(double w = 100.0, double h = 60.0) {
  Scenario sc;
  sc.workspace = {0.0, 0.0, w, h};
  return sc;
}

/// Adds an all-free grid over the workspace at resolution res [m] and returns it.
OccupancyGrid& add_grid(Scenario& sc, double res) {
  OccupancyGrid g;
  g.resolution = res;
  g.origin_x = sc.workspace.x_min;
  g.origin_y = sc.workspace.y_min;
  g.width = static_cast<int>(std::lround((sc.workspace.x_max - sc.workspace.x_min) / res));
  g.height = static_cast<int>(std::lround((sc.workspace.y_max - sc.workspace.y_min) / res));
  g.cells.assign(static_cast<std::size_t>(g.width) * g.height, 0);
  sc.grid = g;
  return *sc.grid;
}

void occupy(OccupancyGrid& g, int col, int row) {
  g.cells[static_cast<std::size_t>(row) * g.width + col] = 100;
}

OrientedBox box(double x, double y, double yaw, double length, double width) {
  OrientedBox b;
  b.center = {x, y, yaw};
  b.length = length;
  b.width = width;
  return b;
}

StaticObstacle obstacle(ObstacleType type, Shape shape) {
  StaticObstacle o;
  o.id = "o";
  o.type = type;
  o.shape = std::move(shape);
  return o;
}

const TruckAxleState kAligned{0.0, 0.0, 50.0, 30.0};

TEST(TwoLevelCollisionChecker, EmptySiteIsFreeAndBoundsAreExact) {
  const Scenario sc = open_site();
  const TwoLevelCollisionChecker c(sc);
  EXPECT_TRUE(c.is_valid(kAligned));
  // Front bumper exactly on x_max: touching the bound from inside is allowed.
  EXPECT_TRUE(c.is_valid({0.0, 0.0, 100.0 - kFront, 30.0}));
  EXPECT_FALSE(c.is_valid({0.0, 0.0, 100.0 - kFront + 1e-3, 30.0}));
  // Trailer rear bumper on x_min.
  EXPECT_TRUE(c.is_valid({0.0, 0.0, -kRear + 1e-9, 30.0}));  // rounding of 11.5 + 0.6 - 9 - 3.1
  EXPECT_FALSE(c.is_valid({0.0, 0.0, -kRear - 1e-3, 30.0}));
  // Side on y_min.
  EXPECT_TRUE(c.is_valid({0.0, 0.0, 50.0, kHalfWidth}));
  EXPECT_FALSE(c.is_valid({0.0, 0.0, 50.0, kHalfWidth - 1e-3}));
  // Rotated by 90 deg: the trailer now hangs down (-y) from the truck axle by 11.5 m.
  EXPECT_TRUE(c.is_valid({std::numbers::pi / 2, std::numbers::pi / 2, 50.0, 11.5 + 1e-6}));
  EXPECT_FALSE(c.is_valid({std::numbers::pi / 2, std::numbers::pi / 2, 50.0, 11.5 - 1e-3}));
}

TEST(TwoLevelCollisionChecker, NonFiniteStateIsInvalidNotFree) {
  const TwoLevelCollisionChecker c(open_site());
  const double nan = std::nan("");
  EXPECT_FALSE(c.is_valid({nan, 0.0, 50.0, 30.0}));
  EXPECT_FALSE(c.is_valid({0.0, 0.0, INFINITY, 30.0}));
  EXPECT_FALSE(c.is_valid_at(kAligned, nan));
  EXPECT_THROW(c.is_motion_valid(kAligned, 0.0, {0.0, 0.0, nan, 30.0}, 1.0), std::invalid_argument);
  EXPECT_THROW(c.is_motion_valid(kAligned, 1.0, kAligned, 0.0), std::invalid_argument);
}

TEST(TwoLevelCollisionChecker, InvalidSceneThrowsNamingTheField) {
  auto message = [](const Scenario& sc) {
    try {
      TwoLevelCollisionChecker c(sc);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Scenario sc = open_site();
  sc.workspace.x_max = 0.0;
  EXPECT_EQ(message(sc).rfind("/workspace/x_max", 0), 0u) << message(sc);
  sc = open_site();
  add_grid(sc, 0.1).cells.pop_back();
  EXPECT_EQ(message(sc).rfind("/grid/cells", 0), 0u) << message(sc);
  sc = open_site();
  sc.obstacles.push_back(obstacle(ObstacleType::Car, box(10, 10, 0, 0.0, 1.0)));
  EXPECT_EQ(message(sc).rfind("/obstacles/0/shape/length", 0), 0u) << message(sc);
  sc = open_site();
  // A bow tie crosses itself.
  sc.obstacles.push_back(obstacle(ObstacleType::Car, Polygon{{{0, 0}, {2, 2}, {2, 0}, {0, 2}}}));
  EXPECT_EQ(message(sc).rfind("/obstacles/0/shape/vertices", 0), 0u) << message(sc);
  sc = open_site();
  DynamicObstacle d;
  d.shape = box(0, 0, 0, 1, 1);
  d.prediction = {{0.0, {1, 1, 0}}, {0.0, {2, 2, 0}}};
  sc.dynamic_obstacles.push_back(d);
  EXPECT_EQ(message(sc).rfind("/dynamic_obstacles/0/prediction/1/t", 0), 0u) << message(sc);
  sc = open_site();
  sc.safety.car = -1.0;
  EXPECT_EQ(message(sc).rfind("/safety/car", 0), 0u) << message(sc);
}

TEST(TwoLevelCollisionChecker, GridCellTouchingOrInsideIsCaughtCellBeyondTheCoverIsFree) {
  // Resolution 0.125 m: cell edges are exact binary fractions, so "touching" is exact too.
  Scenario sc = open_site();
  OccupancyGrid& g = add_grid(sc, 0.125);
  // Truck front bumper at x = 55.0, the left edge of column 440; row 240 spans y in
  // [30.0, 30.125), on the body's centre line.
  occupy(g, 440, 240);
  const TwoLevelCollisionChecker c(sc);
  const ExactCollisionReference ref(sc);
  EXPECT_TRUE(ref.grid_collides(kAligned));  // touching counts
  EXPECT_TRUE(c.level1_collides(kAligned));
  EXPECT_FALSE(c.is_valid(kAligned));
  // 1 mm back: a 1 mm gap, exactly free.
  EXPECT_FALSE(ref.grid_collides({0.0, 0.0, 49.999, 30.0}));
  // 1 mm forward: the cell overlaps the bumper by 1 mm.
  const TruckAxleState fwd{0.0, 0.0, 50.001, 30.0};
  EXPECT_TRUE(ref.grid_collides(fwd));
  EXPECT_TRUE(c.level1_collides(fwd));
  // 5 cm back the cover is clear of the cell too: an aligned body is covered by its segment
  // boxes exactly, so the only slack ahead is the outward rounding.
  EXPECT_FALSE(c.level1_collides({0.0, 0.0, 49.95, 30.0}));
  // Turned by 45 deg about a point 2 m behind the cell, the truck front corner region is where
  // the circle cover overshoots most; the cover must still catch a real overlap there.
  const TruckAxleState diag{std::numbers::pi / 4, std::numbers::pi / 4, 55.0 - 5.0 / std::sqrt(2.0),
                            30.06 - 5.0 / std::sqrt(2.0)};
  EXPECT_TRUE(ref.grid_collides(diag));
  EXPECT_TRUE(c.level1_collides(diag));

  // A single occupied cell wholly inside the trailer (no edge crossing).
  Scenario sc2 = open_site();
  occupy(add_grid(sc2, 0.1), 450, 300);  // x in [45.0, 45.1): 5 m behind the truck axle
  const TwoLevelCollisionChecker c2(sc2);
  EXPECT_TRUE(ExactCollisionReference(sc2).grid_collides(kAligned));
  EXPECT_FALSE(c2.is_valid(kAligned));
}

TEST(TwoLevelCollisionChecker, GridOutsideItsExtentIsFreeAndCoarseGridsRoundOutward) {
  Scenario sc = open_site();
  OccupancyGrid g;
  g.resolution = 0.7;  // not a divisor of anything: rounding must still be outward
  g.origin_x = 20.0 + 0.33;
  g.origin_y = 10.0 + 0.21;
  g.width = 10;
  g.height = 10;
  g.cells.assign(100, 0);
  g.cells[5 * 10 + 5] = 1;  // x in [23.83, 24.53], y in [13.71, 14.41]
  sc.grid = g;
  const TwoLevelCollisionChecker c(sc);
  const ExactCollisionReference ref(sc);
  // Left side of the truck (y + 1.275) on y = 13.71 exactly, truck across the cell in x.
  const TruckAxleState touch{0.0, 0.0, 23.0, 13.71 - kHalfWidth};
  EXPECT_TRUE(ref.grid_collides(touch));
  EXPECT_TRUE(c.level1_collides(touch));
  const TruckAxleState clear{0.0, 0.0, 23.0, 13.71 - kHalfWidth - 0.01};
  EXPECT_FALSE(ref.grid_collides(clear));
  EXPECT_FALSE(c.level1_collides(clear));
}

TEST(TwoLevelCollisionChecker, SafetyZoneGrowsWithVulnerabilityAndIsExactAtCorners) {
  for (const auto& [type, margin] : {std::pair{ObstacleType::Pedestrian, 1.5},
                                     {ObstacleType::Bicycle, 1.2},
                                     {ObstacleType::Car, 0.8},
                                     {ObstacleType::Truck, 0.5},
                                     {ObstacleType::Generic, 0.3}}) {
    // A 0.4 m square beside the truck's left side at gap g.
    for (const double gap : {margin - 0.01, margin + 0.01}) {
      Scenario sc = open_site();
      sc.obstacles.push_back(obstacle(type, box(52.0, 30.0 + kHalfWidth + gap + 0.2, 0, 0.4, 0.4)));
      const TwoLevelCollisionChecker c(sc);
      EXPECT_EQ(c.is_valid(kAligned), gap > margin) << "margin " << margin << " gap " << gap;
      EXPECT_FALSE(c.level1_collides(kAligned));
    }
  }
  // Diagonally off the truck's front-left corner (55, 31.275): the grown zone is round there,
  // so a point 0.5 m away along the diagonal is outside a 0.6 m bounding-box margin test's
  // reach only if the test is exact. Pedestrian-sized box with a 1.5 m margin:
  const double d = 1.5;
  for (const double extra : {-0.01, 0.01}) {
    const double k = (d + extra) / std::sqrt(2.0);
    Scenario sc = open_site();
    // Box corner nearest the truck at (55 + k, 31.275 + k).
    sc.obstacles.push_back(
        obstacle(ObstacleType::Pedestrian, box(55.0 + k + 0.25, 31.275 + k + 0.25, 0, 0.5, 0.5)));
    const TwoLevelCollisionChecker c(sc);
    EXPECT_EQ(c.is_valid(kAligned), extra > 0) << extra;
  }
}

TEST(TwoLevelCollisionChecker, ContainmentEitherWayIsACollision) {
  // Small box wholly inside the trailer, zero margin: no edges cross.
  Scenario sc = open_site();
  sc.safety.generic = 0.0;
  sc.obstacles.push_back(obstacle(ObstacleType::Generic, box(45.0, 30.0, 0.3, 0.2, 0.2)));
  EXPECT_FALSE(TwoLevelCollisionChecker(sc).is_valid(kAligned));
  // The vehicle wholly inside a large non-convex (L-shaped) obstacle.
  Scenario sc2 = open_site();
  sc2.safety.generic = 0.0;
  sc2.obstacles.push_back(
      obstacle(ObstacleType::Generic,
               Polygon{{{20, 20}, {80, 20}, {80, 40}, {60, 40}, {60, 55}, {20, 55}}}));
  EXPECT_FALSE(TwoLevelCollisionChecker(sc2).is_valid(kAligned));
  EXPECT_FALSE(TwoLevelCollisionChecker(sc2).level1_collides(kAligned));
}

TEST(TwoLevelCollisionChecker, VehicleInTheNotchOfAUShapeIsFree) {
  // U open to the left; the inner notch is 4 m high around y = 30, walls 1 m thick. The convex
  // hull and the bounding box of the U contain the truck; the exact test must not.
  Scenario sc = open_site();
  sc.safety.generic = 0.3;
  sc.obstacles.push_back(obstacle(
      ObstacleType::Generic,
      Polygon{{{30, 27}, {60, 27}, {60, 33}, {30, 33}, {30, 32}, {59, 32}, {59, 28}, {30, 28}}}));
  const TwoLevelCollisionChecker c(sc);
  // Body spans y in [28.725, 31.275]: 0.725 m from the inner walls, 3.725 m... from the back
  // wall at x = 59 the truck front (55) is 4 m away.
  EXPECT_TRUE(c.is_valid(kAligned));
  // Pushed sideways to 0.2 m from the inner wall: inside the 0.3 m zone.
  EXPECT_FALSE(c.is_valid({0.0, 0.0, 50.0, 30.525}));
  // Pushed forward to 0.25 m of the back wall.
  EXPECT_FALSE(c.is_valid({0.0, 0.0, 53.75, 30.0}));
}

TEST(TwoLevelCollisionChecker, FastStepCannotJumpAThinWall) {
  // A one-cell (0.1 m) wall across the whole site at x = 70.
  Scenario sc = open_site();
  OccupancyGrid& g = add_grid(sc, 0.1);
  for (int r = 0; r < g.height; ++r) occupy(g, 700, r);
  const TwoLevelCollisionChecker c(sc);
  const TruckAxleState before{0.0, 0.0, 64.9, 30.0};  // front at 69.9
  const TruckAxleState after{0.0, 0.0, 82.0, 30.0};   // trailer rear at 70.5
  ASSERT_TRUE(c.is_valid(before));
  ASSERT_TRUE(c.is_valid(after));
  EXPECT_FALSE(c.is_motion_valid(before, 0.0, after, 1.0));
  // Same with a 2 cm thin polygon and no grid.
  Scenario sc2 = open_site();
  sc2.safety.generic = 0.0;
  sc2.obstacles.push_back(obstacle(ObstacleType::Generic, box(70.0, 30.0, 0.0, 0.02, 50.0)));
  const TwoLevelCollisionChecker c2(sc2);
  ASSERT_TRUE(c2.is_valid(before));
  ASSERT_TRUE(c2.is_valid(after));
  EXPECT_FALSE(c2.is_motion_valid(before, 0.0, after, 1.0));
  // A motion that stays clear is valid, and is cut into steps <= motion_resolution.
  const TruckAxleState near{0.0, 0.0, 60.0, 30.0};
  EXPECT_TRUE(c2.is_motion_valid({0.0, 0.0, 40.0, 30.0}, 0.0, near, 1.0));
  EXPECT_EQ(c2.motion_steps({0.0, 0.0, 40.0, 30.0}, 0.0, near, 1.0), 400);
}

TEST(TwoLevelCollisionChecker, TurningInPlaceSweepsTheTrailerThroughAPost) {
  // Rotating the whole rig by 0.5 rad about the truck axle: the trailer's rear corner travels
  // about 5.8 m on an arc. A thin post (5 cm) lies on that arc, away from both end poses.
  Scenario sc = open_site();
  sc.safety.generic = 0.0;
  const TruckAxleState a{0.0, 0.0, 50.0, 30.0};
  const TruckAxleState b{0.5, 0.5, 50.0, 30.0};
  // Trailer rear centre at distance 11.5 m from the truck axle; at angle 0.25 rad the arc
  // passes (50 - 11.5 cos 0.25, 30 - 11.5 sin 0.25).
  const double px = 50.0 - 11.5 * std::cos(0.25), py = 30.0 - 11.5 * std::sin(0.25);
  sc.obstacles.push_back(obstacle(ObstacleType::Generic, box(px, py, 0.0, 0.05, 0.05)));
  const TwoLevelCollisionChecker c(sc);
  ASSERT_TRUE(c.is_valid(a));
  ASSERT_TRUE(c.is_valid(b));
  EXPECT_FALSE(c.is_motion_valid(a, 0.0, b, 1.0));
}

TEST(TwoLevelCollisionChecker, MovingObjectIsCheckedAtItsPredictedPose) {
  // A pedestrian (0.5 m box) walks from (50, 50) at t = 0 down to (52, 30) at t = 10 s, onto
  // the truck. Margin 1.5 m.
  Scenario sc = open_site();
  DynamicObstacle p;
  p.id = "ped";
  p.type = ObstacleType::Pedestrian;
  p.shape = box(0, 0, 0, 0.5, 0.5);
  p.prediction = {{0.0, {52.0, 50.0, 0.0}}, {10.0, {52.0, 30.0, 0.0}}};
  sc.dynamic_obstacles.push_back(p);
  const TwoLevelCollisionChecker c(sc);
  EXPECT_TRUE(c.is_valid(kAligned));  // moving objects are not part of is_valid
  EXPECT_TRUE(c.is_valid_at(kAligned, 0.0));
  EXPECT_FALSE(c.is_valid_at(kAligned, 10.0));
  EXPECT_FALSE(c.is_valid_at(kAligned, 100.0));  // held at the last sample
  EXPECT_TRUE(c.is_valid_at(kAligned, -5.0));    // held at the first sample
  // Pedestrian edge reaches 1.5 m of the truck side (y = 31.275) when its centre is at
  // y = 31.275 + 1.5 + 0.25 = 33.025, i.e. t = 10 (50 - 33.025) / 20 = 8.4875 s.
  EXPECT_TRUE(c.is_valid_at(kAligned, 8.48));
  EXPECT_FALSE(c.is_valid_at(kAligned, 8.495));

  // The same object without a prediction stays at its pose with margin 1.5 + 1.0 m.
  Scenario sc2 = open_site();
  p.prediction.clear();
  p.pose = {52.0, 31.275 + 0.25 + 2.4, 0.0};  // 2.4 m from the side: inside 2.5 m
  sc2.dynamic_obstacles.push_back(p);
  const TwoLevelCollisionChecker c2(sc2);
  EXPECT_FALSE(c2.is_valid_at(kAligned, 0.0));
  EXPECT_FALSE(c2.is_valid_at(kAligned, 50.0));
  sc2.dynamic_obstacles[0].pose.y += 0.2;  // 2.6 m away
  EXPECT_TRUE(TwoLevelCollisionChecker(sc2).is_valid_at(kAligned, 0.0));
}

TEST(TwoLevelCollisionChecker, MotionMeetsMovingObjectOnlyAtTheRightTime) {
  // The truck drives from x = 20 to x = 70 in 10 s along y = 30. A car crosses the lane at
  // x = 60 (well ahead of the truck front at x = 25 + 5 t... front at x = 25 + 5 t).
  auto scene_with_car_at = [](double t_cross) {
    Scenario sc = open_site();
    DynamicObstacle car;
    car.id = "car";
    car.type = ObstacleType::Car;
    car.shape = box(0, 0, 0, 4.5, 1.8);
    car.prediction = {{t_cross - 2.0, {60.0, 10.0, std::numbers::pi / 2}},
                      {t_cross, {60.0, 30.0, std::numbers::pi / 2}},
                      {t_cross + 2.0, {60.0, 50.0, std::numbers::pi / 2}}};
    sc.dynamic_obstacles.push_back(car);
    return sc;
  };
  const TruckAxleState a{0.0, 0.0, 20.0, 30.0};
  const TruckAxleState b{0.0, 0.0, 70.0, 30.0};
  // Front reaches x = 60 at t = 7 s; the rig occupies x = 60 for t in [7, 10].
  EXPECT_FALSE(TwoLevelCollisionChecker(scene_with_car_at(8.0)).is_motion_valid(a, 0.0, b, 10.0));
  // The car crosses at t = 2 s, long before the truck arrives, and is gone (y = 50 held).
  EXPECT_TRUE(TwoLevelCollisionChecker(scene_with_car_at(2.0)).is_motion_valid(a, 0.0, b, 10.0));
}

}  // namespace
}  // namespace dockpilot
