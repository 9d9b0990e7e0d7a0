#include "dockpilot/path/ReferencePath.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dockpilot {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(ReferencePath, RejectsTooFewSamplesAndNonIncreasingS) {
  EXPECT_THROW(ReferencePath({PathSample{}}), std::invalid_argument);
  EXPECT_THROW(ReferencePath({PathSample{0, 0, 0, 0, 0}, PathSample{1, 0, 0, 0, 0}}),
               std::invalid_argument);
  EXPECT_THROW(ReferencePath({PathSample{0, 0, 0, 0, 0}, PathSample{1, 0, 0, 0, NAN}}),
               std::invalid_argument);
  EXPECT_NO_THROW(ReferencePath({PathSample{0, 0, 0, 0, 0}, PathSample{1, 0, 0, 0, 1}}));
}

TEST(ReferencePath, StraightProjectionGivesSignedLateralErrorLeftPositive) {
  const ReferencePath p = paths::straight(1.0, 2.0, kPi / 4, 20.0);
  EXPECT_NEAR(p.length(), 20.0, 1e-12);
  const double c = std::cos(kPi / 4), s = std::sin(kPi / 4);
  // 7 m along, 1.5 m to the left (left normal = (-sin, cos)).
  const double x = 1.0 + 7.0 * c - 1.5 * s, y = 2.0 + 7.0 * s + 1.5 * c;
  const PathProjection g = p.project_global(x, y);
  EXPECT_NEAR(g.s, 7.0, 1e-9);
  EXPECT_NEAR(g.lateral_error, 1.5, 1e-9);
  const PathProjection r = p.project(1.0 + 7.0 * c + 0.8 * s, 2.0 + 7.0 * s - 0.8 * c, 6.5, 2.0);
  EXPECT_NEAR(r.s, 7.0, 1e-9);
  EXPECT_NEAR(r.lateral_error, -0.8, 1e-9);
  EXPECT_NEAR(r.foot.heading, kPi / 4, 1e-12);
}

TEST(ReferencePath, ProjectionBeyondTheEndsExtrapolatesAlongTheTangent) {
  const ReferencePath p = paths::straight(0.0, 0.0, 0.0, 10.0);
  const PathProjection end = p.project(13.0, 0.5, 9.9, 1.0);
  EXPECT_NEAR(end.s, 13.0, 1e-9);
  EXPECT_NEAR(end.lateral_error, 0.5, 1e-9);
  const PathProjection start = p.project(-2.0, -0.25, 0.0, 1.0);
  EXPECT_NEAR(start.s, -2.0, 1e-9);
  EXPECT_NEAR(start.lateral_error, -0.25, 1e-9);
}

TEST(ReferencePath, ArcSamplesLieOnTheCircleWithExactHeadingAndCurvature) {
  const double r = 12.0;
  const ReferencePath p = paths::arc(3.0, -1.0, 0.3, r, 30.0, 0.05);
  const double cx = 3.0 - r * std::sin(0.3), cy = -1.0 + r * std::cos(0.3);
  for (const auto& q : p.samples()) {
    EXPECT_NEAR(std::hypot(q.x - cx, q.y - cy), r, 1e-9);
    EXPECT_NEAR(q.curvature, 1.0 / r, 1e-12);
  }
  const PathSample m = p.at(15.0);
  EXPECT_NEAR(m.heading, 0.3 + 15.0 / r, 1e-6);
  // A point 2 m outside the circle (to the right of a CCW arc) at s = 15.
  const double px = cx + (r + 2.0) * std::sin(0.3 + 15.0 / r);
  const double py = cy - (r + 2.0) * std::cos(0.3 + 15.0 / r);
  const PathProjection pr = p.project(px, py, 14.0, 3.0);
  EXPECT_NEAR(pr.s, 15.0, 2e-3);  // chord of a 5 cm polyline: tiny bias
  EXPECT_NEAR(pr.lateral_error, -2.0, 1e-4);
}

