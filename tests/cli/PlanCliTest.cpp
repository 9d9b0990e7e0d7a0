#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "../io/XmlTestUtil.hpp"
#include "CliRun.hpp"

namespace dockpilot::test {
namespace {

const std::string kScene =
    std::string(DOCKPILOT_SOURCE_DIR) + "/tests/data/scenarios/standard/docking_s1_p1_e07_c2.json";

TEST(PlanCli, WritesThePlanWithTheFixedFieldNames) {
  const auto out = std::filesystem::temp_directory_path() / "dockpilot_plan_cli_test.json";
  std::filesystem::remove(out);
  const CliRun r = run_cli("plan " + kScene + " --planner iam --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["planner"], "iam");
  ASSERT_EQ(j["maneuvers"].size(), 2u);
  EXPECT_EQ(j["maneuvers"][0]["direction"], "forward");
  EXPECT_EQ(j["maneuvers"][1]["direction"], "reverse");
  for (const char* k : {"s", "t", "x_truck", "y_truck", "x_trailer", "y_trailer", "beta", "delta",
                        "curvature", "steering", "v"})
    EXPECT_TRUE(j["maneuvers"][1]["samples"][3].contains(k)) << k;
  EXPECT_TRUE(j["vehicle"]["truck"].contains("width"));
  // Post-processed: the speed is zero at the direction change and the time runs on.
  EXPECT_EQ(j["maneuvers"][0]["samples"].back()["v"], 0.0);
  EXPECT_GT(j["maneuvers"][1]["samples"].back()["t"].get<double>(), 10.0);
  std::filesystem::remove(out);
}

TEST(PlanCli, TheJunctionResidualIsConnectedAway) {
  // IAM leaves its M1/M2 residual at P2: the raw plan's reverse maneuver starts with the trailer
  // tens of centimetres from where the forward maneuver leaves it; the post-processing's
  // closed-loop rollout drives the reverse maneuver from where the forward one ended.
  auto trailer_gap = [](const nlohmann::json& plan) {
    const auto& a = plan["maneuvers"][0]["samples"].back();
    const auto& b = plan["maneuvers"][1]["samples"].front();
    return std::hypot(a["x_trailer"].get<double>() - b["x_trailer"].get<double>(),
                      a["y_trailer"].get<double>() - b["y_trailer"].get<double>());
  };
  const CliRun raw = run_cli("plan " + kScene + " --planner iam --raw");
  ASSERT_EQ(raw.code, 0) << raw.output;
  const CliRun pp = run_cli("plan " + kScene + " --planner iam");
  ASSERT_EQ(pp.code, 0) << pp.output;
  const auto jr = nlohmann::json::parse(raw.output), jp = nlohmann::json::parse(pp.output);
  EXPECT_GT(trailer_gap(jr), 0.05);
  EXPECT_EQ(jp["connection"]["status"], "not_needed");  // IAM starts exactly at the truck
  EXPECT_LT(trailer_gap(jp), 0.01);
}

TEST(PlanCli, CascadeLoadsTheRepositorySelector) {
  const CliRun r = run_cli("plan " + kScene + " --raw");
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_TRUE(j["stats"]["mu_l"].is_number());
  EXPECT_TRUE(j["stats"]["rho_obs"].is_number());
}

TEST(PlanCli, BadInputIsNamedAndExitsNonZero) {
  CliRun r = run_cli("plan " + kScene + " --planner bogus");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--planner: unknown planner 'bogus'"), std::string::npos) << r.output;
  r = run_cli("plan /nonexistent/scene.json");
  EXPECT_EQ(r.code, 2);
  r = run_cli("plan " + kScene + " --seed -3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--seed"), std::string::npos);
}

TEST(RunCli, ExecutesAndReportsTheMetrics) {
  const CliRun r = run_cli("run " + kScene + " --planner iam");
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  for (const char* k :
       {"ef_lat_m", "ef_beta_deg", "ef_delta_deg", "mo_lat_m", "mae_lat_m", "iae_lat", "success"})
    EXPECT_TRUE(j["metrics"].contains(k)) << k;
  EXPECT_TRUE(j["driven"]["maneuvers"][1]["samples"][0].contains("e_lat"));
  EXPECT_LT(j["metrics"]["ef_lat_m"].get<double>(), 0.10);
  EXPECT_EQ(r.code, j["metrics"]["success"].get<bool>() ? 0 : 1);
}

TEST(RunCli, DrivesFromAnOffsetStartThroughTheConnectionAndWritesTheSvg) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto out = dir / "dockpilot_run_cli_offset.json", svg = dir / "dockpilot_run_cli.svg";
  std::filesystem::remove(out);
  std::filesystem::remove(svg);
  const CliRun r = run_cli("run " + kScene + " --planner iam --start-offset 0.5,0.6,0.06 --out " +
                           out.string() + " --svg " + svg.string());
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.output;
  const auto j = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(j["connection"]["status"], "connected");
  EXPECT_EQ(j["drivable"], true);
  EXPECT_EQ(j["rollout"]["status"], "ok");
  EXPECT_GT(j["rollout"]["start_offset_m"].get<double>(), 0.3);
  // The plan now starts where the truck is, not at the scenario's start.
  const auto& first = j["plan"]["maneuvers"][0]["samples"][0];
  EXPECT_NEAR(first["x_trailer"].get<double>(), j["connection"]["start"]["x_trailer"], 1e-6);
  EXPECT_NEAR(first["y_trailer"].get<double>(), j["connection"]["start"]["y_trailer"], 1e-6);
  const auto& d0 = j["driven"]["maneuvers"][0]["samples"][0];
  EXPECT_NEAR(d0["x_trailer"].get<double>(), first["x_trailer"].get<double>(), 1e-6);
  EXPECT_EQ(r.code, j["metrics"]["success"].get<bool>() ? 0 : 1);
  const auto parsed = parse_xml(slurp(svg));
  ASSERT_TRUE(parsed.ok) << parsed.error;
  bool has_path_panel = false;
  for (const XmlNode* g : parsed.root->all("g"))
    has_path_panel |= g->attrs.count("id") && g->attrs.at("id") == "panel-path";
  EXPECT_TRUE(has_path_panel);
  std::filesystem::remove(out);
  std::filesystem::remove(svg);
}

TEST(RunCli, ABadStartOffsetIsNamed) {
  for (const char* bad : {"1,2", "1,2,x", "1,2,3,4", "nan,0,0"}) {
    const CliRun r = run_cli("run " + kScene + " --planner iam --start-offset " + bad);
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_NE(r.output.find("--start-offset"), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace dockpilot::test
