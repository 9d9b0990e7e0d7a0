// dockpilotd end to end: the real binary on a loopback port with a temporary database.
#include <gtest/gtest.h>

#include <signal.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <thread>

#include "../PlanChecks.hpp"
#include "Eventually.hpp"
#include "Harness.hpp"

using namespace dockpilot::it;
using nlohmann::json;
using namespace std::chrono_literals;
using dockpilot::server::test::expect_speed_profiled;

TEST(Daemon, StartupErrorsNameTheSetting) {
  auto [code, out] = run_daemon_once({});
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("--config"), std::string::npos) << out;
  TempDir d;
  json cfg = test_config(d.path);
  cfg["vehicle"]["gamma_max"] = 2.0;
  std::ofstream(d.path / "bad.json") << cfg.dump();
  auto [code2, out2] = run_daemon_once({"--config", (d.path / "bad.json").string()});
  EXPECT_EQ(code2, 2);
  EXPECT_NE(out2.find("/vehicle/gamma_max"), std::string::npos) << out2;
}

// The API tests that run over both transports (issue 14 item 8): plain HTTP/WS and HTTPS/WSS
// with a self-signed certificate (the Harness's clients speak TLS to a TLS daemon's port).
class DaemonApi : public ::testing::TestWithParam<Transport> {
 protected:
  json config(const std::filesystem::path& dir) const { return test_config(dir, GetParam()); }
};
INSTANTIATE_TEST_SUITE_P(Transport, DaemonApi, ::testing::Values(Transport::Plain, Transport::Tls),
                         [](const auto& info) { return std::string(transport_name(info.param)); });

TEST_P(DaemonApi, HealthAuthAndKeepAlive) {
  TempDir d;
  Daemon dm(d.path, config(d.path));
  auto h = http(dm.port(), "GET", "/api/v1/health", "", "");
  EXPECT_EQ(h.status, 200);
  EXPECT_EQ(h.json()["status"], "ok");
  EXPECT_EQ(http(dm.port(), "GET", "/api/v1/scenarios", "", "").status, 401);
  EXPECT_EQ(http(dm.port(), "GET", "/api/v1/scenarios", "", "not-a-valid-token-at-all").status,
            401);
  EXPECT_EQ(http(dm.port(), "GET", "/api/v1/scenarios", "", kViewer).status, 200);
  EXPECT_EQ(http(dm.port(), "POST", "/api/v1/scenarios", dock_scenario(24).dump(), kViewer).status,
            403);
  EXPECT_EQ(http(dm.port(), "POST", "/api/v1/emergency-stop", "", kViewer).status, 202);
  auto both = http_keep_alive(dm.port(), "/api/v1/health", 3);
  ASSERT_EQ(both.size(), 3u);
  for (const auto& r : both) EXPECT_EQ(r.status, 200);
  auto m = http(dm.port(), "GET", "/metrics", "", kViewer);
  EXPECT_EQ(m.status, 200);
  EXPECT_NE(m.body.find("dockpilot_http_requests_total{code=\"4xx\"}"), std::string::npos);
}

