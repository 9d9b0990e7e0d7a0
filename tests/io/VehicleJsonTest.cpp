#include "io/VehicleJson.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace dockpilot::io {
namespace {

using nlohmann::json;

// The pointer and the start of the reason of the error `j` raises.
std::pair<std::string, std::string> error_of(const json& j, MissingFields m) {
  try {
    vehicle_from_json(j, "/vehicle", m);
  } catch (const ValidationError& e) {
    return {e.pointer(), e.reason()};
  }
  return {"(no error)", ""};
}

TEST(VehicleJson, RoundTripIsExact) {
  VehicleParams v;
  v.L1 = 5.0;
  v.H = -2.5;
  v.trailer.rear_overhang = 1.25;
  const VehicleParams w = vehicle_from_json(vehicle_to_json(v), "/vehicle");
  EXPECT_EQ(vehicle_to_json(w), vehicle_to_json(v));
}

TEST(VehicleJson, RequiredModeNamesTheMissingField) {
  json j = vehicle_to_json(VehicleParams{});
  j.erase("alpha_rate_max");
  EXPECT_EQ(error_of(j, MissingFields::Required).first, "/vehicle/alpha_rate_max");
  j = vehicle_to_json(VehicleParams{});
  j["trailer"].erase("width");
  EXPECT_EQ(error_of(j, MissingFields::Required).first, "/vehicle/trailer/width");
}

TEST(VehicleJson, DefaultsModeFillsTable51) {
  const VehicleParams v =
      vehicle_from_json(json{{"L1", 5.0}, {"H", -2.5}}, "/vehicle", MissingFields::UseDefaults);
  EXPECT_DOUBLE_EQ(v.L1, 5.0);
  EXPECT_DOUBLE_EQ(v.H, -2.5);
  EXPECT_DOUBLE_EQ(v.L2, VehicleParams{}.L2);
  EXPECT_DOUBLE_EQ(v.alpha_max, VehicleParams{}.alpha_max);
  EXPECT_DOUBLE_EQ(v.truck.length, VehicleParams{}.truck.length);
}

TEST(VehicleJson, BadValuesAreRefusedWithTheField) {
  const auto m = MissingFields::UseDefaults;
  const auto l1 = error_of(json{{"L1", -9.0}}, m);
  EXPECT_EQ(l1.first, "/vehicle/L1");
  EXPECT_EQ(l1.second, "must be > 0 m (got -9 m)");
  EXPECT_EQ(error_of(json{{"H", 9.5}}, m).first, "/vehicle/H");
  EXPECT_EQ(error_of(json{{"gamma_max", 2.0}}, m).first, "/vehicle/gamma_max");
  EXPECT_EQ(error_of(json{{"alpha_max", 1.6}}, m).first, "/vehicle/alpha_max");
  EXPECT_EQ(error_of(json{{"L2", "3.6"}}, m).second.rfind("must be a number", 0), 0u);
  EXPECT_EQ(error_of(json{{"L3", 1.0}}, m).first, "/vehicle/L3");
  EXPECT_EQ(error_of(json{{"truck", {{"length", 2.0}, {"rear_overhang", 3.0}}}}, m).first,
            "/vehicle/truck/rear_overhang");
  EXPECT_EQ(error_of(json::array(), m).first, "/vehicle");
}

TEST(VehicleJson, CheckVehicleCatchesNonFiniteValuesBuiltInCode) {
  VehicleParams v;
  v.L2 = std::numeric_limits<double>::quiet_NaN();
  try {
    check_vehicle(v);
    FAIL() << "NaN L2 accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.pointer(), "/vehicle/L2");
  }
}

}  // namespace
}  // namespace dockpilot::io
