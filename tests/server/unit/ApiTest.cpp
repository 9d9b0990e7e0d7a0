// The App's routes through Router::handle, without a socket (real store, real planner pool).
#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <regex>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "../PlanChecks.hpp"
#include "Eventually.hpp"
#include "TestConfig.hpp"
#include "daemon/App.hpp"
#include "daemon/Migrations.hpp"
#include "daemon/Utf8.hpp"
#include "io/Utf8.hpp"

using namespace dockpilot::server;
using namespace dockpilot::server::test;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

struct ApiFixture : ::testing::Test {
  TempDir dir;
  std::unique_ptr<App> app;
  void SetUp() override { app = std::make_unique<App>(load(dir.path, config_json(dir.path))); }
  void TearDown() override { app.reset(); }

  Response call(const std::string& method, const std::string& target, const std::string& body = "",
                const std::string& token = kOperatorToken) {
    Request r;
    r.method = method;
    r.target = target;
    EXPECT_TRUE(parse_target(target, r.path, r.query));
    r.body = body;
    if (!token.empty()) r.authorization = "Bearer " + token;
    return app->router().handle(r);
  }
  json call_json(const std::string& method, const std::string& target, int expect,
                 const json& body = nullptr, const std::string& token = kOperatorToken) {
    Response r = call(method, target, body.is_null() ? "" : body.dump(), token);
    EXPECT_EQ(r.status, expect) << method << " " << target << ": " << r.body;
    return r.body.empty() ? json() : json::parse(r.body);
  }
  json wait_plan(const std::string& id) {
    json p = dockpilot::test::eventually_value(
        [&] { return call_json("GET", "/api/v1/plans/" + id, 200); },
        [](const json& j) { return j["status"] != "queued" && j["status"] != "running"; },
        std::chrono::seconds(5));
    if (p["status"] == "queued" || p["status"] == "running") return nullptr;
    return p;
  }
  /// GET `target` (the writer flushed first) until done(document), at most `timeout`.
  json await(const std::string& target, const std::function<bool(const json&)>& done,
             std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
    return dockpilot::test::eventually_value(
        [&] {
          app->writer().flush();
          return call_json("GET", target, 200);
        },
        done, timeout);
  }
};

// A pushed pedestrian at (1, 2) walking 1 m/s along +x for a second.
json walking_pedestrian(const std::string& id) {
  return {{"id", id},
          {"type", "pedestrian"},
          {"length", 0.5},
          {"width", 0.5},
          {"pose", {{"x", 1}, {"y", 2}, {"yaw", 0}}},
          {"prediction",
           {{{"t", 0.0}, {"pose", {{"x", 1}, {"y", 2}, {"yaw", 0}}}},
            {{"t", 1.0}, {"pose", {{"x", 2}, {"y", 2}, {"yaw", 0}}}}}}};
}

}  // namespace

TEST_F(ApiFixture, ServedRoutesEqualTheSpecRoutes) {
  std::ifstream in(std::string(DOCKPILOT_SOURCE_DIR) + "/api/openapi.yaml");
  ASSERT_TRUE(in);
  std::set<std::string> spec, served;
  std::string line, path;
  bool in_paths = false;
  const std::regex path_re("^  (/[^:]*):\\s*$"), method_re("^    (get|put|post|delete|patch):.*$");
  while (std::getline(in, line)) {
    if (line == "paths:") {
      in_paths = true;
      continue;
    }
    if (!in_paths) continue;
    if (!line.empty() && line[0] != ' ') break;
    std::smatch m;
    if (std::regex_match(line, m, path_re))
      path = m[1];
    else if (std::regex_match(line, m, method_re)) {
      std::string meth = m[1];
      for (auto& c : meth) c = static_cast<char>(std::toupper(c));
      spec.insert(meth + " " + path);
    }
  }
  for (const auto& [meth, pat] : app->router().routes()) served.insert(meth + " " + pat);
  EXPECT_GE(spec.size(), 20u);
  EXPECT_EQ(spec, served);
}

TEST_F(ApiFixture, HealthIsPublicMetricsNeedAToken) {
  json h = call_json("GET", "/api/v1/health", 200, nullptr, "");
  EXPECT_EQ(h["status"], "ok");
  // The newest migration in the tree.
  EXPECT_EQ(h["schema_version"],
            load_migrations(std::string(DOCKPILOT_SOURCE_DIR) + "/migrations").size());
  EXPECT_EQ(call("GET", "/metrics", "", "").status, 401);
  Response m = call("GET", "/metrics", "", kViewerToken);
  EXPECT_EQ(m.status, 200);
  EXPECT_NE(m.body.find("dockpilot_control_deadline_misses_total"), std::string::npos);
  EXPECT_NE(m.body.find("dockpilot_control_deadline_misses_by_cause_total{cause=\"late_wakeup\"}"),
            std::string::npos);
  EXPECT_NE(m.body.find("dockpilot_control_deadline_misses_by_cause_total{cause=\"overrun\"}"),
            std::string::npos);
  EXPECT_NE(m.body.find("dockpilot_control_wakeup_late_max_seconds"), std::string::npos);
  EXPECT_NE(m.body.find("dockpilot_telemetry_dropped_total"), std::string::npos);
}

