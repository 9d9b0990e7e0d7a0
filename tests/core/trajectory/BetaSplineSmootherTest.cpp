#include "dockpilot/trajectory/BetaSplineSmoother.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../plan/PlanTestUtil.hpp"
#include "dockpilot/model/KinematicModel.hpp"
#include "dockpilot/trajectory/SpeedProfile.hpp"

namespace dockpilot {
namespace {

Plan two_maneuver_plan(const VehicleParams& vp) {
  Plan plan;
  plan.vehicle = vp;
  // Reverse into a slot at the origin heading +y, then the forward approach that ends where the
  // reverse maneuver starts (as IAM builds it: backwards from the slot).
  const Maneuver rev =
      testing::reverse_into({M_PI / 2, M_PI / 2, 0, 0}, {{-0.0824, 19}, {-0.003, 15}}, vp);
  // Forward approach: drive the pieces backwards in time from the reverse start.
  {
    const TruckAxleState p2 = rev.samples.front().truck_state();
    KinematicModel km(vp);
    std::vector<testing::Piece> pieces = {{0.02, 8}, {0.08, 18}, {-0.03, 10}};
    TruckAxleState s = p2;
    for (auto it = pieces.rbegin(); it != pieces.rend(); ++it)
      for (int i = 0; i < 100; ++i)
        s = km.step(s, -1.0, std::atan(it->curvature * vp.L2), it->length / 100, 4);
    // The truck path does not depend on the hitch; start straight (gamma = 0) and let the
    // forward drive settle the hitch (this leaves a hitch mismatch at the junction, as an
    // inexact plan would).
    s.delta = s.beta;
    plan.maneuvers.push_back(testing::drive(s, Direction::Forward, pieces, vp));
  }
  plan.maneuvers.push_back(rev);
  return plan;
}

// Checks the four properties the issue asks for on one plan (input raw, output smoothed).
void expect_g2_properties(const Plan& raw, const Plan& sm) {
  const VehicleParams& vp = sm.vehicle;
  ASSERT_EQ(raw.maneuvers.size(), sm.maneuvers.size());
  for (std::size_t k = 0; k < raw.maneuvers.size(); ++k) {
    const auto& a = raw.maneuvers[k].samples;
    const auto& b = sm.maneuvers[k].samples;
    // 1. start and end poses kept (truck axle position + heading; the trailer heading is kept at
    //    the anchored end: start of forward, end of reverse maneuvers).
    for (auto [pa, pb] : {std::pair{a.front(), b.front()}, std::pair{a.back(), b.back()}}) {
      EXPECT_NEAR(pa.x_truck, pb.x_truck, 1e-9);
      EXPECT_NEAR(pa.y_truck, pb.y_truck, 1e-9);
      EXPECT_NEAR(std::remainder(pa.beta - pb.beta, 2 * M_PI), 0.0, 1e-9);
      EXPECT_NEAR(pa.curvature, pb.curvature, 1e-9);
    }
    if (raw.maneuvers[k].direction == Direction::Forward)
      EXPECT_NEAR(a.front().delta, b.front().delta, 1e-12);
    else
      EXPECT_NEAR(a.back().delta, b.back().delta, 1e-12);
    // 2. curvature continuous: consecutive samples ~0.1 m apart differ by far less than the
    //    jumps of the input (up to 0.11 1/m here).
    double max_jump = 0.0, raw_jump = 0.0;
    for (std::size_t i = 1; i < b.size(); ++i) {
      max_jump = std::max(max_jump, std::abs(b[i].curvature - b[i - 1].curvature));
      EXPECT_LE(b[i].s - b[i - 1].s, 0.2);
    }
    for (std::size_t i = 1; i < a.size(); ++i)
      raw_jump = std::max(raw_jump, std::abs(a[i].curvature - a[i - 1].curvature));
    // Between samples 0.1 m apart the curvature moves by a small fraction of the input's jumps.
    EXPECT_LT(max_jump, 0.1 * raw_jump) << "maneuver " << k;
    // 3. |K| <= K_max
    for (const auto& p : b) EXPECT_LE(std::abs(p.curvature), vp.max_curvature());
    // Kinematic consistency: consecutive headings follow the curvature.
    for (std::size_t i = 1; i < b.size(); ++i) {
      const double ds = b[i].s - b[i - 1].s;
      const double sgn = raw.maneuvers[k].direction == Direction::Forward ? 1.0 : -1.0;
      EXPECT_NEAR(b[i].beta - b[i - 1].beta, sgn * 0.5 * (b[i].curvature + b[i - 1].curvature) * ds,
                  2e-5);
    }
  }
  // 4. steering rate needed at the planned speed <= alpha_rate_max.
  Plan timed = sm;
  apply_speed_profile(timed, SpeedLimits{});
  for (const auto& m : timed.maneuvers)
    for (std::size_t i = 1; i < m.samples.size(); ++i) {
      const double dt = m.samples[i].t - m.samples[i - 1].t;
      ASSERT_GT(dt, 0.0);
      EXPECT_LE(std::abs(m.samples[i].steering - m.samples[i - 1].steering) / dt,
                vp.alpha_rate_max);
    }
}

TEST(BetaSplineSmoother, KeepsEndsAndMakesCurvatureContinuous) {
  VehicleParams vp;
  const Plan raw = two_maneuver_plan(vp);
  BetaSplineSmoother sm(vp);
  const SmoothingResult r = sm.smooth(raw, nullptr);
  double gmax = 0.0;
  for (const auto& m : raw.maneuvers)
    for (const auto& p : m.samples) gmax = std::max(gmax, std::abs(wrap_angle(p.beta - p.delta)));
  ASSERT_LT(gmax, vp.gamma_max);
  ASSERT_EQ(r.status, SmoothingStatus::Smoothed)
      << r.max_junction_hitch_error << " " << r.max_curvature;
  expect_g2_properties(raw, r.plan);
  EXPECT_LE(r.max_junction_hitch_error, 0.12);
}

TEST(BetaSplineSmoother, ReproducesAStraightLineAndAnArcClosely) {
  VehicleParams vp;
  BetaSplineSmoother sm(vp);
  const Maneuver line = testing::drive({0.3, 0.3, 0, 0}, Direction::Forward, {{0.0, 20}}, vp);
  const Maneuver out = sm.smooth(line);
  for (const auto& p : out.samples) {
    EXPECT_NEAR(p.curvature, 0.0, 1e-9);
    EXPECT_NEAR(p.y_truck - std::tan(0.3) * p.x_truck, 0.0, 1e-9);
  }
  const Maneuver arc = testing::drive({0, 0, 0, 0}, Direction::Reverse, {{0.05, 20}}, vp);
  const Maneuver out2 = sm.smooth(arc);
  // Vertices on a circle give a spline slightly inside it: curvature 2 / (R (1 + cos phi)) with
  // phi the angle between vertices (at most 5 m * 0.05 = 0.25 rad here): <= 1.6 % more.
  for (const auto& p : out2.samples) EXPECT_NEAR(p.curvature, 0.05, 0.05 * 0.005);
}

// A checker that rejects anything whose truck axle is above a line: the smoothed corner must
// either stay below it or be repaired/rejected, never passed unchecked.
class HalfPlaneChecker : public StateValidityChecker {
 public:
  explicit HalfPlaneChecker(double y_max) : y_max_(y_max) {}
  bool is_valid(const TruckAxleState& s) const override { return s.y <= y_max_; }
  bool is_motion_valid(const TruckAxleState& a, double, const TruckAxleState& b,
                       double) const override {
    ++calls;
    return is_valid(a) && is_valid(b);
  }
  mutable int calls = 0;

