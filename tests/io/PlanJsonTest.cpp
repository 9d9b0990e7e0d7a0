#include "io/PlanJson.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace dockpilot::io {
namespace {

Plan sample_plan() {
  Plan p;
  p.planner = "iam";
  p.status = PlanStatus::Solved;
  p.stats.iterations = 3;
  p.stats.evaluations = 120;
  p.stats.cost = 55.5;
  p.stats.mu_l = std::nan("");
  Maneuver m;
  m.direction = Direction::Reverse;
  for (int i = 0; i < 3; ++i) {
    PlanSample s;
    s.s = i * 0.1;
    s.t = i * 0.2;
    s.x_truck = 1.0 + i;
    s.beta = 0.1 * i;
    s.v = -0.5;
    m.samples.push_back(s);
  }
  p.maneuvers.push_back(m);
  return p;
}

TEST(PlanJson, RoundTripsWithTheFixedFieldNames) {
  const Plan p = sample_plan();
  const auto j = plan_to_json(p);
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["planner"], "iam");
  EXPECT_EQ(j["maneuvers"][0]["direction"], "reverse");
  for (const char* k : {"s", "t", "x_truck", "y_truck", "x_trailer", "y_trailer", "beta", "delta",
                        "curvature", "steering", "v"})
    EXPECT_TRUE(j["maneuvers"][0]["samples"][1].contains(k)) << k;
  EXPECT_TRUE(j["stats"]["mu_l"].is_null());
  EXPECT_TRUE(j["vehicle"].contains("L1"));
  const Plan q = plan_from_json(j);
  EXPECT_EQ(q.status, PlanStatus::Solved);
  EXPECT_EQ(q.stats.evaluations, 120);
  ASSERT_EQ(q.maneuvers.size(), 1u);
  EXPECT_EQ(q.maneuvers[0].direction, Direction::Reverse);
  EXPECT_DOUBLE_EQ(q.maneuvers[0].samples[2].x_truck, 3.0);
  EXPECT_DOUBLE_EQ(q.vehicle.L1, p.vehicle.L1);
}

TEST(PlanJson, TheControllersReferenceRoundTripsAndIsOptional) {
  Plan p = sample_plan();
  EXPECT_FALSE(plan_to_json(p)["maneuvers"][0].contains("reference"));
  p.maneuvers[0].reference = p.maneuvers[0].samples;
  p.maneuvers[0].reference[1].y_trailer = 0.25;
  const auto j = plan_to_json(p);
  ASSERT_EQ(j["maneuvers"][0]["reference"].size(), 3u);
  const Plan q = plan_from_json(j);
  ASSERT_EQ(q.maneuvers[0].reference.size(), 3u);
  EXPECT_DOUBLE_EQ(q.maneuvers[0].reference[1].y_trailer, 0.25);
  EXPECT_DOUBLE_EQ(q.maneuvers[0].samples[1].y_trailer, 0.0);
  auto bad = j;
  bad["maneuvers"][0]["reference"][2]["s"] = 0.0;
  try {
    plan_from_json(bad);
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.pointer(), "/maneuvers/0/reference/2/s");
  }
  bad = j;
  bad["maneuvers"][0]["reference"] = nlohmann::json::array();
  EXPECT_THROW(plan_from_json(bad), ValidationError);
}

TEST(PlanJson, BadInputNamesTheField) {
  auto j = plan_to_json(sample_plan());
  j["maneuvers"][0]["direction"] = "sideways";
  try {
    plan_from_json(j);
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), "/maneuvers/0/direction: must be \"forward\" or \"reverse\"");
  }
  j = plan_to_json(sample_plan());
  j["vehicle"]["L1"] = -2.0;
  EXPECT_THROW(
      {
        try {
          plan_from_json(j);
        } catch (const ValidationError& e) {
          EXPECT_EQ(e.pointer(), "/vehicle/L1");
          EXPECT_EQ(e.reason().rfind("must be > 0", 0), 0u);
          throw;
        }
      },
      ValidationError);
  j = plan_to_json(sample_plan());
  j["maneuvers"][0]["samples"][1].erase("v");
  EXPECT_THROW(plan_from_json(j), ValidationError);
}

TEST(PlanJson, SchemaFileNamesEveryRequiredField) {
  std::ifstream f(std::string(DOCKPILOT_SOURCE_DIR) + "/api/schemas/plan.schema.json");
  ASSERT_TRUE(f.good());
  const auto schema = nlohmann::json::parse(f);
  const auto j = plan_to_json(sample_plan());
  for (const auto& k : schema["required"]) EXPECT_TRUE(j.contains(k.get<std::string>()));
  for (const auto& k : schema["definitions"]["sample"]["required"])
    EXPECT_TRUE(j["maneuvers"][0]["samples"][0].contains(k.get<std::string>()));
  for (const auto& k : schema["properties"]["stats"]["required"])
    EXPECT_TRUE(j["stats"].contains(k.get<std::string>()));
}

}  // namespace
}  // namespace dockpilot::io