TEST_F(ApiFixture, WhoamiNamesTheTokensRole) {
  json op = call_json("GET", "/api/v1/whoami", 200);
  EXPECT_EQ(op["name"], "op");
  EXPECT_EQ(op["role"], "operator");
  json view = call_json("GET", "/api/v1/whoami", 200, nullptr, kViewerToken);
  EXPECT_EQ(view["name"], "view");
  EXPECT_EQ(view["role"], "viewer");
  EXPECT_EQ(call("GET", "/api/v1/whoami", "", "not-a-configured-token-000").status, 401);
  EXPECT_EQ(call("GET", "/api/v1/whoami", "", "").status, 401);
}

TEST_F(ApiFixture, ScenarioCrudRoundTripAndErrorsChangeNothing) {
  json created = call_json("POST", "/api/v1/scenarios", 201, dock_scenario());
  const std::string id = created["id"];
  EXPECT_EQ(created["scenario"], dock_scenario());
  EXPECT_EQ(call_json("GET", "/api/v1/scenarios/" + id, 200, nullptr, kViewerToken)["scenario"],
            dock_scenario());

  // Errors: none may change what is stored.
  EXPECT_EQ(call("POST", "/api/v1/scenarios", "{\"name\": ").status, 400);
  auto bad = dock_scenario();
  bad["slots"][0]["pose"]["yaw"] = "north";
  json e = call_json("POST", "/api/v1/scenarios", 422, bad);
  EXPECT_EQ(e["pointer"], "/slots/0/pose/yaw");
  bad = dock_scenario();
  bad["target_slot"] = "Z";
  EXPECT_EQ(call_json("PUT", "/api/v1/scenarios/" + id, 422, bad)["pointer"], "/target_slot");
  EXPECT_EQ(call("POST", "/api/v1/scenarios",
                 R"({"name":"x","initial":{"beta":0,"delta":0,"x":1e999,"y":0}})")
                .status,
            422);
  EXPECT_EQ(call("POST", "/api/v1/scenarios", dock_scenario().dump(), kViewerToken).status, 403);
  EXPECT_EQ(call("GET", "/api/v1/scenarios/nope").status, 404);
  EXPECT_EQ(call("PUT", "/api/v1/scenarios/nope", dock_scenario().dump()).status, 404);
  EXPECT_EQ(call_json("GET", "/api/v1/scenarios", 200)["scenarios"].size(), 1u);
  EXPECT_EQ(call_json("GET", "/api/v1/scenarios/" + id, 200)["scenario"], dock_scenario());

  auto renamed = dock_scenario();
  renamed["name"] = "dock-b";
  EXPECT_EQ(call_json("PUT", "/api/v1/scenarios/" + id, 200, renamed)["name"], "dock-b");
  EXPECT_EQ(call("DELETE", "/api/v1/scenarios/" + id).status, 204);
  EXPECT_EQ(call("DELETE", "/api/v1/scenarios/" + id).status, 404);
  EXPECT_TRUE(call_json("GET", "/api/v1/scenarios", 200)["scenarios"].empty());
}