 private:
  double y_max_;
};

TEST(BetaSplineSmoother, RejectsOrRepairsWhenSmoothingCollides) {
  VehicleParams vp;
  const Plan raw = two_maneuver_plan(vp);
  double ymax = -1e9;
  for (const auto& m : raw.maneuvers)
    for (const auto& p : m.samples) ymax = std::max(ymax, p.y_truck);
  BetaSplineSmoother sm(vp);
  {
    HalfPlaneChecker free_space(ymax + 10.0);
    const auto r = sm.smooth(raw, &free_space);
    EXPECT_EQ(r.status, SmoothingStatus::Smoothed);
    EXPECT_GT(free_space.calls, 50);
  }
  {
    // Nothing the smoother produces can pass: the result is the unchanged input.
    HalfPlaneChecker blocked(-1e6);
    const auto r = sm.smooth(raw, &blocked);
    EXPECT_EQ(r.status, SmoothingStatus::Rejected);
    EXPECT_EQ(r.plan.sample_count(), raw.sample_count());
    EXPECT_EQ(r.plan.maneuvers[0].samples[5].x_truck, raw.maneuvers[0].samples[5].x_truck);
  }
  {
    // Every output sample passed the checker when the status is not Rejected.
    HalfPlaneChecker tight(ymax + 0.01);
    const auto r = sm.smooth(raw, &tight);
    if (r.status != SmoothingStatus::Rejected) {
      for (const auto& m : r.plan.maneuvers)
        for (const auto& p : m.samples) EXPECT_LE(p.y_truck, ymax + 0.012);
    }
  }
}

}  // namespace
}  // namespace dockpilot