TEST(ReferencePath, LookaheadPointIsAtTheRequestedDistanceAndAhead) {
  const ReferencePath p = paths::arc(0.0, 0.0, 0.0, 20.0, 60.0);
  const double x = 1.0, y = 0.7;
  const PathProjection pr = p.project_global(x, y);
  for (const double L : {2.8, 5.0, 10.0}) {
    const PathSample g = p.lookahead_point(x, y, pr.s, L);
    EXPECT_NEAR(std::hypot(g.x - x, g.y - y), L, 1e-9);
    EXPECT_GT(g.s, pr.s);
  }
  // Beyond the end: extended along the last tangent, still at distance L.
  const PathSample e = p.lookahead_point(p.samples().back().x, p.samples().back().y, 59.0, 4.0);
  EXPECT_NEAR(std::hypot(e.x - p.samples().back().x, e.y - p.samples().back().y), 4.0, 1e-9);
  EXPECT_GT(e.s, p.length());
  // A point farther from the path than L aims at the point at from_s.
  const PathSample f = paths::straight(0, 0, 0, 10).lookahead_point(3.0, 5.0, 3.0, 2.0);
  EXPECT_NEAR(f.x, 3.0, 1e-12);
  EXPECT_NEAR(f.y, 0.0, 1e-12);
}

TEST(ReferencePath, FigureEightHasTwoTangentCirclesAndSwitchesCurvature) {
  const double r = 20.0;
  const ReferencePath p = paths::figure_eight(r);
  EXPECT_NEAR(p.length(), 4 * kPi * r, 1e-9);
  const PathSample q1 = p.at(kPi * r);  // top of the upper circle
  // Interpolated between 5 cm samples: chord sag ds^2 / (8 r) ~ 2e-5 m.
  EXPECT_NEAR(q1.x, 0.0, 1e-4);
  EXPECT_NEAR(q1.y, 2 * r, 1e-4);
  EXPECT_NEAR(q1.curvature, 1.0 / r, 1e-12);
  const PathSample q3 = p.at(3 * kPi * r);  // bottom of the lower circle
  EXPECT_NEAR(q3.y, -2 * r, 1e-4);
  EXPECT_NEAR(q3.curvature, -1.0 / r, 1e-12);
  const PathSample mid = p.at(2 * kPi * r);
  EXPECT_NEAR(std::hypot(mid.x, mid.y), 0.0, 1e-9);
  EXPECT_NEAR(mid.heading, 0.0, 1e-9);
}

// The local searches never jump to the other branch that passes through the same point.
TEST(ReferencePath, FigureEightSearchesStayOnTheCurrentBranchAtTheCrossing) {
  const double r = 20.0;
  const ReferencePath p = paths::figure_eight(r);
  const double lap = 2 * kPi * r;
  // Just before the crossing on the upper circle, 0.3 m inside it.
  const double s_before = lap - 1.0;
  const PathSample b = p.at(s_before);
  const double x = b.x - 0.3 * std::sin(b.heading), y = b.y + 0.3 * std::cos(b.heading);
  const PathProjection local = p.project(x, y, s_before - 0.2, 2.0, 1.0);
  EXPECT_NEAR(local.s, s_before, 0.05);
  EXPECT_NEAR(local.lateral_error, 0.3, 1e-3);
  // Followed continuously through the crossing: s grows by the step, never jumps by a lap.
  double hint = 0.5;
  for (double s = 0.5; s < p.length() - 0.5; s += 0.25) {
    const PathSample q = p.at(s);
    const double px = q.x - 0.4 * std::sin(q.heading), py = q.y + 0.4 * std::cos(q.heading);
    const PathProjection pr = p.project(px, py, hint, 2.0, 1.0);
    ASSERT_NEAR(pr.s, s, 0.05) << "at s = " << s;
    ASSERT_NEAR(pr.lateral_error, 0.4, 5e-3);
    const PathSample g = p.lookahead_point(px, py, pr.s, 6.0);
    ASSERT_GT(g.s, pr.s);
    ASSERT_LT(g.s, pr.s + 6.5) << "look-ahead jumped at s = " << s;
    hint = pr.s;
  }
}