TEST_F(ApiFixture, PlansRunOnThePoolAndReportWhyNot) {
  const std::string sid = call_json("POST", "/api/v1/scenarios", 201, dock_scenario())["id"];
  json accepted = call_json("POST", "/api/v1/plans", 202,
                            {{"scenario_id", sid}, {"planner", "direct"}, {"tree", true}});
  json p = wait_plan(accepted["id"]);
  ASSERT_FALSE(p.is_null());
  EXPECT_EQ(p["status"], "succeeded");
  EXPECT_EQ(p["outcome"], "solved");
  const json& plan = p["plan"];
  EXPECT_EQ(plan["planner"], "direct");
  ASSERT_EQ(plan["maneuvers"].size(), 1u);
  EXPECT_EQ(plan["maneuvers"][0]["direction"], "reverse");
  const json& last = plan["maneuvers"][0]["samples"].back();
  EXPECT_NEAR(last["x_trailer"].get<double>(), 20.0, 1e-9);
  EXPECT_NEAR(last["s"].get<double>(), 4.0, 1e-9);
  EXPECT_EQ(last["v"].get<double>(), 0.0);
  for (const char* k : {"s", "t", "x_truck", "y_truck", "x_trailer", "y_trailer", "beta", "delta",
                        "curvature", "steering", "v"})
    EXPECT_TRUE(last.contains(k)) << k;
  EXPECT_TRUE(call_json("GET", "/api/v1/plans/" + accepted["id"].get<std::string>() + "?tree=true",
                        200)["tree"]
                  .is_object());
  EXPECT_EQ(call("DELETE", "/api/v1/plans/" + accepted["id"].get<std::string>()).status, 409);

  // A start outside the workspace: the cascade answers why, never a fake plan.
  json out = wait_plan(
      call_json("POST", "/api/v1/plans", 202,
                {{"scenario_id", sid},
                 {"planner", "cascade"},
                 {"start", {{"beta", 0.0}, {"delta", 0.0}, {"x", 88.0}, {"y", 10.0}}}})["id"]);
  EXPECT_EQ(out["status"], "failed");
  EXPECT_EQ(out["outcome"], "start_in_collision");
  EXPECT_NE(out["reason"].get<std::string>().find("start"), std::string::npos);
  // A run is refused on a plan that is not drivable, with the plan's reason.
  const json refused = call_json("POST", "/api/v1/runs", 409, {{"plan_id", out["id"]}});
  EXPECT_EQ(refused["error"], "plan_not_solved");
  EXPECT_NE(refused["message"].get<std::string>().find(out["reason"].get<std::string>()),
            std::string::npos)
      << refused.dump();
  EXPECT_TRUE(call_json("GET", "/api/v1/runs", 200)["runs"].empty());
  EXPECT_TRUE(out["plan"].is_null());

  // The direct planner refuses a start it cannot reach in one straight reverse.
  json off = wait_plan(
      call_json("POST", "/api/v1/plans", 202,
                {{"scenario_id", sid},
                 {"planner", "direct"},
                 {"start", {{"beta", 0.5}, {"delta", 0.5}, {"x", 30}, {"y", 14}}}})["id"]);
  EXPECT_EQ(off["outcome"], "no_plan");
  EXPECT_NE(off["reason"].get<std::string>().find("heading"), std::string::npos);

  EXPECT_EQ(call_json("POST", "/api/v1/plans", 404, {{"scenario_id", "missing"}})["pointer"],
            "/scenario_id");
  EXPECT_EQ(call_json("POST", "/api/v1/plans", 422,
                      {{"scenario_id", sid}, {"planner", "astar"}})["pointer"],
            "/planner");
  EXPECT_EQ(
      call_json("POST", "/api/v1/plans", 422, {{"scenario_id", sid}, {"slot", "Q"}})["pointer"],
      "/slot");
  EXPECT_EQ(
      call_json("POST", "/api/v1/plans", 422, {{"scenario_id", sid}, {"budget_s", 1e6}})["pointer"],
      "/budget_s");
  EXPECT_EQ(call("POST", "/api/v1/plans", json{{"scenario_id", sid}}.dump(), kViewerToken).status,
            403);
  EXPECT_EQ(call("GET", "/api/v1/plans/nope").status, 404);
  EXPECT_EQ(call("DELETE", "/api/v1/plans/nope").status, 404);
}

TEST_F(ApiFixture, ClRrtPlansThroughThePoolWithADefiniteOutcome) {
  const std::string sid = call_json("POST", "/api/v1/scenarios", 201, dock_scenario(45.0))["id"];
  json p = wait_plan(
      call_json("POST", "/api/v1/plans", 202,
                {{"scenario_id", sid},
                 {"planner", "clrrt"},
                 {"seed", 7},
                 {"budget_s", 4},
                 {"tree", true},
                 {"start", {{"beta", 0.1}, {"delta", 0.1}, {"x", 45.0}, {"y", 12.0}}}})["id"]);
  ASSERT_FALSE(p.is_null());
  if (p["status"] == "succeeded") {
    const json& last = p["plan"]["maneuvers"].back()["samples"].back();
    EXPECT_NEAR(last["x_trailer"].get<double>(), 20.0, 0.05);
    EXPECT_NEAR(last["y_trailer"].get<double>(), 10.0, 0.05);
    EXPECT_EQ(p["plan"]["planner"], "clrrt");
    expect_speed_profiled(p["plan"]);
    EXPECT_EQ(p["stats"]["clrrt"]["trees"].get<int>() >= 1, true);
    const json tree =
        call_json("GET", "/api/v1/plans/" + p["id"].get<std::string>() + "?tree=true", 200)["tree"];
    ASSERT_TRUE(tree.is_object());
    EXPECT_FALSE(tree["edges"].empty());
  } else {
    EXPECT_EQ(p["status"], "failed");
    EXPECT_FALSE(p["reason"].is_null());
  }
}

TEST_F(ApiFixture, IamPlansThroughThePoolWithADefiniteOutcome) {
  const std::string sid = call_json("POST", "/api/v1/scenarios", 201, dock_scenario(45.0))["id"];
  json p = wait_plan(
      call_json("POST", "/api/v1/plans", 202,
                {{"scenario_id", sid},
                 {"planner", "iam"},
                 {"budget_s", 4},
                 {"start", {{"beta", 0.1}, {"delta", 0.1}, {"x", 45.0}, {"y", 12.0}}}})["id"]);
  ASSERT_FALSE(p.is_null());
  EXPECT_NE(p["outcome"], "planner_unavailable");
  if (p["status"] == "succeeded") {
    const json& last = p["plan"]["maneuvers"].back()["samples"].back();
    EXPECT_NEAR(last["x_trailer"].get<double>(), 20.0, 0.05);
    EXPECT_NEAR(last["y_trailer"].get<double>(), 10.0, 0.05);
    EXPECT_EQ(p["plan"]["planner"], "iam");
    expect_speed_profiled(p["plan"]);
  } else {
    EXPECT_EQ(p["status"], "failed");
    EXPECT_FALSE(p["reason"].is_null());
  }
  std::cout << "[figures] iam outcome " << p["outcome"] << " in " << p["stats"]["elapsed_ms"]
            << " ms\n";
}