TEST_P(DaemonApi, EveryErrorStatusAndNothingChanges) {
  TempDir d;
  Daemon dm(d.path, config(d.path));
  const auto port = dm.port();
  auto created = http(port, "POST", "/api/v1/scenarios", dock_scenario(24).dump());
  ASSERT_EQ(created.status, 201);
  const std::string sid = created.json()["id"];

  EXPECT_EQ(http(port, "POST", "/api/v1/scenarios", "{\"name\": [").status, 400);
  auto big = http(port, "POST", "/api/v1/scenarios", std::string(100000, ' '));
  EXPECT_EQ(big.status, 413);
  EXPECT_EQ(big.json()["error"], "payload_too_large");
  auto inv = http(
      port, "PUT", "/api/v1/scenarios/" + sid,
      R"({"name":"x","initial":{"beta":0,"delta":0,"x":1e999,"y":0},"slots":[],"target_slot":"A"})");
  EXPECT_EQ(inv.status, 422);
  EXPECT_EQ(inv.json()["pointer"], "/initial/x");
  auto inv2 = http(port, "POST", "/api/v1/plans", json{{"scenario_id", sid}, {"seed", -3}}.dump());
  EXPECT_EQ(inv2.status, 422);
  EXPECT_EQ(inv2.json()["pointer"], "/seed");
  EXPECT_EQ(http(port, "GET", "/api/v1/runs/run-unknown").status, 404);
  EXPECT_EQ(http(port, "GET", "/api/v1/nothing-here").status, 404);

  const std::string pid = direct_plan(port, 60.0);
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  ASSERT_EQ(run.status, 201) << run.body;
  auto second = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  EXPECT_EQ(second.status, 409);
  EXPECT_EQ(second.json()["error"], "run_active");
  EXPECT_EQ(
      http(port, "POST", "/api/v1/runs/" + run.json()["id"].get<std::string>() + "/stop").status,
      202);

  // The daemon survived all of it, and the stored scenario is what was created.
  EXPECT_EQ(http(port, "GET", "/api/v1/health", "", "").status, 200);
  EXPECT_EQ(http(port, "GET", "/api/v1/scenarios/" + sid).json()["scenario"], dock_scenario(24));
  json stopped = wait_run_end(port, run.json()["id"], 10s);
  EXPECT_EQ(stopped["status"], "stopped");
}

TEST_P(DaemonApi, ScenarioCrudRoundTrip) {
  TempDir d;
  Daemon dm(d.path, config(d.path));
  const auto port = dm.port();
  auto c = http(port, "POST", "/api/v1/scenarios", dock_scenario(24).dump());
  ASSERT_EQ(c.status, 201);
  const std::string id = c.json()["id"];
  EXPECT_EQ(c.headers["Location"], "/api/v1/scenarios/" + id);
  EXPECT_EQ(http(port, "GET", "/api/v1/scenarios/" + id, "", kViewer).json()["scenario"],
            dock_scenario(24));
  EXPECT_EQ(http(port, "GET", "/api/v1/scenarios").json()["scenarios"].size(), 1u);
  auto changed = dock_scenario(30);
  EXPECT_EQ(http(port, "PUT", "/api/v1/scenarios/" + id, changed.dump()).status, 200);
  EXPECT_EQ(http(port, "GET", "/api/v1/scenarios/" + id).json()["scenario"], changed);
  EXPECT_EQ(http(port, "DELETE", "/api/v1/scenarios/" + id).status, 204);
  EXPECT_EQ(http(port, "GET", "/api/v1/scenarios/" + id).status, 404);
}

TEST_P(DaemonApi, TelemetryWebSocketPlainAndFoxglove) {
  TempDir d;
  Daemon dm(d.path, config(d.path));
  const auto port = dm.port();
  EXPECT_EQ(ws_handshake_status(port, "/api/v1/telemetry"), 401);
  EXPECT_EQ(ws_handshake_status(port, "/api/v1/telemetry?token=wrong-wrong-wrong-wrong"), 401);
  EXPECT_EQ(ws_handshake_status(port, "/api/v1/other", std::string("Bearer ") + kViewer), 404);

  {
    WsClient ws(port, std::string("/api/v1/telemetry?token=") + kViewer);
    // 20 Hz: over one second between 10 and 30 state messages.
    int n = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < 1s) {
      auto m = ws.read(2s);
      ASSERT_TRUE(m);
      json j = json::parse(m->data);
      if (j["type"] == "telemetry") {
        ++n;
        EXPECT_TRUE(j["state"].contains("x_trailer"));
        EXPECT_EQ(j["run_status"], "idle");
      }
    }
    EXPECT_GE(n, 10);
    EXPECT_LE(n, 30);
  }
  {
    WsClient ws(port, "/api/v1/telemetry", "",
                {"foxglove.websocket.v1", std::string("bearer.") + kViewer});
    EXPECT_EQ(ws.subprotocol(), "foxglove.websocket.v1");
    auto info = ws.read(2s);
    ASSERT_TRUE(info);
    EXPECT_EQ(json::parse(info->data)["op"], "serverInfo");
    auto adv = ws.read(2s);
    ASSERT_TRUE(adv);
    json a = json::parse(adv->data);
    ASSERT_EQ(a["op"], "advertise");
    EXPECT_EQ(a["channels"][0]["topic"], "/dockpilot/state");
    EXPECT_EQ(a["channels"][0]["schemaEncoding"], "jsonschema");
    const std::uint32_t channel = a["channels"][0]["id"];
    ws.write_text(
        json{{"op", "subscribe"}, {"subscriptions", {{{"id", 5}, {"channelId", channel}}}}}.dump());
    std::optional<WsClient::Message> m;
    for (int i = 0; i < 20 && !(m && m->binary); ++i) m = ws.read(2s);
    ASSERT_TRUE(m && m->binary);
    ASSERT_GT(m->data.size(), 13u);
    EXPECT_EQ(static_cast<unsigned char>(m->data[0]), 0x01);
    EXPECT_EQ(static_cast<unsigned char>(m->data[1]), 5);
    EXPECT_TRUE(json::parse(m->data.substr(13))["state"].contains("beta"));
  }
}

