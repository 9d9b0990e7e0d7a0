// The JSON Schema (api/schemas/scenario.schema.json) and the C++ reader agree: the example and
// every committed scenario validate against the schema and load; documents the schema rejects
// for a structural reason are rejected by the reader too.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "io/ScenarioJson.hpp"

namespace dockpilot {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSource = DOCKPILOT_SOURCE_DIR;

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

class SchemaTest : public ::testing::Test {
 protected:
  void SetUp() override {
    schema_doc_ = read_json(kSource / "api/schemas/scenario.schema.json");
    valijson::SchemaParser parser;
    valijson::adapters::NlohmannJsonAdapter adapter(schema_doc_);
    parser.populateSchema(adapter, schema_);
  }

  /// Empty when valid, else the schema's complaints.
  std::string violations(const json& doc) {
    valijson::Validator validator;
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter target(doc);
    if (validator.validate(schema_, target, &results)) return "";
    std::string out;
    valijson::ValidationResults::Error err;
    while (results.popError(err)) {
      std::string ctx;
      for (const auto& c : err.context) ctx += c;
      out += ctx + ": " + err.description + "\n";
    }
    return out.empty() ? "invalid" : out;
  }

  json schema_doc_;
  valijson::Schema schema_;
};

TEST_F(SchemaTest, ExampleValidatesAndLoads) {
  const fs::path p = kSource / "api/schemas/examples/scenario.example.json";
  EXPECT_EQ(violations(read_json(p)), "");
  EXPECT_NO_THROW((void)load_scenario_file(p));
}

TEST_F(SchemaTest, SerialisedScenarioValidates) {
  const Scenario s = load_scenario_file(kSource / "api/schemas/examples/scenario.example.json");
  EXPECT_EQ(violations(scenario_to_json(s)), "");
}

TEST_F(SchemaTest, EveryCommittedScenarioValidatesAndLoads) {
  int n = 0;
  const fs::path root = kSource / "tests/data/scenarios";
  if (fs::exists(root)) {
    for (const auto& e : fs::recursive_directory_iterator(root)) {
      if (e.path().extension() != ".json") continue;
      // The hard set's reference paths are certificates, not scenes.
      if (e.path().parent_path().filename() == "certificates") continue;
      ++n;
      const json doc = read_json(e.path());
      EXPECT_EQ(violations(doc), "") << e.path();
      EXPECT_NO_THROW((void)load_scenario_file(e.path())) << e.path();
    }
  }
  std::cout << "committed scenario files checked: " << n << "\n";
}

TEST_F(SchemaTest, SchemaRejectsWhatTheReaderRejects) {
  const json base = read_json(kSource / "api/schemas/examples/scenario.example.json");
  std::vector<json> bad;
  json j = base;
  j.erase("slots");
  bad.push_back(j);
  j = base;
  j["static_obstacles"][0]["type"] = "tractor";
  bad.push_back(j);
  j = base;
  j["slots"][0]["width"] = -1.0;
  bad.push_back(j);
  j = base;
  j["surprise"] = 1;
  bad.push_back(j);
  j = base;
  j["occupancy"]["width"] = 0;
  bad.push_back(j);
  j = base;
  j["static_obstacles"][2]["box"] = j["static_obstacles"][1]["box"];
  bad.push_back(j);
  for (std::size_t i = 0; i < bad.size(); ++i) {
    EXPECT_NE(violations(bad[i]), "") << "case " << i;
    EXPECT_THROW((void)scenario_from_json(bad[i]), ValidationError) << "case " << i;
  }
}

}  // namespace
}  // namespace dockpilot
