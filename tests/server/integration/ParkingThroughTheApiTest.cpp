// Issue 13's daemon target: the default scene (the example configuration's first seed scene) and
// five standard cases planned through the REST API with the cascade and driven by the daemon's
// control loop on the simulated truck with the lagged plant (the default since issue 13) park
// within the success criteria of 5.1. The simulated truck runs 10 control periods per wall
// period (sim.time_scale), so the 100-300 s runs take 10-30 s each.
#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <string>

#include "Harness.hpp"

using namespace dockpilot::it;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

json read_json(const std::string& relative) {
  std::ifstream in(std::string(DOCKPILOT_SOURCE_DIR) + "/" + relative);
  return json::parse(in);
}

// Plans scenario `sid` with the cascade, runs the plan to its end and checks it parked.
void plan_and_park(unsigned short port, const std::string& sid, const std::string& label) {
  SCOPED_TRACE(label);
  auto pl = http(port, "POST", "/api/v1/plans",
                 json{{"scenario_id", sid}, {"planner", "cascade"}, {"seed", 1}}.dump());
  ASSERT_EQ(pl.status, 202) << pl.body;
  const json plan = wait_plan(port, pl.json()["id"], 60s);
  ASSERT_EQ(plan["status"], "succeeded") << plan.dump().substr(0, 1500);
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pl.json()["id"]}}.dump());
  ASSERT_EQ(run.status, 201) << run.body;
  const json r = wait_run_end(port, run.json()["id"], 120s);
  ASSERT_NE(r["status"], "active") << "the run did not end within 120 s";
  const json& m = r["metrics"];
  std::cout << "[figures] " << label << ": " << r["status"] << ", ef_lat " << m["ef_lat_m"]
            << " m, ef_beta " << m["ef_beta_deg"] << " deg, ef_delta " << m["ef_delta_deg"]
            << " deg, MO_lat " << m["mo_lat_m"] << " m, MAE_lat " << m["mae_lat_m"] << " m\n";
  EXPECT_EQ(r["status"], "parked") << r.dump().substr(0, 1500);
  EXPECT_LT(m["ef_lat_m"].get<double>(), 0.10);
  EXPECT_LT(m["ef_beta_deg"].get<double>(), 3.0);
  EXPECT_LT(m["ef_delta_deg"].get<double>(), 3.0);
  EXPECT_LT(m["mo_lat_m"].get<double>(), 0.40);
  EXPECT_LT(m["mae_lat_m"].get<double>(), 0.10);
  EXPECT_TRUE(m["success"].get<bool>());
}

}  // namespace

TEST(ParkingThroughTheApi, TheDefaultSceneAndFiveStandardCasesParkOnTheLaggedPlant) {
  TempDir d;
  json cfg = test_config(d.path);
  cfg.erase("control");  // the product's cruise speeds, not the test config's slow reverse
  cfg["seed_scenarios"] = {std::string(DOCKPILOT_SOURCE_DIR) + "/data/scenes/docking_station.json"};
  cfg["sim"] = {{"time_scale", 10}};  // no "plant": the default must be the lagged one
  Daemon dm(d.path, cfg);
  const auto port = dm.port();

  // The default scene: the one the daemon seeded into its empty store.
  const json scenes = http(port, "GET", "/api/v1/scenarios").json();
  const json& items = scenes["scenarios"];
  ASSERT_EQ(items.size(), 1u) << scenes.dump().substr(0, 500);
  plan_and_park(port, items[0]["id"], "default scene");

  // Standard cases, among them the examples (a missed run, a driven contact, a trailer
  // in a parked tractor's zone, the workspace edge) and a maze.
  for (const char* c : {"docking_s1_p1_e01_c1", "construction_s1_p2_e01_c1", "docking_s1_p4_e02_c2",
                        "docking_s1_p5_e04_c3", "maze_s1_p1_e01_c3"}) {
    auto sc = http(port, "POST", "/api/v1/scenarios",
                   read_json(std::string("tests/data/scenarios/standard/") + c + ".json").dump());
    ASSERT_EQ(sc.status, 201) << sc.body;
    plan_and_park(port, sc.json()["id"], c);
  }
}
