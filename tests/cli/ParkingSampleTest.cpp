// End to end, as a user gets it: `dockpilot bench park` plans (DrivablePlanSearch), drives on
// the lagged plant with the footprint guard and checks the driven footprints with the exact
// reference, on a fixed sample of 36 standard cases (every 4th) and 10 feasible hard cases,
// seed 1. Floors, not exact counts: the search's budget is wall time. Figures of the full
// sets: docs/bench_park.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "CliRun.hpp"

namespace dockpilot::test {
namespace {

namespace fs = std::filesystem;

const std::string kStandardSample =
    "construction_s1_p1_e01_c1,construction_s1_p1_e02_c2,construction_s1_p2_e01_c3,docking_s1_p1_"
    "e01_c1,docking_s1_p1_e02_c2,docking_s1_p1_e03_c3,docking_s1_p1_e05_c1,docking_s1_p1_e06_c2,"
    "docking_s1_p1_e07_c3,docking_s1_p2_e01_c1,docking_s1_p2_e02_c2,docking_s1_p2_e03_c3,docking_"
    "s1_p2_e05_c1,docking_s1_p2_e06_c2,docking_s1_p2_e07_c3,docking_s1_p3_e01_c1,docking_s1_p3_e02_"
    "c2,docking_s1_p3_e03_c3,docking_s1_p3_e05_c1,docking_s1_p3_e06_c2,docking_s1_p3_e07_c3,"
    "docking_s1_p4_e01_c1,docking_s1_p4_e02_c2,docking_s1_p4_e03_c3,docking_s1_p4_e05_c1,docking_"
    "s1_p4_e06_c2,docking_s1_p4_e07_c3,docking_s1_p5_e01_c1,docking_s1_p5_e02_c2,docking_s1_p5_e03_"
    "c3,docking_s1_p5_e05_c1,docking_s1_p5_e06_c2,docking_s1_p5_e07_c3,maze_s1_p1_e01_c1,maze_s1_"
    "p2_e01_c2,maze_s1_p3_e01_c3";

nlohmann::json bench(const std::string& args, const std::string& name) {
  const fs::path out = fs::temp_directory_path() / ("dockpilot_parking_sample_" + name + ".json");
  fs::remove(out);
  // A generous budget: the search's rounds, not the clock of a loaded machine, should end it.
  const CliRun r =
      run_cli("bench park --runs 1 --budget-ms 10000 " + args + " --json " + out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  std::ifstream in(out);
  nlohmann::json j = nlohmann::json::parse(in);
  fs::remove(out);
  return j;
}

// Every plan handed to a run passes the independent check, and no driven footprint touches.
void expect_safe(const nlohmann::json& j) {
  for (const auto& row : j["rows"]) {
    const std::string c = row["case"];
    if (row["drivable_claimed"].get<bool>()) {
      EXPECT_TRUE(row["drivable"].get<bool>()) << c << ": " << row["reason_detail"];
    }
    if (row["driven_collision"].is_object()) {
      EXPECT_EQ(row["driven_collision"]["contact_samples"], 0) << c;
    }
  }
}

TEST(ParkingSample, StandardCasesParkWithinTheCriteriaWithoutTouching) {
  const nlohmann::json j = bench("--cases " + kStandardSample, "standard");
  ASSERT_EQ(j["rows"].size(), 36u);
  expect_safe(j);
  const auto& s = j["summary"][0];
  EXPECT_EQ(s["planned"], 36);
  EXPECT_EQ(s["drivable"], 36);
  EXPECT_EQ(s["driven_collision_runs"], 0);
  // 140 of 141 parked on the whole set with seed 1 (docs/bench_park.md); the floor leaves room
  // for wall-clock budget misses on a loaded CI machine.
  EXPECT_GE(s["parked"].get<int>(), 34) << s.dump();
}

TEST(ParkingSample, HardCasesNeverTouchAndInfeasibleOnesSayNoSolution) {
  const fs::path dir = fs::path(DOCKPILOT_SOURCE_DIR) / "tests/data/scenarios/hard";
  std::vector<std::string> feasible, infeasible;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".json") continue;
    std::ifstream in(e.path());
    const nlohmann::json sc = nlohmann::json::parse(in);
    if (!sc.contains("expected")) continue;
    (sc["expected"]["feasible"].get<bool>() ? feasible : infeasible)
        .push_back(e.path().stem().string());
  }
  std::sort(feasible.begin(), feasible.end());
  std::sort(infeasible.begin(), infeasible.end());
  ASSERT_GE(feasible.size(), 10u);
  ASSERT_GE(infeasible.size(), 2u);
  std::string cases;
  for (std::size_t i = 0; i < feasible.size() && i < 30; i += feasible.size() / 10)
    cases += (cases.empty() ? "" : ",") + feasible[i];
  cases += "," + infeasible[0] + "," + infeasible[1];
  const nlohmann::json j = bench("--scenes " + dir.string() + " --cases " + cases, "hard");
  expect_safe(j);
  EXPECT_EQ(j["summary"][0]["driven_collision_runs"], 0);
  for (const auto& row : j["rows"]) {
    const std::string c = row["case"];
    if (c == infeasible[0] || c == infeasible[1]) {
      EXPECT_FALSE(row["planned"].get<bool>()) << c;
      EXPECT_FALSE(row["parked"].get<bool>()) << c;
    }
  }
  int parked = 0;
  for (const auto& row : j["rows"]) parked += row["parked"].get<bool>() ? 1 : 0;
  EXPECT_GE(parked, 8) << j["summary"].dump();
}

}  // namespace
}  // namespace dockpilot::test