TEST_F(ApiFixture, CascadePlansThroughTheSelectorAndEveryPlanIsProfiled) {
  const std::string sid = call_json("POST", "/api/v1/scenarios", 201, dock_scenario(45.0))["id"];
  json p = wait_plan(
      call_json("POST", "/api/v1/plans", 202,
                {{"scenario_id", sid},
                 {"planner", "cascade"},
                 {"budget_s", 8},
                 {"start", {{"beta", 0.1}, {"delta", 0.1}, {"x", 45.0}, {"y", 12.0}}}})["id"]);
  ASSERT_FALSE(p.is_null());
  ASSERT_EQ(p["status"], "succeeded") << p.dump();
  // The selector's figures (4.3), (4.4) and its choice are reported; the plan names the planner
  // that produced it.
  const json& sel = p["stats"]["selector"];
  EXPECT_TRUE(sel["mu_l"].is_number());
  EXPECT_TRUE(sel["rho_obs"].is_number());
  const std::string producer = p["plan"]["planner"];
  EXPECT_TRUE(producer == "iam" || producer == "clrrt") << producer;
  if (sel["iam_chosen"].get<bool>() && producer == "iam") {
    EXPECT_FALSE(p["stats"].contains("clrrt"));  // IAM solved it, no fallback ran
  }
  if (producer == "clrrt") {
    EXPECT_TRUE(p["stats"].contains("clrrt"));
  }
  const json& last = p["plan"]["maneuvers"].back()["samples"].back();
  EXPECT_NEAR(last["x_trailer"].get<double>(), 20.0, 0.05);
  EXPECT_NEAR(last["y_trailer"].get<double>(), 10.0, 0.05);
  EXPECT_TRUE(p["stats"]["smoothing"].is_string());
  EXPECT_NEAR(p["stats"]["duration_s"].get<double>(), last["t"].get<double>(), 1e-9);
  expect_speed_profiled(p["plan"]);
}

TEST_F(ApiFixture, RunsConflictAndEmergencyStop) {
  app->start();
  const std::string sid = call_json("POST", "/api/v1/scenarios", 201, dock_scenario(40.0))["id"];
  const std::string pid =
      call_json("POST", "/api/v1/plans", 202, {{"scenario_id", sid}, {"planner", "direct"}})["id"];
  ASSERT_EQ(wait_plan(pid)["status"], "succeeded");
  const std::string unsolved =
      call_json("POST", "/api/v1/plans", 202,
                {{"scenario_id", sid},
                 {"planner", "cascade"},
                 {"start", {{"beta", 0.0}, {"delta", 0.0}, {"x", 88.0}, {"y", 10.0}}}})["id"];
  ASSERT_EQ(wait_plan(unsolved)["status"], "failed");
  EXPECT_EQ(call_json("POST", "/api/v1/runs", 409, {{"plan_id", unsolved}})["error"],
            "plan_not_solved");
  EXPECT_EQ(call("POST", "/api/v1/runs", json{{"plan_id", "nope"}}.dump()).status, 404);
  EXPECT_EQ(call("POST", "/api/v1/runs", json{{"plan", pid}}.dump()).status, 422);

  json run = call_json("POST", "/api/v1/runs", 201, {{"plan_id", pid}});
  const std::string rid = run["id"];
  EXPECT_EQ(run["status"], "active");
  EXPECT_EQ(call_json("POST", "/api/v1/runs", 409, {{"plan_id", pid}})["error"], "run_active");
  EXPECT_EQ(call("PUT", "/api/v1/vehicle", call("GET", "/api/v1/vehicle").body).status, 409);
  // Live, and moving in reverse (the stop below must come while the truck moves) with more than
  // 10 periods recorded.
  const json live = await("/api/v1/runs/" + rid, [&](const json& r) {
    return !r["live"].is_null() && r["live"]["samples"].get<int>() > 10 &&
           app->control().truck_state().speed < -0.1;
  });
  EXPECT_FALSE(live["live"].is_null()) << live.dump();
  EXPECT_LT(app->control().truck_state().speed, -0.1) << live.dump();

  // A viewer may not stop a run, but may hit the emergency stop.
  EXPECT_EQ(call("POST", "/api/v1/runs/" + rid + "/stop", "", kViewerToken).status, 403);
  EXPECT_EQ(call("POST", "/api/v1/emergency-stop", "", "").status, 401);
  EXPECT_EQ(call_json("POST", "/api/v1/emergency-stop", 202, nullptr, kViewerToken)["run_id"], rid);
  json ended =
      await("/api/v1/runs/" + rid, [](const json& r) { return r["status"] != "active"; }, 3s);
  EXPECT_EQ(ended["status"], "emergency_stopped");
  EXPECT_TRUE(ended["metrics"].is_object());
  EXPECT_GT(ended["telemetry_samples"].get<int>(), 10);
  // Telemetry rows are every control period: seq runs 0..n-1 without a hole.
  json tel = call_json("GET", "/api/v1/runs/" + rid + "/telemetry?limit=10000", 200);
  const auto& samples = tel["samples"];
  ASSERT_EQ(samples.size(), ended["telemetry_samples"].get<std::size_t>());
  for (std::size_t i = 0; i < samples.size(); ++i)
    ASSERT_EQ(samples[i]["seq"].get<std::size_t>(), i);
  // A sample holds the state measured at its period and the command issued then: the truck was
  // moving when the stop came, it was braked (no speed reference from then on) and the run ended
  // at a standstill.
  std::size_t first_stop = samples.size();
  for (std::size_t i = 0; i < samples.size() && first_stop == samples.size(); ++i)
    if (samples[i]["state"] == "stopping") first_stop = i;
  ASSERT_LT(first_stop, samples.size());
  EXPECT_LT(samples[first_stop]["v"].get<double>(), -0.05);
  for (std::size_t i = first_stop; i < samples.size(); ++i)
    EXPECT_EQ(samples[i]["v_cmd"].get<double>(), 0.0);
  EXPECT_NEAR(samples.back()["v"].get<double>(), 0.0, 0.01);
  EXPECT_EQ(call("POST", "/api/v1/runs/" + rid + "/stop").status, 409);
  EXPECT_EQ(call("GET", "/api/v1/runs/" + rid + "/telemetry?limit=0").status, 422);
  EXPECT_EQ(call("GET", "/api/v1/runs/nope/telemetry").status, 404);
}

