#include "dockpilot/control/LongitudinalController.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dockpilot/model/PlantModel.hpp"
#include "dockpilot/trajectory/SpeedProfile.hpp"

namespace dockpilot {
namespace {

// Drives a straight maneuver of length L on the plant (acceleration input with gear), following
// the jerk-optimal profile; returns the distance actually travelled.
double drive_straight(double L, int gear, double cap, double* max_speed, double* max_err) {
  VehicleParams vp;
  PlantOptions po = PlantOptions::lagged();
  PlantModel plant(vp, po, TruckAxleState{0, 0, 0, 0});
  LongitudinalController lc;
  const SpeedProfile prof = SpeedProfile::make(L, cap, 0.0, SpeedLimits{});
  *max_speed = 0.0;
  *max_err = 0.0;
  double stopped_for = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double s = std::abs(plant.truth().x);
    const double v = std::abs(plant.speed());
    const double t = prof.time_at(s) + 0.1;  // look slightly ahead in time
    const double v_ref = prof.speed_at(t);
    const double s_decel = 0.5 * prof.cruise_speed() * prof.transition_time();
    const auto out = lc.update(v_ref, prof.accel_at(t), v, L - s, s_decel, po.dt);
    if (s > 0.5 && s < L - s_decel) *max_err = std::max(*max_err, std::abs(v_ref - v));
    PlantCommand cmd;
    cmd.use_accel = true;
    cmd.gear = gear;
    cmd.accel = gear * out.accel;
    plant.step(cmd);
    *max_speed = std::max(*max_speed, std::abs(plant.speed()));
    if (out.stopped) stopped_for += po.dt;
    if (stopped_for > 1.0) break;
  }
  return std::abs(plant.truth().x);
}

TEST(LongitudinalController, StopsPreciselyAtTheManeuverEndForwardAndReverse) {
  for (double L : {3.0, 12.0, 40.0}) {
    for (int gear : {+1, -1}) {
      const double cap = gear > 0 ? 2.78 : 1.39;
      double vmax = 0.0, err = 0.0;
      const double d = drive_straight(L, gear, cap, &vmax, &err);
      EXPECT_NEAR(d, L, 0.02) << "L=" << L << " gear=" << gear;
      EXPECT_LE(vmax, cap * 1.05);
      if (L >= 12.0) {
        EXPECT_LT(err, 0.15) << "speed tracking";
      }
    }
  }
}

TEST(LongitudinalController, BrakeUsesDecelerationOf516) {
  LongitudinalController lc;
  // 2 m/s, 1.0 m left: the brake control engages with a_b = v^2 / (2 s_e) = 2 m/s^2.
  const auto out = lc.update(2.0, 0.0, 2.0, 1.0, 1.0, 0.01);
  EXPECT_TRUE(out.braking);
  EXPECT_NEAR(out.accel, -2.0, 0.05);
}

}  // namespace
}  // namespace dockpilot