TEST(Daemon, RunParksWithTelemetryOverWebSocketAndInTheStore) {
  TempDir d;
  Daemon dm(d.path, test_config(d.path));
  const auto port = dm.port();
  const std::string pid = direct_plan(port, 24.0);  // 4 m straight reverse into the slot
  WsClient ws(port, "/api/v1/telemetry", std::string("Bearer ") + kViewer);
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  ASSERT_EQ(run.status, 201) << run.body;
  const std::string rid = run.json()["id"];
  bool saw_active = false, saw_end = false;
  json end_event;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (!saw_end && std::chrono::steady_clock::now() < deadline) {
    auto m = ws.read(2s);
    ASSERT_TRUE(m);
    json j = json::parse(m->data);
    if (j["type"] == "telemetry" && j["run_id"] == rid) saw_active = true;
    if (j["type"] == "event" && j["kind"] == "run_ended" && j["run_id"] == rid) {
      saw_end = true;
      end_event = j;
    }
  }
  EXPECT_TRUE(saw_active);
  ASSERT_TRUE(saw_end);
  EXPECT_EQ(end_event["status"], "parked") << end_event.dump();
  json r = wait_run_end(port, rid, 5s);
  EXPECT_EQ(r["status"], "parked") << r.dump();
  const json& m = r["metrics"];
  EXPECT_LT(m["ef_lat_m"].get<double>(), 0.10);
  EXPECT_LT(m["ef_delta_deg"].get<double>(), 3.0);
  EXPECT_TRUE(m["success"].get<bool>());
  // Every control period is stored: 4 m at <= 0.8 m/s takes more than 5 s = 500 samples.
  EXPECT_GT(r["telemetry_samples"].get<int>(), 500);
  json tel = http(port, "GET", "/api/v1/runs/" + rid + "/telemetry?limit=10000").json();
  const auto& last = tel["samples"].back();
  EXPECT_NEAR(last["x_trailer"].get<double>(), 20.0, 0.1);
  EXPECT_NEAR(last["v"].get<double>(), 0.0, 1e-3);

  // Figures (printed, not asserted: timing on a shared machine is noisy).
  const std::string metrics = http(port, "GET", "/metrics", "", kViewer).body;
  auto value = [&](const std::string& name) {
    auto pos = metrics.find("\n" + name + " ");
    return pos == std::string::npos ? -1.0 : std::stod(metrics.substr(pos + name.size() + 2));
  };
  std::cout << "[figures] run " << r["telemetry_samples"] << " samples, ef_lat " << m["ef_lat_m"]
            << " m, MAE_lat " << m["mae_lat_m"] << " m; control ticks "
            << value("dockpilot_control_ticks_total") << ", deadline misses "
            << value("dockpilot_control_deadline_misses_total") << ", max period "
            << value("dockpilot_control_period_max_seconds") * 1e3 << " ms\n";
}

