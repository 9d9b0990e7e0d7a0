// Runs the real `dockpilot bench plan` on a few standard cases and checks the JSON against
// api/schemas/bench_plan.schema.json and the printed execution distribution.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "../io/SchemaTestUtil.hpp"
#include "CliRun.hpp"

namespace dockpilot::test {
namespace {

namespace fs = std::filesystem;

TEST(BenchPlanCli, WritesTheSchemaFormatWithTheExecutionOfEverySolvedIamPlan) {
  const fs::path dir = fs::temp_directory_path() / "dockpilot_bench_plan_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path standard = fs::path(DOCKPILOT_SOURCE_DIR) / "tests/data/scenarios/standard";
  for (const char* c :
       {"docking_s1_p1_e07_c2", "docking_s1_p2_e05_c3", "construction_s1_p1_e01_c1"})
    fs::copy_file(standard / (std::string(c) + ".json"), dir / (std::string(c) + ".json"));
  const fs::path out = dir / "bench.json";
  const CliRun r = run_cli("bench plan --planners iam --runs 1 --scenes " + dir.string() +
                           " --json " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(slurp(out));
  const SchemaChecker schema(std::string(DOCKPILOT_SOURCE_DIR) +
                             "/api/schemas/bench_plan.schema.json");
  EXPECT_EQ(schema.errors(j), "");

  int solved = 0, executed = 0, met = 0, field = 0;
  for (const auto& a : j["attempts"]) {
    solved += a["solved"].get<bool>();
    if (!a.contains("execution")) continue;
    ++executed;
    EXPECT_TRUE(a["solved"].get<bool>());
    met += a["execution"]["success"].get<bool>();
    field += a["execution"]["field_figures"].get<bool>();
  }
  ASSERT_GE(solved, 1);
  EXPECT_EQ(executed, solved);
  EXPECT_EQ(j["execution"]["runs"], executed);
  EXPECT_EQ(j["execution"]["met_criteria"], met);
  EXPECT_EQ(j["execution"]["met_field_figures"], field);
  const auto& e = j["execution"];
  for (const char* k : {"ef_lat_m", "ef_beta_deg", "ef_delta_deg", "mo_lat_m", "mae_lat_m"}) {
    EXPECT_LE(e[k]["p50"].get<double>(), e[k]["p95"].get<double>()) << k;
    EXPECT_LE(e[k]["p95"].get<double>(), e[k]["max"].get<double>()) << k;
  }
  // The printed table: the fraction meeting the criteria and the distributions.
  for (const char* s : {"met all criteria of 5.1", "field-test figures", "ef_lat [m]",
                        "ef_beta [deg]", "ef_delta [deg]", "MO_lat [m]", "MAE_lat [m]"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
  fs::remove_all(dir);
}

TEST(BenchPlanCli, OneEntryPerPlannerIncludingOmplWithItsOwnRunCount) {
#if !DOCKPILOT_WITH_OMPL
  GTEST_SKIP() << "the OMPL peers are not built (DOCKPILOT_WITH_OMPL=OFF)";
#endif
  const fs::path dir = fs::temp_directory_path() / "dockpilot_bench_plan_cli_all";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "bench.json", md = dir / "bench.md";
  const CliRun r = run_cli(
      "bench plan --cases 'docking_s1_p1_e0[12]_c1' --runs 2 --ompl-runs 1 --budget-ms 300 "
      "--no-execute --scenes " +
      (fs::path(DOCKPILOT_SOURCE_DIR) / "tests/data/scenarios/standard").string() + " --json " +
      out.string() + " --markdown " + md.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(slurp(out));
  const SchemaChecker schema(std::string(DOCKPILOT_SOURCE_DIR) +
                             "/api/schemas/bench_plan.schema.json");
  EXPECT_EQ(schema.errors(j), "");
  const std::vector<std::string> names = {"cascade",  "clrrt",        "clrrt_midpoint", "iam",
                                          "ompl_rrt", "ompl_kpiece1", "ompl_sst"};
  ASSERT_EQ(j["planners"].size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto& p = j["planners"][i];
    EXPECT_EQ(p["name"], names[i]);
    EXPECT_EQ(p["cases"], 2);
    const int runs = names[i].rfind("ompl_", 0) == 0 ? 1 : 2;
    EXPECT_EQ(p["runs_per_case"], runs) << names[i];
    EXPECT_EQ(p["attempts"], 2 * runs) << names[i];
  }
  std::map<std::string, int> per_planner;
  for (const auto& a : j["attempts"]) ++per_planner[a["planner"].get<std::string>()];
  EXPECT_EQ(per_planner["cascade"], 4);
  EXPECT_EQ(per_planner["ompl_sst"], 2);
  EXPECT_EQ(j["comparison"].size(), 3u);
  // The markdown table, printed and written.
  EXPECT_NE(r.output.find("| planner | runs/case | success |"), std::string::npos) << r.output;
  EXPECT_NE(slurp(md).find("| ompl_kpiece1 | 1 |"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dockpilot::test
