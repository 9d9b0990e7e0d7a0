#include "dockpilot/control/PathFollowingMetrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dockpilot/control/HitchLinearization.hpp"
#include "dockpilot/model/KinematicModel.hpp"

namespace dockpilot {
namespace {

TEST(PathFollowingMetrics, DefinitionsOnASyntheticErrorSignal) {
  // e(t): 1 m decaying to an overshoot of -0.3 m at t = 3 s, back inside 0.1 m at t = 6 s.
  MetricsRecorder rec;
  const double dt = 0.01;
  double expected_iae = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double t = k * dt;
    double e;
    if (t < 2.0)
      e = 1.0 - 0.5 * t;  // 1 -> 0 at t = 2
    else if (t < 3.0)
      e = -0.3 * (t - 2.0);  // 0 -> -0.3
    else if (t < 6.0)
      e = -0.3 + 0.1 * (t - 3.0);  // -0.3 -> 0
    else
      e = 0.05 * std::sin(t);
    expected_iae += std::abs(e) * dt;
    rec.add(t, dt, e, 0.1, 0.2, 0.3);
  }
  const PathFollowingMetrics m = rec.finish(0.01, -0.02);
  EXPECT_NEAR(m.duration, 10.0, 1e-9);
  EXPECT_NEAR(m.iae_lat, expected_iae, 1e-9);
  EXPECT_NEAR(m.mae_lat, expected_iae / 10.0, 1e-9);
  EXPECT_TRUE(m.converged);
  // Last |e| >= 0.1 is at t just below 5 s (e = -0.3 + 0.1 (t - 3) crosses -0.1 at t = 5).
  EXPECT_NEAR(m.t_converge, 5.0, 0.011);
  EXPECT_NEAR(m.mo_lat, 0.3, 1e-3);  // after the first crossing at t = 2 s
  EXPECT_NEAR(m.mo_lat_after_rise, 0.3, 1e-3);
  EXPECT_NEAR(m.ess_lat, 0.05, 1e-3);  // over t in [8, 10]: 0.05 |sin t| peaks at 0.05
  EXPECT_NEAR(m.ef_lat, std::abs(0.05 * std::sin(9.99)), 1e-12);
  EXPECT_DOUBLE_EQ(m.ef_delta, 0.02);
  EXPECT_DOUBLE_EQ(m.max_abs_steering_rate, 0.3);
}

TEST(PathFollowingMetrics, OnPathStartTakesTheLargestErrorAndNotConvergedWhenEndingOutside) {
  MetricsRecorder rec;
  for (int k = 0; k < 100; ++k) rec.add(k * 0.1, 0.1, 0.02 * k, 0.0, 0.0, 0.0);
  const PathFollowingMetrics m = rec.finish(0.0, 0.0);
  EXPECT_NEAR(m.mo_lat, 0.02 * 99, 1e-12);     // starts on the path (|e0| <= 0.05)
  EXPECT_DOUBLE_EQ(m.mo_lat_after_rise, 0.0);  // never crosses back
  EXPECT_FALSE(m.converged);
  EXPECT_LT(m.t_converge, 0.0);
}

TEST(PathFollowingMetrics, StateFromPathErrorPlacesTheGuidancePoint) {
  const VehicleParams p;
  const ReferencePath path = paths::arc(0.0, 0.0, 0.0, 20.0, 50.0);
  for (const Direction dir : {Direction::Forward, Direction::Reverse}) {
    const TruckAxleState s = state_from_path_error(path, 10.0, dir, p, 0.1, -0.2, 0.7);
    const PathSample q = path.at(10.0);
    const double body = dir == Direction::Forward ? q.heading : q.heading - std::numbers::pi;
    EXPECT_NEAR(wrap_angle(s.beta - body), 0.1, 1e-12);
    EXPECT_NEAR(wrap_angle(s.delta - body), -0.2, 1e-12);
    double gx = s.x, gy = s.y;
    if (dir == Direction::Reverse) {
      const TrailerAxleState t = to_trailer_axle(s, p);
      gx = t.x;
      gy = t.y;
    }
    const PathProjection pr = path.project(gx, gy, 10.0, 2.0);
    EXPECT_NEAR(pr.s, 10.0, 1e-3);
    EXPECT_NEAR(pr.lateral_error, 0.7, 1e-4);
  }
}

// Relative to the reference attitude, equal heading errors leave the hitch at the equilibrium of
// the path curvature (forward: truck curvature at the truck axle; reverse: trailer curvature).
TEST(PathFollowingMetrics, StateFromAttitudeErrorStartsAtTheEquilibriumHitch) {
  const VehicleParams p;
  const ReferencePath path = paths::arc(0.0, 0.0, 0.0, 20.0, 50.0);
  const KinematicModel model(p);
  const HitchLinearization lin(p);
  for (const Direction dir : {Direction::Forward, Direction::Reverse}) {
    const TruckAxleState s = state_from_attitude_error(path, 10.0, dir, p, 0.1, 0.1, -0.7);
    const double gamma = wrap_angle(s.beta - s.delta);
    const PathSample q = path.at(10.0);
    if (dir == Direction::Forward) {
      EXPECT_NEAR(gamma, model.equilibrium_hitch(q.curvature), 1e-12);
      EXPECT_NEAR(wrap_angle(s.beta - q.heading), 0.1, 1e-12);
    } else {
      // Backing a left-turning path: the body-frame trailer curvature is negative.
      EXPECT_NEAR(gamma, lin.hitch_for_trailer_curvature(-q.curvature), 1e-12);
      EXPECT_LT(gamma, -0.3);
      EXPECT_NEAR(wrap_angle(to_trailer_axle(s, p).delta - (q.heading - std::numbers::pi)), 0.1,
                  1e-12);
    }
    const Point2 g = dir == Direction::Forward
                         ? Point2{s.x, s.y}
                         : Point2{to_trailer_axle(s, p).x, to_trailer_axle(s, p).y};
    EXPECT_NEAR(path.project(g.x, g.y, 10.0, 2.0).lateral_error, -0.7, 1e-4);
  }
  // Unequal errors change the hitch by their difference.
  const TruckAxleState a =
      state_from_attitude_error(path, 10.0, Direction::Reverse, p, 0.1, 0.3, 0.0);
  EXPECT_NEAR(wrap_angle(a.beta - a.delta),
              lin.hitch_for_trailer_curvature(-path.at(10.0).curvature) - 0.2, 1e-12);
}

}  // namespace
}  // namespace dockpilot