// A crate put down on the path after the plan was made (the scene changed): the control loop's
// footprint prediction stops the truck before its trailer enters the crate's safety zone, and
// the run ends contact_stopped with the reason, not parked or failed.
TEST(Daemon, APredictedContactStopsTheTruckBeforeTheZone) {
  TempDir d;
  Daemon dm(d.path, test_config(d.path));
  const auto port = dm.port();
  const std::string pid = direct_plan(port, 50.0);  // 30 m straight reverse to x = 20
  const std::string sid = http(port, "GET", "/api/v1/plans/" + pid).json()["scenario_id"];
  json scene = dock_scenario(50.0);
  // Crate 1 m x 1 m at x = 35 on the trailer's path; its generic zone (0.3 m) ends at x = 35.8.
  scene["static_obstacles"] = {
      {{"id", "crate"},
       {"type", "generic"},
       {"box", {{"x", 35.0}, {"y", 10.0}, {"yaw", 0.0}, {"length", 1.0}, {"width", 1.0}}}}};
  ASSERT_EQ(http(port, "PUT", "/api/v1/scenarios/" + sid, scene.dump()).status, 200);
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  ASSERT_EQ(run.status, 201) << run.body;
  const std::string rid = run.json()["id"];
  const json r = wait_run_end(port, rid, 90s);
  EXPECT_EQ(r["status"], "contact_stopped") << r.dump();
  EXPECT_NE(r["reason"].get<std::string>().find("predicted contact"), std::string::npos);
  // Standing before the zone: the trailer's rear bumper (3.1 m behind its axle) short of 35.8.
  json tel = http(port, "GET", "/api/v1/runs/" + rid + "/telemetry?limit=10000").json();
  double min_x = 1e9;
  for (const auto& s : tel["samples"]) min_x = std::min(min_x, s["x_trailer"].get<double>());
  EXPECT_GT(min_x - 3.1, 35.8) << "trailer axle reached x = " << min_x;
  EXPECT_NEAR(tel["samples"].back()["v"].get<double>(), 0.0, 1e-2);
}

