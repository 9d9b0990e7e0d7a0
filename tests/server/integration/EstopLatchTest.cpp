// The latching emergency stop (issue 14 item 5) on the real dockpilotd over loopback: an
// emergency stop refuses runs and resumes until an operator resets it, the reset starts nothing,
// and the latch outlives the daemon.
#include <gtest/gtest.h>

#include <signal.h>

#include <thread>

#include "Harness.hpp"

using namespace dockpilot::it;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

json health(unsigned short port) {
  return http(port, "GET", "/api/v1/health", "", "").json();
}

std::size_t run_count(unsigned short port) {
  return http(port, "GET", "/api/v1/runs?limit=1000").json()["runs"].size();
}

// A new plan from where the truck stands after `rid` (what the HMI's Resume does): the run's
// last stored sample is the start, in the plan's scenario.
std::string plan_from_stop(unsigned short port, const std::string& pid, const std::string& rid) {
  const json plan = http(port, "GET", "/api/v1/plans/" + pid).json();
  const json tel = http(port, "GET", "/api/v1/runs/" + rid + "/telemetry?limit=10000").json();
  EXPECT_FALSE(tel["samples"].empty());
  const json& s = tel["samples"].back();
  auto pl = http(port, "POST", "/api/v1/plans",
                 json{{"scenario_id", plan["scenario_id"]},
                      {"planner", "direct"},
                      {"start",
                       {{"beta", s["beta"]},
                        {"delta", s["delta"]},
                        {"x", s["x_trailer"]},
                        {"y", s["y_trailer"]}}}}
                     .dump());
  EXPECT_EQ(pl.status, 202) << pl.body;
  const std::string id = pl.json()["id"];
  EXPECT_EQ(wait_plan(port, id)["status"], "succeeded");
  return id;
}

}  // namespace

TEST(EstopLatch, RefusesRunsAndResumesUntilAnOperatorResetsIt) {
  TempDir d;
  Daemon dm(d.path, test_config(d.path));
  const auto port = dm.port();
  EXPECT_EQ(health(port)["emergency_stop"]["latched"], false);
  const std::string pid = direct_plan(port, 60.0);
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  ASSERT_EQ(run.status, 201) << run.body;
  const std::string rid = run.json()["id"];
  wait_run(port, rid, 10s, [](const json& r) {
    return r["live"].is_object() && r["live"]["t"].get<double>() > 1.0;
  });

  auto stop = http(port, "POST", "/api/v1/emergency-stop", "", kViewer);
  ASSERT_EQ(stop.status, 202) << stop.body;
  EXPECT_EQ(stop.json()["emergency_stop"]["latched"], true);
  // While the truck still brakes the reset is refused (the run has not ended yet).
  auto early = http(port, "POST", "/api/v1/emergency-stop/reset");
  EXPECT_EQ(early.status, 409) << early.body;
  EXPECT_TRUE(early.json()["error"] == "run_active" || early.json()["error"] == "truck_moving")
      << early.body;
  EXPECT_EQ(wait_run_end(port, rid, 10s)["status"], "emergency_stopped");

  const json h = health(port);
  ASSERT_EQ(h["emergency_stop"]["latched"], true) << h.dump();
  EXPECT_EQ(h["emergency_stop"]["source"], "api");
  EXPECT_EQ(h["emergency_stop"]["by"], "view");
  EXPECT_NE(h["emergency_stop"]["reason"].get<std::string>().find(rid), std::string::npos);
  EXPECT_FALSE(h["emergency_stop"]["at"].get<std::string>().empty());

  // A new run of the same plan, and a resume (a plan from where the truck stands): 409 with the
  // latch, and no run stored.
  const std::size_t runs = run_count(port);
  auto again = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  EXPECT_EQ(again.status, 409);
  EXPECT_EQ(again.json()["error"], "emergency_stop_latched");
  EXPECT_EQ(again.json()["emergency_stop"]["source"], "api");
  EXPECT_NE(again.json()["message"].get<std::string>().find("/api/v1/emergency-stop/reset"),
            std::string::npos);
  const std::string resumed = plan_from_stop(port, pid, rid);
  auto resume = http(port, "POST", "/api/v1/runs", json{{"plan_id", resumed}}.dump());
  EXPECT_EQ(resume.status, 409);
  EXPECT_EQ(resume.json()["error"], "emergency_stop_latched");
  EXPECT_EQ(run_count(port), runs);

  // A viewer may stop, not reset; no token, no reset.
  auto viewer = http(port, "POST", "/api/v1/emergency-stop/reset", "", kViewer);
  EXPECT_EQ(viewer.status, 403) << viewer.body;
  EXPECT_EQ(http(port, "POST", "/api/v1/emergency-stop/reset", "", "").status, 401);
  EXPECT_EQ(health(port)["emergency_stop"]["latched"], true);

  auto reset = http(port, "POST", "/api/v1/emergency-stop/reset");
  ASSERT_EQ(reset.status, 200) << reset.body;
  EXPECT_EQ(reset.json()["emergency_stop"]["latched"], false);
  EXPECT_EQ(reset.json()["was"]["source"], "api");
  EXPECT_EQ(reset.json()["reset_by"], "op");
  // The reset starts nothing.
  EXPECT_EQ(health(port)["active_run"], nullptr);
  EXPECT_EQ(run_count(port), runs);
  EXPECT_EQ(health(port)["emergency_stop"]["latched"], false);
  auto twice = http(port, "POST", "/api/v1/emergency-stop/reset");
  EXPECT_EQ(twice.status, 409);
  EXPECT_EQ(twice.json()["error"], "not_latched");
  // The event log has the latch and the reset.
  const std::string events = http(port, "GET", "/api/v1/events?limit=50").body;
  EXPECT_NE(events.find("emergency_stop_latched"), std::string::npos) << events;
  EXPECT_NE(events.find("emergency_stop_reset"), std::string::npos) << events;

  auto after = http(port, "POST", "/api/v1/runs", json{{"plan_id", resumed}}.dump());
  ASSERT_EQ(after.status, 201) << after.body;
  EXPECT_EQ(
      http(port, "POST", "/api/v1/runs/" + after.json()["id"].get<std::string>() + "/stop").status,
      202);
  wait_run_end(port, after.json()["id"], 10s);
}

