#include "dockpilot/planning/DubinsPath.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/planning/PortableRandom.hpp"

namespace dockpilot {
namespace {

Pose2 follow(const Pose2& from, const DubinsPath& d) {
  Pose2 p = from;
  for (const CurvaturePiece& c : d.pieces) {
    const double dh = c.curvature * c.length;
    const double half = 0.5 * dh;
    const double sinc = std::abs(half) < 1e-12 ? 1.0 : std::sin(half) / half;
    p.x += c.length * sinc * std::cos(p.yaw + half);
    p.y += c.length * sinc * std::sin(p.yaw + half);
    p.yaw += dh;
  }
  return p;
}

TEST(DubinsPath, EndsAtTheTargetPose) {
  PortableRandom rng(11);
  for (int i = 0; i < 500; ++i) {
    const Pose2 a{rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-3.1, 3.1)};
    const Pose2 b{rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-3.1, 3.1)};
    const double r = rng.uniform(2.0, 15.0);
    const auto d = DubinsPath::shortest(a, b, r);
    ASSERT_TRUE(d.has_value());
    const Pose2 e = follow(a, *d);
    EXPECT_NEAR(e.x, b.x, 1e-6);
    EXPECT_NEAR(e.y, b.y, 1e-6);
    EXPECT_NEAR(wrap_angle(e.yaw - b.yaw), 0.0, 1e-6);
    EXPECT_GE(d->length(), std::hypot(b.x - a.x, b.y - a.y) - 1e-9);
    for (const CurvaturePiece& c : d->pieces) EXPECT_LE(std::abs(c.curvature), 1.0 / r + 1e-12);
  }
}

TEST(DubinsPath, KnownLengths) {
  // Straight ahead: the distance. U-turn to the parallel lane 2r to the left: half a circle.
  EXPECT_NEAR(DubinsPath::shortest({0, 0, 0}, {10, 0, 0}, 3.0)->length(), 10.0, 1e-9);
  EXPECT_NEAR(DubinsPath::shortest({0, 0, 0}, {0, 6, std::numbers::pi}, 3.0)->length(),
              3.0 * std::numbers::pi, 1e-9);
  EXPECT_FALSE(DubinsPath::shortest({0, 0, 0}, {1, 0, 0}, 0.0).has_value());
}

}  // namespace
}  // namespace dockpilot