TEST(Daemon, SigtermStopsTheTruckAndExitsZero) {
  TempDir d;
  std::string rid;
  {
    Daemon dm(d.path, test_config(d.path));
    const std::string pid = direct_plan(dm.port(), 60.0);
    rid = http(dm.port(), "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump()).json()["id"];
    // Moving at cruise speed (|v| > 0.5 m/s, as asserted below) before the signal.
    ASSERT_TRUE(dockpilot::test::eventually_that(
        "the truck reverses faster than 0.6 m/s",
        [&] {
          const json h = http(dm.port(), "GET", "/api/v1/health", "", "").json();
          return std::abs(h["truck_state"]["speed"].get<double>()) > 0.6;
        },
        20s));
    dm.signal(SIGTERM);
    EXPECT_EQ(dm.wait(20s), 0) << dm.log();
    EXPECT_NE(dm.log().find("exited cleanly"), std::string::npos);
  }
  Daemon again(d.path, test_config(d.path));
  json r = http(again.port(), "GET", "/api/v1/runs/" + rid).json();
  EXPECT_EQ(r["status"], "aborted");
  EXPECT_NE(r["reason"].get<std::string>().find("signal"), std::string::npos) << r.dump();
  // Stopped before exit: the last stored sample commands zero speed and was measured within one
  // period's deceleration (0.8 m/s^2 * 10 ms) of standstill, after a run at 0.8 m/s.
  json tel = http(again.port(), "GET", "/api/v1/runs/" + rid + "/telemetry?limit=10000").json();
  ASSERT_FALSE(tel["samples"].empty());
  EXPECT_EQ(tel["samples"].back()["v_cmd"].get<double>(), 0.0);
  EXPECT_LE(std::abs(tel["samples"].back()["v"].get<double>()), 0.008 + 1e-9);
  double vmax = 0.0;
  for (const auto& s : tel["samples"]) vmax = std::max(vmax, std::abs(s["v"].get<double>()));
  EXPECT_GT(vmax, 0.5);
}

// Issue 14: handlers still queued when the io_context is destroyed hold WebSocket sessions, whose
// destructors leave the hub and count in the metrics of the ServerContext; the context must
// outlive the io_context. Under tools/sanitize.sh (ASan, TSan) a use after free or a race at
// this shutdown is a report, and the exit status is no longer 0.
TEST_P(DaemonApi, SigtermWithWebSocketClientsConnectedExitsZero) {
  TempDir d;
  Daemon dm(d.path, config(d.path));
  const auto port = dm.port();
  WsClient plain(port, std::string("/api/v1/telemetry?token=") + kViewer);
  WsClient fox(port, "/api/v1/telemetry", "",
               {"foxglove.websocket.v1", std::string("bearer.") + kViewer});
  ASSERT_TRUE(plain.read(2s));  // both joined the hub and are being sent to
  ASSERT_TRUE(fox.read(2s));
  dm.signal(SIGTERM);
  EXPECT_EQ(dm.wait(20s), 0) << dm.log();
  EXPECT_NE(dm.log().find("exited cleanly"), std::string::npos) << dm.log();
}

TEST(Daemon, SigkillMidRunThenRestartMarksTheRunAborted) {
  TempDir d;
  std::string rid;
  {
    Daemon dm(d.path, test_config(d.path));
    const std::string pid = direct_plan(dm.port(), 60.0);
    rid = http(dm.port(), "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump()).json()["id"];
    // Samples stored (flushed every 0.1 s) before the kill: more than the 50 asserted below.
    const json stored = wait_run(
        dm.port(), rid, 20s, [](const json& r) { return r["telemetry_samples"].get<int>() > 60; });
    ASSERT_EQ(stored["status"], "active") << stored.dump();
    dm.signal(SIGKILL);
    EXPECT_EQ(dm.wait(10s), 128 + SIGKILL);
  }
  Daemon again(d.path, test_config(d.path));
  json r = http(again.port(), "GET", "/api/v1/runs/" + rid).json();
  EXPECT_EQ(r["status"], "aborted");
  // What was recorded up to the last batch (flushed every 0.1 s) is kept: ~1.5 s at 100 Hz.
  EXPECT_GT(r["telemetry_samples"].get<int>(), 50);
  EXPECT_EQ(http(again.port(), "GET", "/api/v1/health", "", "").json()["active_run"], nullptr);
}

TEST(Daemon, CascadePlanIsSmoothedAndSpeedProfiled) {
  TempDir d;
  Daemon dm(d.path, test_config(d.path));
  const auto port = dm.port();
  auto sc = http(port, "POST", "/api/v1/scenarios", dock_scenario(45.0).dump());
  ASSERT_EQ(sc.status, 201) << sc.body;
  auto pl = http(port, "POST", "/api/v1/plans",
                 json{{"scenario_id", sc.json()["id"]},
                      {"planner", "cascade"},
                      {"budget_s", 8},
                      {"start", {{"beta", 0.1}, {"delta", 0.1}, {"x", 45.0}, {"y", 12.0}}}}
                     .dump());
  ASSERT_EQ(pl.status, 202) << pl.body;
  EXPECT_EQ(pl.json()["planner"], "cascade");
  json p = wait_plan(port, pl.json()["id"]);
  ASSERT_EQ(p["status"], "succeeded") << p.dump();
  EXPECT_EQ(p["outcome"], "solved");
  EXPECT_TRUE(p["stats"]["selector"].is_object());
  const json& last = p["plan"]["maneuvers"].back()["samples"].back();
  EXPECT_NEAR(last["x_trailer"].get<double>(), 20.0, 0.05);
  EXPECT_NEAR(last["y_trailer"].get<double>(), 10.0, 0.05);
  expect_speed_profiled(p["plan"]);
  std::cout << "[figures] cascade plan by " << p["plan"]["planner"] << ": "
            << p["plan"]["maneuvers"].size() << " maneuvers, " << p["stats"]["length_m"] << " m, "
            << p["stats"]["duration_s"] << " s, smoothing " << p["stats"]["smoothing"]
            << ", planned in " << p["stats"]["elapsed_ms"] << " ms\n";
}

TEST(Daemon, VehicleSetThroughTheApiSurvivesARestart) {
  TempDir d;
  json v;
  {
    Daemon dm(d.path, test_config(d.path));
    v = http(dm.port(), "GET", "/api/v1/vehicle").json();
    EXPECT_EQ(v["L1"], 9.0);
    v["L1"] = 10.5;
    v["trailer"]["length"] = 14.2;
    auto put = http(dm.port(), "PUT", "/api/v1/vehicle", v.dump());
    ASSERT_EQ(put.status, 200) << put.body;
    // A rejected change is not stored either.
    json bad = v;
    bad["H"] = 20.0;
    EXPECT_EQ(http(dm.port(), "PUT", "/api/v1/vehicle", bad.dump()).status, 422);
    dm.signal(SIGTERM);
    ASSERT_EQ(dm.wait(20s), 0) << dm.log();
  }
  // Same database, same configuration file (which still says L1 = 9).
  Daemon again(d.path, test_config(d.path));
  const auto port = again.port();
  EXPECT_EQ(http(port, "GET", "/api/v1/vehicle").json(), v);
  // And it is the vehicle plans are made for.
  const std::string pid = direct_plan(port, 30.0);
  json p = http(port, "GET", "/api/v1/plans/" + pid).json();
  EXPECT_EQ(p["plan"]["vehicle"]["L1"], 10.5);
}

// Issue 14 item 7 over the socket: a known path with a method it does not serve is 405 with
// Allow (HEAD and OPTIONS: RouterTest).
TEST_P(DaemonApi, MethodsAPathDoesNotServeAre405WithAllow) {
  TempDir d;
  Daemon dm(d.path, config(d.path));
  const auto port = dm.port();
  struct Case {
    const char* method;
    const char* target;
    const char* allow;
  };
  for (const Case& c :
       {Case{"DELETE", "/api/v1/runs", "GET, HEAD, POST"},
        Case{"PUT", "/api/v1/health", "GET, HEAD"}, Case{"GET", "/api/v1/emergency-stop", "POST"},
        Case{"GET", "/api/v1/emergency-stop/reset", "POST"},
        Case{"POST", "/api/v1/scenarios/sc-x", "GET, HEAD, PUT, DELETE"},
        Case{"PATCH", "/api/v1/vehicle", "GET, HEAD, PUT"}}) {
    auto r = http(port, c.method, c.target, "", kOperator);
    EXPECT_EQ(r.status, 405) << c.method << " " << c.target << ": " << r.body;
    EXPECT_EQ(r.headers["Allow"], c.allow) << c.method << " " << c.target;
    EXPECT_EQ(r.json()["error"], "method_not_allowed");
  }
  EXPECT_EQ(http(port, "DELETE", "/api/v1/nothing-here").status, 404);
  // Nothing was done by any of them: no run, the daemon serves on.
  EXPECT_EQ(http(port, "GET", "/api/v1/runs").json()["runs"].size(), 0u);
}

// A scenario that plans refer to is not deleted: runs of those plans are guarded and replanned in
// the stored scenario as it is now (a crate added after planning stops the run, see
// APredictedContactStopsTheTruckBeforeTheZone), so the plans cannot do without it.
TEST(Daemon, AScenarioThatPlansReferToIsNotDeleted) {
  TempDir d;
  Daemon dm(d.path, test_config(d.path));
  const auto port = dm.port();
  const std::string pid = direct_plan(port, 30.0);
  const std::string sid = http(port, "GET", "/api/v1/plans/" + pid).json()["scenario_id"];
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  ASSERT_EQ(run.status, 201) << run.body;
  wait_run_end(port, run.json()["id"], 30s);
  auto pl =
      http(port, "POST", "/api/v1/plans", json{{"scenario_id", sid}, {"planner", "direct"}}.dump());
  ASSERT_EQ(pl.status, 202) << pl.body;
  wait_plan(port, pl.json()["id"]);

  auto del = http(port, "DELETE", "/api/v1/scenarios/" + sid);
  EXPECT_EQ(del.status, 409) << del.body;
  const json e = del.json();
  EXPECT_EQ(e["error"], "scenario_in_use");
  EXPECT_EQ(e["plans"], 2);
  EXPECT_EQ(e["runs"], 1);
  EXPECT_NE(e["message"].get<std::string>().find("2 plans and 1 run"), std::string::npos)
      << e.dump();
  // Still there and still runnable.
  EXPECT_EQ(http(port, "GET", "/api/v1/scenarios/" + sid).status, 200);
  auto again = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  EXPECT_EQ(again.status, 201) << again.body;
  wait_run_end(port, again.json()["id"], 30s);
  // A scenario no plan names is deleted as before.
  auto free = http(port, "POST", "/api/v1/scenarios", dock_scenario(40.0).dump());
  ASSERT_EQ(free.status, 201);
  EXPECT_EQ(
      http(port, "DELETE", "/api/v1/scenarios/" + free.json()["id"].get<std::string>()).status,
      204);
}