TEST_F(ApiFixture, VehicleAndDynamicObjects) {
  json v = call_json("GET", "/api/v1/vehicle", 200, nullptr, kViewerToken);
  v["L1"] = 10.0;
  EXPECT_EQ(call_json("PUT", "/api/v1/vehicle", 200, v)["L1"], 10.0);
  EXPECT_EQ(call_json("GET", "/api/v1/vehicle", 200)["L1"], 10.0);
  v["H"] = 20.0;  // |H| >= L1
  EXPECT_EQ(call_json("PUT", "/api/v1/vehicle", 422, v)["pointer"], "/H");
  EXPECT_EQ(call_json("GET", "/api/v1/vehicle", 200)["L1"], 10.0);

  // Stored: a new App on the same database (a restart) starts with it, not the file's L1 = 9.
  app.reset();
  app = std::make_unique<App>(load(dir.path, config_json(dir.path)));
  EXPECT_EQ(call_json("GET", "/api/v1/vehicle", 200)["L1"], 10.0);
  bool logged = false;
  const json events = call_json("GET", "/api/v1/events", 200)["events"];
  for (const auto& e : events)
    logged = logged || (e["kind"] == "vehicle_changed" && e["message"] == "by op");
  EXPECT_TRUE(logged) << events.dump();

  json objs = {{"objects", {walking_pedestrian("ped1")}}};
  EXPECT_EQ(call_json("POST", "/api/v1/dynamic-objects", 202, objs)["accepted"], 1);
  EXPECT_EQ(call_json("GET", "/api/v1/dynamic-objects", 200)["objects"].size(), 1u);
  objs["objects"][0]["prediction"][1]["t"] = 0.0;
  EXPECT_EQ(call_json("POST", "/api/v1/dynamic-objects", 422, objs)["pointer"],
            "/objects/0/prediction/1/t");
  objs["objects"][0]["type"] = "dragon";
  EXPECT_EQ(call_json("POST", "/api/v1/dynamic-objects", 422, objs)["pointer"], "/objects/0/type");
}

