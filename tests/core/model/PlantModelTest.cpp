#include "dockpilot/model/PlantModel.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace dockpilot {
namespace {

TEST(PlantModel, DefaultPlantMatchesKinematicModelUnderConstantInputs) {
  const VehicleParams p;
  PlantModel plant(p, PlantOptions{}, TruckAxleState{0.1, 0.0, 0.0, 0.0}, 0.2, -1.0);
  const KinematicModel m(p);
  TruckAxleState s{0.1, 0.0, 0.0, 0.0};
  for (int i = 0; i < 500; ++i) {
    plant.step({0.2, -1.0});
    s = m.step(s, -1.0, 0.2, 0.01);
  }
  EXPECT_NEAR(plant.truth().x, s.x, 1e-12);
  EXPECT_NEAR(plant.truth().delta, s.delta, 1e-12);
  EXPECT_NEAR(plant.time(), 5.0, 1e-9);
}

TEST(PlantModel, SteeringRateAndAngleAreLimited) {
  const VehicleParams p;
  PlantModel plant(p, PlantOptions{}, TruckAxleState{});
  double prev = plant.steering();
  for (int i = 0; i < 300; ++i) {
    plant.step({5.0, 1.0});
    EXPECT_LE(plant.steering() - prev, p.alpha_rate_max * 0.01 + 1e-12);
    EXPECT_LE(plant.steering(), p.alpha_max);
    prev = plant.steering();
  }
  EXPECT_DOUBLE_EQ(plant.steering(), p.alpha_max);
}

TEST(PlantModel, DeadTimeDelaysTheSteeringCommand) {
  const VehicleParams p;
  PlantOptions o;
  o.dead_time = 0.1;
  PlantModel plant(p, o, TruckAxleState{});
  for (int i = 0; i < 10; ++i) {
    plant.step({0.3, 1.0});
    EXPECT_EQ(plant.steering(), 0.0) << "step " << i;
  }
  plant.step({0.3, 1.0});
  EXPECT_GT(plant.steering(), 0.0);
}

TEST(PlantModel, FirstOrderLagReachesSixtyThreePercentAfterTau) {
  VehicleParams p;
  p.alpha_rate_max = 100.0;  // take the rate limit out of the way
  PlantOptions o;
  o.steering_lag_tau = 0.5;
  PlantModel plant(p, o, TruckAxleState{});
  for (int i = 0; i < 50; ++i) plant.step({0.4, 1.0});
  EXPECT_NEAR(plant.steering(), 0.4 * (1.0 - std::exp(-1.0)), 1e-9);
}

TEST(PlantModel, NoiseIsDeterministicForASeedAndTruthIsUntouched) {
  const VehicleParams p;
  PlantOptions o;
  o.pose_noise_std = 0.05;
  o.seed = 42;
  PlantModel a(p, o, TruckAxleState{}), b(p, o, TruckAxleState{});
  for (int i = 0; i < 20; ++i) {
    a.step({0.1, 1.0});
    b.step({0.1, 1.0});
  }
  EXPECT_EQ(a.measured().x, b.measured().x);
  EXPECT_NE(a.measured().x, a.truth().x);
  PlantModel c(p, PlantOptions{}, TruckAxleState{});
  for (int i = 0; i < 20; ++i) c.step({0.1, 1.0});
  EXPECT_EQ(a.truth().x, c.truth().x);
}

TEST(PlantModel, BrakingStopsAndDoesNotReverse) {
  const VehicleParams p;
  PlantModel plant(p, PlantOptions{}, TruckAxleState{}, 0.0, 1.0);
  PlantCommand cmd;
  cmd.use_accel = true;
  cmd.gear = 1;
  cmd.accel = -2.0;
  for (int i = 0; i < 200; ++i) plant.step(cmd);
  EXPECT_EQ(plant.speed(), 0.0);
}

}  // namespace
}  // namespace dockpilot