TEST(EstopLatch, SurvivesARestartOnTheSameDatabase) {
  TempDir d;
  std::string pid;
  {
    Daemon dm(d.path, test_config(d.path));
    pid = direct_plan(dm.port(), 30.0);
    ASSERT_EQ(http(dm.port(), "POST", "/api/v1/emergency-stop", "", kViewer).status, 202);
    // Killed, not stopped: the latch was stored before the answer, not at shutdown.
    dm.signal(SIGKILL);
    EXPECT_EQ(dm.wait(10s), 128 + SIGKILL);
  }
  {
    Daemon dm(d.path, test_config(d.path));
    const json h = health(dm.port());
    EXPECT_EQ(h["emergency_stop"]["latched"], true) << h.dump();
    EXPECT_EQ(h["emergency_stop"]["source"], "api");
    auto run = http(dm.port(), "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
    EXPECT_EQ(run.status, 409) << run.body;
    EXPECT_EQ(run.json()["error"], "emergency_stop_latched");
    // The telemetry the HMI reads says so too.
    WsClient ws(dm.port(), "/api/v1/telemetry", std::string("Bearer ") + kViewer);
    bool seen = false;
    for (int i = 0; i < 20 && !seen; ++i) {
      auto m = ws.read(2s);
      ASSERT_TRUE(m);
      json j = json::parse(m->data);
      if (j["type"] == "telemetry") {
        EXPECT_EQ(j["emergency_stop"]["latched"], true) << j.dump();
        seen = true;
      }
    }
    EXPECT_TRUE(seen);
    ASSERT_EQ(http(dm.port(), "POST", "/api/v1/emergency-stop/reset").status, 200);
    dm.signal(SIGTERM);
    EXPECT_EQ(dm.wait(20s), 0) << dm.log();
  }
  // The reset is stored as well.
  Daemon dm(d.path, test_config(d.path));
  EXPECT_EQ(health(dm.port())["emergency_stop"]["latched"], false);
  auto run = http(dm.port(), "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  EXPECT_EQ(run.status, 201) << run.body;
}