// Bytes that are not UTF-8 anywhere in a request (path, query, body keys and values) are refused
// with 400 and a valid JSON error naming where; nothing is stored. They once ended the daemon:
// the error message quoting them could not be serialised.
TEST_F(ApiFixture, InvalidUtf8AnywhereIsRefusedAndNothingIsStored) {
  const std::string sid = call_json("POST", "/api/v1/scenarios", 201, dock_scenario())["id"];
  const json vehicle = call_json("GET", "/api/v1/vehicle", 200);
  const std::string bad_value = "\"dock \xFF\xFE\"";
  const std::string bad_key = "\"k\xC3\"";

  struct Endpoint {
    std::string method, target;
    json body;
  };
  std::vector<Endpoint> endpoints = {
      {"POST", "/api/v1/scenarios", dock_scenario()},
      {"PUT", "/api/v1/scenarios/" + sid, dock_scenario()},
      {"PUT", "/api/v1/vehicle", vehicle},
      {"POST", "/api/v1/plans", {{"scenario_id", sid}, {"planner", "direct"}}},
      {"POST", "/api/v1/runs", {{"plan_id", "plan-x"}}},
      {"POST", "/api/v1/dynamic-objects", {{"objects", json::array()}}},
  };
  for (const auto& ep : endpoints) {
    // A string value with bad bytes, at the first key of the body.
    const std::string text = dump_json(ep.body);
    const auto first_key_end = text.find("\":") + 2;
    const std::string first_key = text.substr(2, text.find('"', 2) - 2);
    std::string in_value = "{\"" + first_key + "\":" + bad_value + "," +
                           text.substr(text.find(',', first_key_end) + 1);
    if (ep.body.size() == 1) in_value = "{\"" + first_key + "\":" + bad_value + "}";
    Response r = call(ep.method, ep.target, in_value);
    EXPECT_EQ(r.status, 400) << ep.method << " " << ep.target << ": " << r.body;
    ASSERT_TRUE(dockpilot::io::is_valid_utf8(r.body)) << ep.target;
    json e = json::parse(r.body);
    EXPECT_EQ(e["error"], "invalid_utf8") << ep.target;
    EXPECT_EQ(e["pointer"], "/" + first_key) << ep.target;

    // A key with bad bytes.
    std::string in_key = "{" + bad_key + ": 1, " + text.substr(1);
    r = call(ep.method, ep.target, in_key);
    EXPECT_EQ(r.status, 400) << ep.method << " " << ep.target << ": " << r.body;
    EXPECT_EQ(json::parse(r.body)["pointer"], "/") << ep.target;
  }
  // Nothing of it was stored.
  EXPECT_EQ(call_json("GET", "/api/v1/scenarios", 200)["scenarios"].size(), 1u);
  EXPECT_EQ(call_json("GET", "/api/v1/scenarios/" + sid, 200)["scenario"], dock_scenario());
  EXPECT_EQ(call_json("GET", "/api/v1/vehicle", 200), vehicle);
  EXPECT_TRUE(call_json("GET", "/api/v1/plans", 200)["plans"].empty());
  EXPECT_TRUE(call_json("GET", "/api/v1/runs", 200)["runs"].empty());
  EXPECT_TRUE(call_json("GET", "/api/v1/dynamic-objects", 200)["objects"].empty());

  // In the URL: path segments, ids, query values, with and without a token.
  for (const std::string& target : std::vector<std::string>{
           "/api/%FF", "/api/v1/runs/%ff%fe", "/api/v1/scenarios/%C3", "/api/v1/plans/%ED%A0%80",
           "/api/v1/runs?x=%FF", "/api/v1/runs/r1/telemetry?%FE=1", "/%C0%AF"}) {
    for (const std::string& token : {std::string(kOperatorToken), std::string()}) {
      for (const char* method : {"GET", "DELETE", "POST"}) {
        Response r = call(method, target, "", token);
        EXPECT_EQ(r.status, 400) << method << " " << target;
        ASSERT_TRUE(dockpilot::io::is_valid_utf8(r.body)) << target;
        EXPECT_EQ(json::parse(r.body)["error"], "invalid_utf8") << target;
      }
    }
  }
  // Valid UTF-8 in an id is an id like any other.
  EXPECT_EQ(call("GET", "/api/v1/runs/B%C3%A4r").status, 404);
}

TEST_F(ApiFixture, DuplicateKeysInABodyAreRefusedWithThePointerAndNothingIsStored) {
  // The daemon reads bodies with the edge's one strict reader (io::parse_json_text), as the CLI
  // reads files: a member named twice is refused (400 duplicate_key), never "last one wins".
  const std::string sid = call_json("POST", "/api/v1/scenarios", 201, dock_scenario())["id"];
  const json vehicle = call_json("GET", "/api/v1/vehicle", 200);
  struct Endpoint {
    std::string method, target;
    json body;
  };
  std::vector<Endpoint> endpoints = {
      {"POST", "/api/v1/scenarios", dock_scenario()},
      {"PUT", "/api/v1/scenarios/" + sid, dock_scenario()},
      {"PUT", "/api/v1/vehicle", vehicle},
      {"POST", "/api/v1/plans", {{"scenario_id", sid}, {"planner", "direct"}}},
      {"POST", "/api/v1/runs", {{"plan_id", "plan-x"}}},
      {"POST", "/api/v1/dynamic-objects", {{"objects", json::array()}}},
  };
  for (const auto& ep : endpoints) {
    // The body's first member once more, in front: the same key twice at the top level.
    const std::string text = dump_json(ep.body);
    const std::string first_key = text.substr(2, text.find('"', 2) - 2);
    const std::string twice = "{\"" + first_key + "\": null, " + text.substr(1);
    Response r = call(ep.method, ep.target, twice);
    EXPECT_EQ(r.status, 400) << ep.method << " " << ep.target << ": " << r.body;
    json e = json::parse(r.body);
    EXPECT_EQ(e["error"], "duplicate_key") << ep.target;
    EXPECT_EQ(e["pointer"], "/" + first_key) << ep.target;
  }
  // Nested, with the pointer of the member named twice.
  Response r = call("PUT", "/api/v1/vehicle",
                    R"({"vehicle": {"L1": 1, "L1": 2}, "x": {"a~b": [{"c/d": 1, "c/d": 2}]}})");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(json::parse(r.body)["pointer"], "/vehicle/L1");
  r = call("POST", "/api/v1/plans", R"({"x": {"a~b": [{"c/d": 1, "c/d": 2}]}})");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(json::parse(r.body)["pointer"], "/x/a~0b/0/c~1d");
  // Nothing of it was stored.
  EXPECT_EQ(call_json("GET", "/api/v1/scenarios", 200)["scenarios"].size(), 1u);
  EXPECT_EQ(call_json("GET", "/api/v1/scenarios/" + sid, 200)["scenario"], dock_scenario());
  EXPECT_EQ(call_json("GET", "/api/v1/vehicle", 200), vehicle);
  EXPECT_TRUE(call_json("GET", "/api/v1/plans", 200)["plans"].empty());
  EXPECT_TRUE(call_json("GET", "/api/v1/runs", 200)["runs"].empty());
  EXPECT_TRUE(call_json("GET", "/api/v1/dynamic-objects", 200)["objects"].empty());
}

