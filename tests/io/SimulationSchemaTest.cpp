// The JSON Schemas of `dockpilot simulate` agree with the parser: every example input is valid
// for both, and the mistakes a schema can express are rejected by both.
#include <gtest/gtest.h>

#include <filesystem>

#include "SchemaTestUtil.hpp"
#include "dockpilot/control/ClosedLoopSimulator.hpp"
#include "io/SimulationJson.hpp"

namespace dockpilot::io {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kRoot = DOCKPILOT_SOURCE_DIR;

TEST(SimulationSchema, ExamplesAreValidForSchemaAndParser) {
  const test::SchemaChecker schema(kRoot + "/api/schemas/simulation_input.schema.json");
  int n = 0;
  for (const auto& e : fs::directory_iterator(kRoot + "/tools/examples")) {
    if (e.path().extension() != ".json") continue;
    const json doc = test::load_json(e.path().string());
    EXPECT_EQ(schema.errors(doc), "") << e.path();
    EXPECT_NO_THROW((void)parse_simulation_input(doc)) << e.path();
    ++n;
  }
  EXPECT_GE(n, 1);
}

TEST(SimulationSchema, MistakesAreRejectedByBoth) {
  const test::SchemaChecker schema(kRoot + "/api/schemas/simulation_input.schema.json");
  const json good = test::load_json(kRoot + "/tools/examples/reverse_demo.json");
  ASSERT_TRUE(schema.valid(good));
  const std::vector<std::pair<std::string, json>> edits = {
      {"/vehicle/L1", -9.0},
      {"/vehicle/L2", 0.0},
      {"/vehicle/typo", 1.0},
      {"/controller/type", "mpc"},
      {"/direction", "sideways"},
      {"/speed", "fast"},
      {"/stop/duration", -5.0},
      {"/path/type", "spiral"},
      {"/plant", json::parse(R"({"seed": -1})")},
      {"/output", json::parse(R"({"footprints": 1000})")},
      {"/initial_state/P", json::array({0, 0, 0, 0})},  // two initial-state forms
  };
  for (const auto& [ptr, value] : edits) {
    json j = good;
    j[json::json_pointer(ptr)] = value;
    EXPECT_FALSE(schema.valid(j)) << ptr;
    EXPECT_THROW((void)parse_simulation_input(j), ValidationError) << ptr;
  }
  json j = good;
  j.erase("speed");
  EXPECT_FALSE(schema.valid(j));
  EXPECT_THROW((void)parse_simulation_input(j), ValidationError);
}

TEST(SimulationSchema, OutputOfARunMatchesTheOutputSchema) {
  const test::SchemaChecker schema(kRoot + "/api/schemas/simulation_output.schema.json");
  json j = test::load_json(kRoot + "/tools/examples/reverse_demo.json");
  j["stop"]["duration"] = 5.0;  // short: the structure matters here, not the result
  const SimulationInput in = parse_simulation_input(j);
  auto controller = make_controller(in);
  const ClosedLoopSimulator sim(in.vehicle, simulation_options(in));
  const auto result =
      sim.run(*controller, in.path, to_truck_axle(in.initial, in.vehicle), in.initial_steering);
  const json out = simulation_output_json(in, result);
  EXPECT_EQ(schema.errors(out), "");
  EXPECT_EQ(out["status"], "timeout");
  EXPECT_TRUE(out["failed"].get<bool>());
  // Columns have equal length, one row per sample period (0.05 s = 5 steps of 0.01 s).
  const auto& t = out["trajectory"]["t"];
  EXPECT_NEAR(static_cast<double>(t.size()), 5.0 / 0.05, 1.0);
  for (const auto& key : {"beta", "gamma", "steering", "e_lat", "v"}) {
    EXPECT_EQ(out["trajectory"][key].size(), t.size()) << key;
  }
  EXPECT_EQ(out["trajectory"]["truck"]["x"].size(), t.size());
  EXPECT_NEAR(t[1].get<double>() - t[0].get<double>(), 0.05, 1e-12);
}

}  // namespace
}  // namespace dockpilot::io