// A real crossing at an angle (lemniscate of Gerono): near the crossing the look-ahead continues
// along the current branch instead of taking the crossing branch.
TEST(ReferencePath, LemniscateCrossingLookaheadFollowsTheCurrentBranch) {
  std::vector<PathSample> v;
  const double a = 30.0;
  const int n = 20000;
  double s = 0.0, px = 0.0, py = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = 2 * kPi * i / n;
    const double x = a * std::sin(t), y = a * std::sin(t) * std::cos(t);
    if (i > 0) s += std::hypot(x - px, y - py);
    const double dx = a * std::cos(t), dy = a * std::cos(2 * t);
    v.push_back({x, y, std::atan2(dy, dx), 0.0, s});
    px = x;
    py = y;
  }
  const ReferencePath p(std::move(v));
  // Arc length of the crossing in the middle of the lap (t = pi): branch heading there is
  // atan2(-a, a) = -pi/4 while the other branch crosses at +pi/4.
  const PathProjection cross = p.project(0.0, 0.0, p.length() / 2, 1.0, 1.0);
  ASSERT_NEAR(cross.s, p.length() / 2, 0.05);
  const double s0 = cross.s - 0.5;
  const PathSample q = p.at(s0);
  const PathProjection pr = p.project(q.x, q.y, s0, 1.0, 1.0);
  const PathSample g = p.lookahead_point(q.x, q.y, pr.s, 3.0);
  EXPECT_NEAR(g.s, s0 + 3.0, 0.1);
  EXPECT_NEAR(std::remainder(g.heading - q.heading, 2 * kPi), 0.0, 0.2);
  // The global projection of a point on the crossing picks a branch; the local one keeps ours.
  const PathProjection local = p.project(0.01, 0.0, cross.s - 0.3, 1.0, 1.0);
  EXPECT_NEAR(local.s, cross.s, 0.1);
}

TEST(ReferencePath, SShapeIsContinuousAndReversesCurvature) {
  const ReferencePath p = paths::s_shape(10.0, 25.0, 20.0, 15.0);
  EXPECT_NEAR(p.length(), 65.0, 1e-9);
  EXPECT_NEAR(p.at(5.0).curvature, 0.0, 1e-12);
  EXPECT_NEAR(p.at(20.0).curvature, 1.0 / 25.0, 1e-12);
  EXPECT_NEAR(p.at(40.0).curvature, -1.0 / 25.0, 1e-12);
  EXPECT_NEAR(p.samples().back().heading, 0.0, 1e-9);
  for (std::size_t i = 1; i < p.samples().size(); ++i) {
    const auto& a = p.samples()[i - 1];
    const auto& b = p.samples()[i];
    ASSERT_NEAR(std::hypot(b.x - a.x, b.y - a.y), b.s - a.s, 1e-6);
  }
}

TEST(ReferencePath, ExtensionContinuesTheFinalCircle) {
  const double r = 15.0;
  const ReferencePath base = paths::arc(0.0, 0.0, 0.0, r, 20.0);
  const ReferencePath ext = base.with_extension(10.0);
  EXPECT_NEAR(ext.length(), 30.0, 1e-9);
  const ReferencePath full = paths::arc(0.0, 0.0, 0.0, r, 30.0);
  for (const double s : {22.0, 25.5, 30.0}) {
    const PathSample a = ext.at(s), b = full.at(s);
    EXPECT_NEAR(a.x, b.x, 1e-4);
    EXPECT_NEAR(a.y, b.y, 1e-4);
    EXPECT_NEAR(a.curvature, 1.0 / r, 1e-12);
  }
  const ReferencePath line = paths::straight(0, 0, 0.5, 5.0).with_extension(5.0);
  EXPECT_NEAR(line.at(10.0).x, 10.0 * std::cos(0.5), 1e-9);
}

TEST(ReferencePath, FigureEightLapsRepeatTheCircuit) {
  const double r = 10.0;
  const ReferencePath two = paths::figure_eight(r, 0.05, 2.0);
  EXPECT_NEAR(two.length(), 8 * kPi * r, 1e-6);
  const PathSample a = two.at(kPi * r), b = two.at(5 * kPi * r);
  EXPECT_NEAR(a.x, b.x, 1e-4);
  EXPECT_NEAR(a.y, b.y, 1e-4);
  EXPECT_NEAR(b.curvature, 1.0 / r, 1e-12);
  EXPECT_NEAR(two.at(7 * kPi * r).curvature, -1.0 / r, 1e-12);
}

}  // namespace
}  // namespace dockpilot