TEST_F(ApiFixture, IdsArePercentDecodedPerSegment) {
  json objs = {{"objects", {walking_pedestrian("a/b"), walking_pedestrian("c d")}}};
  EXPECT_EQ(call_json("POST", "/api/v1/dynamic-objects", 202, objs)["accepted"], 2);
  EXPECT_LT(call("DELETE", "/api/v1/dynamic-objects/a%2Fb").status, 300);
  EXPECT_LT(call("DELETE", "/api/v1/dynamic-objects/c%20d").status, 300);
  EXPECT_TRUE(call_json("GET", "/api/v1/dynamic-objects", 200)["objects"].empty());
  // An encoded slash does not reach another route.
  EXPECT_EQ(call("GET", "/api/v1%2Fruns").status, 404);
}

// Issue 14 item 4: a full planning queue refuses with 503 and Retry-After and stores nothing;
// finished plans leave memory (they are in the store).
TEST_F(ApiFixture, FullPlanningQueueIsRefusedAndFinishedPlansLeaveMemory) {
  app.reset();
  json cfg = config_json(dir.path);
  cfg["planner"] = {{"threads", 1}, {"max_queued", 2}};
  app = std::make_unique<App>(load(dir.path, cfg));
  const std::string sid = call_json("POST", "/api/v1/scenarios", 201, dock_scenario(45.0))["id"];
  // Cascade plans of about 100 ms each, requested back to back (a request takes about a
  // millisecond): two wait (one of them may be running already), the rest find the queue full.
  const json request{{"scenario_id", sid},
                     {"planner", "cascade"},
                     {"start", {{"beta", 0.1}, {"delta", 0.1}, {"x", 45.0}, {"y", 12.0}}}};
  std::vector<std::string> accepted;
  int refused = 0;
  for (int i = 0; i < 12; ++i) {
    Response r = call("POST", "/api/v1/plans", request.dump());
    if (r.status == 202) {
      accepted.push_back(json::parse(r.body)["id"]);
      continue;
    }
    ASSERT_EQ(r.status, 503) << r.body;
    ++refused;
    const json e = json::parse(r.body);
    EXPECT_EQ(e["error"], "queue_full");
    EXPECT_NE(e["message"].get<std::string>().find("planner/max_queued"), std::string::npos);
    std::string retry;
    for (const auto& [k, v] : r.headers)
      if (k == "Retry-After") retry = v;
    ASSERT_FALSE(retry.empty()) << "no Retry-After";
    EXPECT_GE(std::stoi(retry), 1);
    EXPECT_LE(std::stoi(retry), 60);
  }
  EXPECT_GE(refused, 1);
  // At least the two places of the queue (a third when the thread took the first job at once).
  EXPECT_GE(accepted.size(), 2u);
  // Nothing stored for a refused request.
  EXPECT_EQ(call_json("GET", "/api/v1/plans", 200)["plans"].size(), accepted.size());
  for (const auto& id : accepted) {
    json p = wait_plan(id);
    ASSERT_FALSE(p.is_null()) << id;
    EXPECT_EQ(p["status"], "succeeded") << p.dump().substr(0, 500);
    EXPECT_TRUE(p["plan"].is_object());  // read back from the store
  }
  EXPECT_EQ(app->planners().jobs_in_memory(), 0u);
  // With room again, plans are accepted.
  EXPECT_EQ(call("POST", "/api/v1/plans", request.dump()).status, 202);
}

TEST_F(ApiFixture, MoreDynamicObjectsThanTheMaximumAreRefusedAndNothingIsReplaced) {
  app.reset();
  json cfg = config_json(dir.path);
  cfg["dynamic_objects"] = {{"max_objects", 2}};
  app = std::make_unique<App>(load(dir.path, cfg));
  json two = {{"objects", {walking_pedestrian("a"), walking_pedestrian("b")}}};
  call_json("POST", "/api/v1/dynamic-objects", 202, two);
  json three = {
      {"objects", {walking_pedestrian("c"), walking_pedestrian("d"), walking_pedestrian("e")}}};
  json e = call_json("POST", "/api/v1/dynamic-objects", 409, three);
  EXPECT_EQ(e["error"], "too_many_objects");
  EXPECT_EQ(e["pointer"], "/objects");
  EXPECT_NE(e["message"].get<std::string>().find("at most 2"), std::string::npos);
  json now = call_json("GET", "/api/v1/dynamic-objects", 200);
  ASSERT_EQ(now["objects"].size(), 2u);
  EXPECT_EQ(now["objects"][0]["id"], "a");
  EXPECT_NE(call("GET", "/metrics", "", kViewerToken)
                .body.find("dockpilot_refused_total{what=\"dynamic_objects\"} 1"),
            std::string::npos);
}

