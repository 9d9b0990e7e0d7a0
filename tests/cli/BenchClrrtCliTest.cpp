// Runs the real `dockpilot bench clrrt` on two standard cases and checks its JSON against
// api/schemas/bench_clrrt.schema.json and against itself (rows agree with the attempts).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "../io/SchemaTestUtil.hpp"
#include "CliRun.hpp"

namespace dockpilot::test {
namespace {

namespace fs = std::filesystem;

TEST(BenchClrrtCli, WritesTheSchemaFormatWithRowsMatchingTheAttempts) {
#if !DOCKPILOT_WITH_OMPL
  GTEST_SKIP() << "the OMPL peers are not built (DOCKPILOT_WITH_OMPL=OFF)";
#endif
  const fs::path dir = fs::temp_directory_path() / "dockpilot_bench_clrrt_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "bench.json";
  const CliRun r = run_cli(
      "bench clrrt --planners clrrt,ompl_kpiece1 --runs 2 --budget-ms 400 --cases "
      "'docking_s1_p1_e01_c[12]*' --json " +
      out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(slurp(out));
  const SchemaChecker schema(std::string(DOCKPILOT_SOURCE_DIR) +
                             "/api/schemas/bench_clrrt.schema.json");
  EXPECT_EQ(schema.errors(j), "");
  EXPECT_EQ(j["runs"], 2);
  EXPECT_EQ(j["budget_ms"].get<double>(), 400.0);
  ASSERT_EQ(j["planners"].size(), 2u);
  EXPECT_EQ(j["planners"][0]["name"], "clrrt");
  EXPECT_EQ(j["planners"][1]["name"], "ompl_kpiece1");
  std::map<std::string, int> attempts, solved;
  for (const auto& a : j["attempts"]) {
    const std::string p = a["planner"].get<std::string>();
    ++attempts[p];
    solved[p] += a["solved"].get<bool>();
    if (a["solved"].get<bool>()) {
      EXPECT_GT(a["cost"].get<double>(), 0.0);
      EXPECT_GE(a["maneuvers"].get<int>(), 1);
    }
  }
  for (const auto& row : j["planners"]) {
    const std::string p = row["name"].get<std::string>();
    EXPECT_EQ(row["cases"], 2);
    EXPECT_EQ(row["attempts"], 4);
    EXPECT_EQ(attempts[p], 4);
    EXPECT_DOUBLE_EQ(row["success_rate"].get<double>(), solved[p] / 4.0) << p;
    EXPECT_LE(row["p50_ms"].get<double>(), row["p95_ms"].get<double>()) << p;
    EXPECT_LE(row["mean_cost"].get<double>(), row["max_cost"].get<double>()) << p;
  }
  // CL-RRT solves these open docking cases well within 0.4 s.
  EXPECT_GE(solved["clrrt"], 3);
  // A malformed document fails the schema (the check is not vacuous).
  auto bad = j;
  bad["planners"][0]["success_rate"] = 1.5;
  bad["attempts"][0].erase("nodes");
  EXPECT_NE(schema.errors(bad), "");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dockpilot::test
