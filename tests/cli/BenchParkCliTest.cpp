// Runs the real `dockpilot bench park` on three standard cases: its JSON against
// api/schemas/bench_park.schema.json, the counts against each other and the rows, two shards
// merged against the unsharded run, and the command-line errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "../io/SchemaTestUtil.hpp"
#include "CliRun.hpp"

namespace dockpilot::test {
namespace {

namespace fs = std::filesystem;

// Open docking cases and a construction site whose driven truck touches occupied cells today:
// the rows hold parked and failed runs alike once the planner and executor change.
const std::string kCases = "docking_s1_p1_e01_c1,docking_s1_p1_e01_c2,construction_s1_p2_e01_c1";

class BenchParkCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dockpilot_bench_park_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// Everything but the wall-clock figures, which differ from run to run.
nlohmann::json without_times(nlohmann::json row) {
  for (const char* k : {"plan_ms", "post_ms", "e2e_ms", "e2e_cpu_ms", "first_drivable_ms"})
    row.erase(k);
  return row;
}

TEST_F(BenchParkCli, WritesTheSchemaFormatWithConsistentCountsAndMergesShards) {
  const std::string common = "bench park --runs 1 --budget-ms 2000 --cases " + kCases;
  const CliRun whole =
      run_cli(common + " --json " + path("whole.json") + " --markdown " + path("whole.md"));
  ASSERT_EQ(whole.code, 0) << whole.output;
  const auto j = nlohmann::json::parse(slurp(path("whole.json")));
  const SchemaChecker schema(std::string(DOCKPILOT_SOURCE_DIR) +
                             "/api/schemas/bench_park.schema.json");
  EXPECT_EQ(schema.errors(j), "");
  EXPECT_EQ(j["config"]["case_count"], 3);
  ASSERT_EQ(j["rows"].size(), 3u);
  ASSERT_EQ(j["summary"].size(), 1u);
  const auto& s = j["summary"][0];
  EXPECT_EQ(s["planner"], "cascade");
  EXPECT_EQ(s["attempts"], 3);
  // parked <= drivable <= drivable_claimed <= planned <= attempts, each equal to its rows.
  int planned = 0, claimed = 0, drivable = 0, parked = 0, executed = 0, reasons = 0;
  for (const auto& r : j["rows"]) {
    planned += r["planned"].get<bool>();
    claimed += r["drivable_claimed"].get<bool>();
    drivable += r["drivable"].get<bool>();
    parked += r["parked"].get<bool>();
    executed += !r["execution"].is_null();
    reasons += !r["reason"].is_null();
    EXPECT_EQ(r["parked"].get<bool>(), r["reason"].is_null()) << r["case"];
    if (r["parked"].get<bool>()) {
      EXPECT_TRUE(r["drivable"].get<bool>());
      EXPECT_TRUE(r["execution"]["success"].get<bool>());
      EXPECT_EQ(r["driven_collision"]["contact_samples"], 0);
      EXPECT_LE(r["slot"]["lateral_m"].get<double>(), 0.10);
      EXPECT_LE(r["slot"]["heading_deg"].get<double>(), 3.0);
    }
    if (r["drivable"].get<bool>()) {
      EXPECT_EQ(r["check"]["first_defect"], nullptr);
    }
  }
  EXPECT_EQ(s["planned"], planned);
  EXPECT_EQ(s["drivable_claimed"], claimed);
  EXPECT_EQ(s["drivable"], drivable);
  EXPECT_EQ(s["parked"], parked);
  EXPECT_EQ(s["executed"], executed);
  EXPECT_LE(s["parked"].get<int>(), s["met_5_1"].get<int>());
  EXPECT_LE(s["met_5_1"].get<int>(), executed);
  EXPECT_LE(parked, drivable);
  EXPECT_LE(drivable, claimed);
  EXPECT_LE(claimed, planned);
  EXPECT_LE(planned, 3);
  // These three open cases are solved within the budget.
  EXPECT_EQ(planned, 3);
  int histogram = 0;
  for (const auto& [k, v] : s["reasons"].items()) histogram += v.get<int>();
  EXPECT_EQ(histogram, reasons);
  EXPECT_LE(s["e2e_ms"]["p50"].get<double>(), s["e2e_ms"]["p95"].get<double>());
  EXPECT_NE(whole.output.find("| cascade | 3 |"), std::string::npos) << whole.output;
  EXPECT_NE(slurp(path("whole.md")).find("| planner |"), std::string::npos);

  // Shards 0/2 and 1/2 merged: the same rows as the whole run (cases sorted by name: shard 0
  // gets the construction case and docking c2, shard 1 docking c1).
  for (int k = 0; k < 2; ++k) {
    const CliRun sh = run_cli(common + " --shard " + std::to_string(k) + "/2 --json " +
                              path("shard" + std::to_string(k) + ".json"));
    ASSERT_EQ(sh.code, 0) << sh.output;
  }
  const auto s0 = nlohmann::json::parse(slurp(path("shard0.json")));
  EXPECT_EQ(schema.errors(s0), "");
  EXPECT_EQ(s0["rows"].size(), 2u);
  EXPECT_EQ(s0["shard"]["index"], 0);
  const CliRun m = run_cli("bench park --merge " + path("shard1.json") + " " + path("shard0.json") +
                           " --json " + path("merged.json"));
  ASSERT_EQ(m.code, 0) << m.output;
  const auto merged = nlohmann::json::parse(slurp(path("merged.json")));
  EXPECT_EQ(schema.errors(merged), "");
  EXPECT_EQ(merged["config"], j["config"]);
  ASSERT_EQ(merged["rows"].size(), j["rows"].size());
  for (std::size_t i = 0; i < j["rows"].size(); ++i)
    EXPECT_EQ(without_times(merged["rows"][i]), without_times(j["rows"][i])) << i;
  for (const char* k : {"attempts", "planned", "drivable", "parked", "driven_collision_runs"})
    EXPECT_EQ(merged["summary"][0][k], s[k]) << k;

  // Shards of different runs are refused, naming the config field.
  const CliRun other = run_cli("bench park --runs 1 --seed 7 --cases " + kCases +
                               " --shard 1/2 --json " + path("other.json"));
  ASSERT_EQ(other.code, 0) << other.output;
  const CliRun bad_merge = run_cli("bench park --merge " + path("shard0.json") + " " +
                                   path("other.json") + " --json " + path("bad.json"));
  EXPECT_EQ(bad_merge.code, 2) << bad_merge.output;
  EXPECT_NE(bad_merge.output.find("'seed'"), std::string::npos) << bad_merge.output;
  EXPECT_FALSE(fs::exists(path("bad.json")));
  const CliRun twice = run_cli("bench park --merge " + path("shard0.json") + " " +
                               path("shard0.json") + " --json " + path("bad.json"));
  EXPECT_EQ(twice.code, 2) << twice.output;
  EXPECT_NE(twice.output.find("given twice"), std::string::npos) << twice.output;

  // A malformed document fails the schema (the check is not vacuous).
  auto bad = j;
  bad["summary"][0]["parked_rate"] = 1.5;
  bad["rows"][0].erase("reason");
  EXPECT_NE(schema.errors(bad), "");
}

TEST_F(BenchParkCli, BadOptionsExitTwoNamingTheOption) {
  const struct {
    std::string args, names;
  } cases[] = {
      {"--runs 0", "--runs"},
      {"--runs x", "--runs"},
      {"--budget-ms -5", "--budget-ms"},
      {"--planners cascade,rrt", "--planners"},
      {"--plant stiff", "--plant"},
      {"--shard 2/2", "--shard"},
      {"--shard 1", "--shard"},
      {"--cases no_such_case", "--cases"},
      {"--scenes /no/such/dir", "--scenes"},
      {"--frobnicate", "--frobnicate"},
      {"--merge --json " + path("x.json"), "--merge"},
      {"--merge a.json --runs 2 --json " + path("x.json"), "--merge"},
  };
  for (const auto& c : cases) {
    const CliRun r = run_cli("bench park " + c.args + " --json " + path("out.json"));
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.names), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(path("out.json"))) << c.args;
  }
}

}  // namespace
}  // namespace dockpilot::test