// Plan from the truck (issue 15): from_truck takes the truck's measured pose instead of the
// scene's start; 409 while no truck state is known; the run of such a plan starts where the
// simulated truck stands (it is not moved to the plan's start).
TEST_F(ApiFixture, PlanFromTheTruckStartsWhereTheTruckStands) {
  {
    // A CAN truck that was never heard (nobody on the bus socket): no truck state known.
    TempDir can_dir;
    json cfg = config_json(can_dir.path);
    cfg["can"] = {{"transport", "unix"},
                  {"local", (can_dir.path / "daemon.sock").string()},
                  {"remote", (can_dir.path / "nobody.sock").string()}};
    app.reset();
    app = std::make_unique<App>(load(can_dir.path, cfg));
    const std::string sid = call_json("POST", "/api/v1/scenarios", 201, dock_scenario(24.0))["id"];
    const json unknown = call_json("POST", "/api/v1/plans", 409,
                                   {{"scenario_id", sid}, {"planner", "direct"}, {"from_truck", true}});
    EXPECT_EQ(unknown["error"], "truck_state_unknown");
    EXPECT_EQ(unknown["pointer"], "/from_truck");
    EXPECT_NE(unknown["message"].get<std::string>().find("no truck state"), std::string::npos);
    EXPECT_TRUE(call_json("GET", "/api/v1/plans", 200)["plans"].empty()) << "nothing stored";
    app.reset();
  }
  json cfg = config_json(dir.path);
  cfg["sim"] = {{"initial", {{"beta", 0.0}, {"delta", 0.0}, {"x", 32.0}, {"y", 10.0}}}};
  app = std::make_unique<App>(load(dir.path, cfg));
  // The scene's start is 8 m from the truck.
  const std::string sid = call_json("POST", "/api/v1/scenarios", 201, dock_scenario(24.0))["id"];
  const json from_truck{{"scenario_id", sid}, {"planner", "direct"}, {"from_truck", true}};
  // start and from_truck exclude each other; from_truck must be a boolean.
  json both = from_truck;
  both["start"] = {{"beta", 0.0}, {"delta", 0.0}, {"x", 30.0}, {"y", 10.0}};
  EXPECT_EQ(call_json("POST", "/api/v1/plans", 422, both)["pointer"], "/from_truck");
  json wrong = from_truck;
  wrong["from_truck"] = "yes";
  EXPECT_EQ(call("POST", "/api/v1/plans", wrong.dump()).status, 422);

  app->start();
  json accepted;
  int refused_otherwise = 0;
  dockpilot::test::eventually(
      [&] {
        Response r = call("POST", "/api/v1/plans", from_truck.dump());
        if (r.status == 202) accepted = json::parse(r.body);
        if (r.status != 202 && r.status != 409) refused_otherwise = r.status;
        return r.status != 409;
      },
      3s);
  ASSERT_EQ(refused_otherwise, 0) << "refused other than 409 while the truck is not ready";
  ASSERT_TRUE(accepted.is_object()) << "the truck never reported a state";
  EXPECT_NEAR(accepted["start"]["x"].get<double>(), 32.0, 0.05);
  EXPECT_NEAR(accepted["start"]["y"].get<double>(), 10.0, 0.05);
  json p = wait_plan(accepted["id"]);
  ASSERT_EQ(p["status"], "succeeded") << p.dump();
  const json& first = p["plan"]["maneuvers"][0]["samples"][0];
  EXPECT_NEAR(first["x_trailer"].get<double>(), 32.0, 0.05) << "from the truck, not the scene";

  // The run: the truck is not teleported to the plan's start (nor anywhere else).
  const double x0 = app->control().truck_state().pose.x;
  const std::string rid = call_json("POST", "/api/v1/runs", 201, {{"plan_id", p["id"]}})["id"];
  json tel = await("/api/v1/runs/" + rid + "/telemetry?limit=5",
                   [](const json& t) { return t["samples"].size() >= 5; }, 3s);
  ASSERT_GE(tel["samples"].size(), 1u);
  EXPECT_NEAR(tel["samples"][0]["x_truck"].get<double>(), x0, 0.05);
  EXPECT_NEAR(tel["samples"][0]["x_trailer"].get<double>(), 32.0, 0.05);
  call_json("POST", "/api/v1/runs/" + rid + "/stop", 202);

  // A plan from the scene's start elsewhere: the simulated truck is still placed there.
  const std::string scene_plan =
      call_json("POST", "/api/v1/plans", 202, {{"scenario_id", sid}, {"planner", "direct"}})["id"];
  ASSERT_EQ(wait_plan(scene_plan)["status"], "succeeded");
  const json ended =
      await("/api/v1/runs/" + rid, [](const json& r) { return r["status"] != "active"; }, 10s);
  ASSERT_EQ(ended["status"], "stopped");
  EXPECT_EQ(ended["reason"], "stopped by op");
  const std::string rid2 = call_json("POST", "/api/v1/runs", 201, {{"plan_id", scene_plan}})["id"];
  tel = await("/api/v1/runs/" + rid2 + "/telemetry?limit=5",
              [](const json& t) { return t["samples"].size() >= 1; }, 3s);
  ASSERT_GE(tel["samples"].size(), 1u);
  EXPECT_NEAR(tel["samples"][0]["x_trailer"].get<double>(), 24.0, 0.05);
  call_json("POST", "/api/v1/runs/" + rid2 + "/stop", 202);
}
