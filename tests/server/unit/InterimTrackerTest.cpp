// The daemon's interim tracker on the plant model (offline, no threads): it must converge onto a
// straight reverse path from a lateral and heading offset without jackknifing, and follow a
// forward arc.
#include <gtest/gtest.h>

#include <cmath>

#include "daemon/InterimTracker.hpp"
#include "model/PlantModel.hpp"

using namespace dockpilot;
using namespace dockpilot::server;

static ManeuverPath straight_reverse(double length) {
  // Trailer axle travels along -x from x = 0; body heading 0, direction of travel pi.
  ManeuverPath p;
  p.reverse = true;
  for (int i = 0; i <= static_cast<int>(length * 10); ++i) {
    GuidePoint g;
    g.x = -0.1 * i;
    g.y = 0.0;
    g.heading = M_PI;
    g.s = 0.1 * i;
    p.points.push_back(g);
  }
  return p;
}

TEST(InterimTracker, ReverseConvergesFromOffsetWithLaggedSteering) {
  VehicleParams v;
  const ManeuverPath path = straight_reverse(60.0);
  InterimTracker tracker(v);
  PlantOptions opt = PlantOptions::lagged();
  opt.speed_lag_tau = 0.0;
  // Start 0.5 m left of the path, trailer heading 4 deg off, hitch 2 deg.
  TrailerAxleState start{0.07 + 0.0349, 0.07, 0.0, 0.5};
  PlantModel plant(v, opt, to_truck_axle(start, v));
  double hint = 0.0, max_gamma = 0.0, max_rate = 0.0, prev_cmd = 0.0;
  double e = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const TrailerAxleState tr = plant.measured_trailer();
    const auto proj = path.project(tr.x, tr.y, hint);
    hint = std::max(hint, proj.s);
    e = proj.e_lat;
    if (proj.s > 55.0) break;
    const double cmd = tracker.steering(path, plant.measured(), proj);
    ASSERT_LE(std::abs(cmd), v.alpha_max + 1e-12);
    if (k > 0) max_rate = std::max(max_rate, std::abs(cmd - prev_cmd));
    prev_cmd = cmd;
    plant.step({cmd, -0.8});
    max_gamma = std::max(max_gamma, std::abs(hitch_angle(plant.truth().beta, plant.truth().delta)));
  }
  EXPECT_GT(hint, 50.0);
  EXPECT_LT(std::abs(e), 0.05) << "lateral error after ~55 m of reverse";
  EXPECT_LT(max_gamma, 0.5) << "hitch angle stays far from jackknife";
}

TEST(InterimTracker, ForwardFollowsAnArc) {
  VehicleParams v;
  ManeuverPath path;
  path.reverse = false;
  const double R = 15.0;
  for (int i = 0; i <= 400; ++i) {
    const double s = 0.1 * i, a = s / R;
    path.points.push_back(GuidePoint{R * std::sin(a), R * (1 - std::cos(a)), a, s});
  }
  InterimTracker tracker(v);
  PlantModel plant(v, PlantOptions{}, TruckAxleState{0.0, 0.0, 0.0, 0.0});
  double hint = 0.0, max_e = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const TruckAxleState tr = plant.measured();
    const auto proj = path.project(tr.x, tr.y, hint);
    hint = std::max(hint, proj.s);
    if (proj.s > 35.0) break;
    if (proj.s > 10.0) max_e = std::max(max_e, std::abs(proj.e_lat));
    plant.step({tracker.steering(path, tr, proj), 1.0});
  }
  EXPECT_GT(hint, 35.0);
  // Pure pursuit cuts a constant-curvature arc by about ld^2 / (2 R) at most.
  EXPECT_LT(max_e, 4.0 * 4.0 / (2.0 * R));
}
