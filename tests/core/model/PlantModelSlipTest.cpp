#include <gtest/gtest.h>

#include <cmath>

#include "dockpilot/model/PlantModel.hpp"

namespace dockpilot {
namespace {

TEST(PlantModelSlip, ZeroSlipIsTheDefaultPlantBitForBit) {
  const VehicleParams p;
  PlantOptions o;
  o.understeer_gradient = 0.0;
  o.wheel_slip = 0.0;
  PlantModel a(p, PlantOptions{}, TruckAxleState{}, 0.0, 1.0);
  PlantModel b(p, o, TruckAxleState{}, 0.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    a.step({0.3, 1.5});
    b.step({0.3, 1.5});
  }
  EXPECT_EQ(a.truth().x, b.truth().x);
  EXPECT_EQ(a.truth().delta, b.truth().delta);
}

TEST(PlantModelSlip, UndersteerWidensTheCircle) {
  // Constant v and alpha: the truck heading turns at v tan(alpha) / (L2 + K_us v^2).
  const VehicleParams p;
  PlantOptions o;
  o.understeer_gradient = 0.05;
  const double v = 2.0, alpha = 0.2;
  PlantModel plant(p, o, TruckAxleState{}, alpha, v);
  for (int i = 0; i < 500; ++i) plant.step({alpha, v});
  const double expected = v * std::tan(alpha) / (p.L2 + 0.05 * v * v) * 5.0;
  EXPECT_NEAR(plant.truth().beta, expected, 1e-9);
  EXPECT_LT(plant.truth().beta, v * std::tan(alpha) / p.L2 * 5.0);
}

TEST(PlantModelSlip, WheelSlipShortensTheGroundDistance) {
  const VehicleParams p;
  PlantOptions o;
  o.wheel_slip = 0.1;
  PlantModel plant(p, o, TruckAxleState{}, 0.0, 1.0);
  for (int i = 0; i < 400; ++i) plant.step({0.0, 1.0});
  EXPECT_DOUBLE_EQ(plant.speed(), 1.0);  // the wheel speed the truck reports
  EXPECT_NEAR(plant.truth().x, 0.9 * 1.0 * 4.0, 1e-9);
}

}  // namespace
}  // namespace dockpilot
