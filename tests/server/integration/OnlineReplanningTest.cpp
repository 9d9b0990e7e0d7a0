// Online replanning in the real dockpilotd (issue 6 dynamic objects, issue 7 "predicted
// collision"): runs on the simulated truck, moving objects pushed over HTTP, verdicts seen on
// the WebSocket and in the store.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <iostream>
#include <mutex>
#include <thread>

#include "Eventually.hpp"
#include "Harness.hpp"

using namespace dockpilot::it;
using nlohmann::json;
using namespace std::chrono_literals;
using clock_type = std::chrono::steady_clock;

namespace {

// Slot A at (20, 10) facing +x: the direct plan reverses the trailer straight along y = 10 from
// x = start_x to x = 20. The trailer's rear is 3.1 m behind its axle (rear_overhang).
constexpr double kRearOverhang = 3.1;

// Every WebSocket message with its arrival time, read on a thread of its own.
struct WsRecorder {
  struct Item {
    clock_type::time_point at;
    json msg;
  };
  explicit WsRecorder(unsigned short port)
      : ws(port, "/api/v1/telemetry", std::string("Bearer ") + kViewer) {
    reader = std::thread([this] {
      while (!quit) {
        auto m = ws.read(200ms);
        if (!m) continue;
        json j = json::parse(m->data, nullptr, false);
        std::lock_guard lock(mutex);
        items.push_back({clock_type::now(), std::move(j)});
      }
    });
  }
  ~WsRecorder() {
    quit = true;
    reader.join();
  }
  std::vector<Item> snapshot() {
    std::lock_guard lock(mutex);
    return items;
  }
  std::vector<json> events(const std::string& action) {
    std::vector<json> out;
    for (const auto& i : snapshot())
      if (i.msg.value("kind", "") == "replanning" && i.msg.value("action", "") == action)
        out.push_back(i.msg);
    return out;
  }
  WsClient ws;
  std::atomic<bool> quit{false};
  std::mutex mutex;
  std::vector<Item> items;
  std::thread reader;
};

json run_get(unsigned short port, const std::string& id) {
  return http(port, "GET", "/api/v1/runs/" + id).json();
}

json pose(double x, double y, double yaw = 0.0) {
  return {{"x", x}, {"y", y}, {"yaw", yaw}};
}

// A pedestrian walking across the lane y = 10 at x = cross_x: from y0 at t = 0 at `speed` [m/s]
// for `duration` s (then held at the end of its prediction).
json crossing_pedestrian(const std::string& id, double cross_x, double y0, double speed,
                         double duration) {
  json pred = json::array();
  for (double t = 0.0; t <= duration + 1e-9; t += 0.5)
    pred.push_back({{"t", t}, {"pose", pose(cross_x, y0 + speed * t, M_PI / 2)}});
  return {{"id", id},
          {"type", "pedestrian"},
          {"length", 0.5},
          {"width", 0.5},
          {"pose", pose(cross_x, y0, M_PI / 2)},
          {"prediction", pred}};
}

std::vector<json> stored_telemetry(unsigned short port, const std::string& id) {
  std::vector<json> out;
  std::int64_t from = 0;
  for (;;) {
    json page =
        http(port, "GET",
             "/api/v1/runs/" + id + "/telemetry?from_seq=" + std::to_string(from) + "&limit=10000")
            .json();
    for (const auto& s : page["samples"]) out.push_back(s);
    if (page["next_seq"].is_null()) break;
    from = page["next_seq"];
  }
  return out;
}

bool has_event(unsigned short port, const std::string& run, const std::string& kind,
               const std::string& text) {
  const json events = http(port, "GET", "/api/v1/events?limit=1000").json();
  for (const auto& e : events["events"])
    if (e["run_id"] == run && e["kind"] == kind &&
        e["message"].get<std::string>().find(text) != std::string::npos)
      return true;
  return false;
}

}  // namespace

// (a) A pedestrian predicted to cross the lane ahead of the reversing truck: the truck stops
// before the pedestrian's zone, the run is paused with the reason (store, live view, WebSocket),
// then resumes by itself once the prediction has the pedestrian beyond the lane, and parks
// within the criteria of 5.1.
TEST(OnlineReplanning, StopsForAPredictedCrossingThenResumesAndParks) {
  TempDir d;
  Daemon dm(d.path, test_config(d.path));
  const auto port = dm.port();
  const std::string pid = direct_plan(port, 42.0);
  WsRecorder ws(port);
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  ASSERT_EQ(run.status, 201) << run.body;
  const std::string rid = run.json()["id"];
  // Under way (reversing at cruise speed) before the push.
  json moving = wait_run(port, rid, 30s, [](const json& r) {
    return !r["live"].is_null() && r["live"]["state"] == "driving" && r["live"]["t"] > 4.0;
  });
  ASSERT_EQ(moving["live"]["state"], "driving") << moving.dump();

  // Crosses x = 27 from y = 1 at 0.8 m/s: in the lane (y 8.7..11.3 + 1.5 m zone) from about
  // t = 7 s to t = 15 s; the truck, ~10 m away at 0.8 m/s, would be there then.
  const double cross_x = 27.0;
  const auto pushed_at = clock_type::now();
  auto push =
      http(port, "POST", "/api/v1/dynamic-objects",
           json{{"objects", {crossing_pedestrian("ped-1", cross_x, 1.0, 0.8, 24.0)}}}.dump());
  ASSERT_EQ(push.status, 202) << push.body;
  EXPECT_EQ(push.json()["replanner"], "active");
  EXPECT_EQ(push.json()["run_id"], rid);

  // Paused with the reason while the truck stands.
  json paused = wait_run(port, rid, 20s, [](const json& r) {
    return !r["live"].is_null() && r["live"]["state"] == "paused" && !r["live"]["paused"].is_null();
  });
  ASSERT_FALSE(paused["live"].is_null()) << paused.dump();
  ASSERT_EQ(paused["live"]["state"], "paused") << paused.dump();
  EXPECT_NE(paused["live"]["paused"].get<std::string>().find("ped-1"), std::string::npos);
  EXPECT_EQ(paused["status"], "active");

  json end = wait_run_end(port, rid, 90s);
  if (end["status"] != "parked") {
    int k = 0;
    for (const auto& s : stored_telemetry(port, rid))
      if (k++ % 50 == 0) std::cerr << s.dump() << "\n";
    std::cerr << http(port, "GET", "/api/v1/events?limit=50").body << "\n";
  }
  ASSERT_EQ(end["status"], "parked") << end.dump();
  EXPECT_TRUE(end["metrics"]["success"]) << end["metrics"].dump();
  const json& online = end["metrics"]["online"];
  EXPECT_GE(online["stops"], 1) << online.dump();
  EXPECT_GE(online["resumes"], 1) << online.dump();
  EXPECT_EQ(online["emergency_stops"], 0) << online.dump();
  EXPECT_NE(online["first_stop"].get<std::string>().find("ped-1"), std::string::npos);
  EXPECT_GT(online["paused_s"], 1.0);
  // 10 Hz over the run (~35 s), each bounded by the period.
  EXPECT_GT(online["verdicts"], 200);

  // The WebSocket showed the stop (with the object) and the resumption, in that order.
  const auto items = ws.snapshot();
  clock_type::time_point stop_event_at{}, resume_event_at{}, standstill_at{};
  for (const auto& i : items) {
    if (i.msg.value("kind", "") == "replanning") {
      EXPECT_EQ(i.msg["run_id"], rid);
      if (i.msg["action"] == "smooth_stop" && stop_event_at == clock_type::time_point{}) {
        stop_event_at = i.at;
        EXPECT_EQ(i.msg["object"], "ped-1");
      }
      if (i.msg["action"] == "resumed" && stop_event_at != clock_type::time_point{})
        resume_event_at = i.at;
    }
    if (i.msg.value("type", "") == "telemetry" && stop_event_at != clock_type::time_point{} &&
        standstill_at == clock_type::time_point{} && i.msg["state"]["state"] == "paused" &&
        std::abs(i.msg["state"]["v"].get<double>()) < 0.005)
      standstill_at = i.at;
  }
  ASSERT_NE(stop_event_at, clock_type::time_point{}) << "no smooth_stop event on the WebSocket";
  ASSERT_NE(standstill_at, clock_type::time_point{}) << "no standstill while paused";
  ASSERT_NE(resume_event_at, clock_type::time_point{}) << "no resumed event on the WebSocket";
  EXPECT_LT(stop_event_at, resume_event_at);
  EXPECT_TRUE(has_event(port, rid, "replanning", "ped-1"));
  EXPECT_TRUE(has_event(port, rid, "replanning", "resum"));

  // Where it stood: the trailer's rear stayed outside the pedestrian's path and zone (1.5 m
  // around a 0.5 m body), with the standing truck's speed zero for a while.
  const auto samples = stored_telemetry(port, rid);
  double stand_x = 0.0;
  int standing = 0;
  for (const auto& s : samples)
    if (s["state"] == "paused" && std::abs(s["v"].get<double>()) < 0.005) {
      if (standing++ == 0) stand_x = s["x_trailer"];
    }
  ASSERT_GT(standing, 100) << "stood less than one second";
  const double rear = stand_x - kRearOverhang;
  const double kept = rear - (cross_x + 0.25);
  EXPECT_GT(kept, 1.5) << "the trailer's rear entered the pedestrian's zone";
  std::printf(
      "[online] push -> smooth_stop event %.0f ms, push -> standstill %.2f s, trailer rear "
      "%.2f m from the pedestrian's path (zone 1.5 m), paused %.1f s, then parked: ef_lat "
      "%.3f m, mo_lat %.3f m; %d replanner verdicts, update mean %.1f ms, max %.1f ms\n",
      std::chrono::duration<double, std::milli>(stop_event_at - pushed_at).count(),
      std::chrono::duration<double>(standstill_at - pushed_at).count(), kept,
      online["paused_s"].get<double>(), end["metrics"]["ef_lat_m"].get<double>(),
      end["metrics"]["mo_lat_m"].get<double>(), online["verdicts"].get<int>(),
      online["update_ms_mean"].get<double>(), online["update_ms_max"].get<double>());
}

// (a') An object standing in the lane without a prediction: the truck stands until the object
// is deleted, then resumes and parks.
TEST(OnlineReplanning, HoldsForAStandingObjectUntilItIsDeleted) {
  TempDir d;
  Daemon dm(d.path, test_config(d.path));
  const auto port = dm.port();
  const std::string pid = direct_plan(port, 36.0);
  json box{{"id", "crate"},
           {"type", "generic"},
           {"length", 1.0},
           {"width", 1.0},
           {"pose", pose(24.0, 10.0)}};
  ASSERT_EQ(http(port, "POST", "/api/v1/dynamic-objects", json{{"objects", {box}}}.dump()).status,
            202);
  WsRecorder ws(port);
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  ASSERT_EQ(run.status, 201) << run.body;
  const std::string rid = run.json()["id"];
  // It must stand (paused) for 3 s in a row: it does not creep on.
  json paused = wait_run(port, rid, 30s, [](const json& r) {
    return !r["live"].is_null() && r["live"]["state"] == "paused";
  });
  ASSERT_EQ(paused["live"]["state"], "paused") << paused.dump();
  std::this_thread::sleep_for(3s);  // under test: it stands for 3 s (no wait for a condition)
  json still = run_get(port, rid);
  EXPECT_EQ(still["status"], "active");
  EXPECT_EQ(still["live"]["state"], "paused");
  EXPECT_NE(still["live"]["paused"].get<std::string>().find("crate"), std::string::npos);
  EXPECT_EQ(http(port, "DELETE", "/api/v1/dynamic-objects/nothing").status, 404);
  EXPECT_EQ(http(port, "DELETE", "/api/v1/dynamic-objects/crate", "", kViewer).status, 403);
  EXPECT_EQ(http(port, "DELETE", "/api/v1/dynamic-objects/crate").status, 204);
  EXPECT_TRUE(http(port, "GET", "/api/v1/dynamic-objects").json()["objects"].empty());
  json end = wait_run_end(port, rid, 90s);
  ASSERT_EQ(end["status"], "parked") << end.dump();
  EXPECT_TRUE(end["metrics"]["success"]) << end["metrics"].dump();
  EXPECT_FALSE(ws.events("resumed").empty());
  // Never closer to the crate than its zone (0.3 m generic + 1.0 m unpredicted extra).
  double min_rear = 1e9;
  bool after_delete_moved = false;
  for (const auto& s : stored_telemetry(port, rid)) {
    if (s["state"] == "paused") min_rear = std::min(min_rear, s["x_trailer"].get<double>());
    after_delete_moved = after_delete_moved || s["x_trailer"].get<double>() < 21.0;
  }
  EXPECT_GT(min_rear - kRearOverhang - 24.5, 1.3);
  EXPECT_TRUE(after_delete_moved);
}

// (a'') An object appearing just behind the reversing trailer, too close for a smooth stop: an
// emergency stop (3 m/s^2) before its body, held until the object is deleted, then parked.
TEST(OnlineReplanning, EmergencyStopForAnObjectTooCloseForASmoothStop) {
  TempDir d;
  Daemon dm(d.path, test_config(d.path));
  const auto port = dm.port();
  const std::string pid = direct_plan(port, 38.0);
  WsRecorder ws(port);
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  ASSERT_EQ(run.status, 201) << run.body;
  const std::string rid = run.json()["id"];
  // At cruise speed, with the trailer's rear near x = 31.
  double x_trailer = 0.0, v = 0.0;
  dockpilot::test::eventually(
      [&] {
        const auto items = ws.snapshot();
        for (auto it = items.rbegin(); it != items.rend(); ++it)
          if (it->msg.value("type", "") == "telemetry" && it->msg["run_id"] == rid) {
            x_trailer = it->msg["state"]["x_trailer"];
            v = it->msg["state"]["v"];
            break;
          }
        return x_trailer > 0.0 && x_trailer < 34.0 + kRearOverhang && v < -0.7;
      },
      30s);
  ASSERT_LT(v, -0.7);
  // A crate standing (no prediction: generic 0.3 m + unpredicted 1.0 m zone) whose zone begins
  // ~1 m behind the rear, allowing for 0.2 s of travel since the sample.
  const double rear = x_trailer - kRearOverhang - 0.8 * 0.2;
  const double crate_x = rear - 1.0 - 1.3 - 0.5;
  json crate{{"id", "crate"},
             {"type", "generic"},
             {"length", 1.0},
             {"width", 1.0},
             {"pose", pose(crate_x, 10.0)}};
  ASSERT_EQ(http(port, "POST", "/api/v1/dynamic-objects", json{{"objects", {crate}}}.dump()).status,
            202);
  json paused = wait_run(port, rid, 10s, [](const json& r) {
    return !r["live"].is_null() && r["live"]["state"] == "paused";
  });
  ASSERT_EQ(paused["live"]["state"], "paused") << paused.dump();
  // Under test: it is held (paused) with the crate there for 2 s before the crate goes.
  std::this_thread::sleep_for(2s);
  const auto stops = ws.events("emergency_stop");
  ASSERT_FALSE(stops.empty()) << "no emergency_stop event";
  EXPECT_EQ(stops.front()["object"], "crate");
  ASSERT_EQ(http(port, "DELETE", "/api/v1/dynamic-objects/crate").status, 204);
  json end = wait_run_end(port, rid, 90s);
  ASSERT_EQ(end["status"], "parked") << end.dump();
  EXPECT_GE(end["metrics"]["online"]["emergency_stops"], 1);
  // Stood still before the crate's body (it may have entered the zone: that is what an
  // emergency stop is for).
  double stand_rear = 1e9;
  for (const auto& s : stored_telemetry(port, rid))
    if (s["state"] == "paused" && std::abs(s["v"].get<double>()) < 0.005) {
      stand_rear = s["x_trailer"].get<double>() - kRearOverhang;
      break;
    }
  ASSERT_LT(stand_rear, 1e8) << "no standstill";
  EXPECT_GT(stand_rear - (crate_x + 0.5), 0.3);
  std::printf(
      "[online] emergency stop: trailer rear stood %.2f m from the crate's body (zone "
      "1.3 m)\n",
      stand_rear - (crate_x + 0.5));
}

// (b) Objects that never come near the lane (walking parallel 12 m away, one crossing behind
// the truck's start) do not stop the run.
TEST(OnlineReplanning, ObjectsAwayFromThePathDoNotStopTheRun) {
  TempDir d;
  Daemon dm(d.path, test_config(d.path));
  const auto port = dm.port();
  const std::string pid = direct_plan(port, 30.0);
  WsRecorder ws(port);
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  ASSERT_EQ(run.status, 201) << run.body;
  const std::string rid = run.json()["id"];
  json walker = crossing_pedestrian("walker", 25.0, 22.0, 0.0, 10.0);
  walker["prediction"] = json::array(
      {{{"t", 0.0}, {"pose", pose(10.0, 22.0)}}, {{"t", 30.0}, {"pose", pose(40.0, 22.0)}}});
  walker["pose"] = pose(10.0, 22.0);
  json behind = crossing_pedestrian("behind", 60.0, 1.0, 1.0, 20.0);
  ASSERT_EQ(
      http(port, "POST", "/api/v1/dynamic-objects", json{{"objects", {walker, behind}}}.dump())
          .status,
      202);
  json end = wait_run_end(port, rid, 90s);
  ASSERT_EQ(end["status"], "parked") << end.dump();
  EXPECT_TRUE(end["metrics"]["success"]);
  EXPECT_EQ(end["metrics"]["online"]["stops"], 0) << end["metrics"].dump();
  EXPECT_TRUE(ws.events("smooth_stop").empty());
  EXPECT_TRUE(ws.events("emergency_stop").empty());
  for (const auto& s : stored_telemetry(port, rid)) ASSERT_NE(s["state"], "paused");
}

// (c) Bad object input: 422 naming the field, and nothing of it stored or handed on.
TEST(OnlineReplanning, BadObjectsAreRefusedNamingTheFieldAndNothingIsStored) {
  TempDir d;
  Daemon dm(d.path, test_config(d.path));
  const auto port = dm.port();
  json good = crossing_pedestrian("ped-1", 27.0, 1.0, 0.8, 5.0);
  ASSERT_EQ(http(port, "POST", "/api/v1/dynamic-objects", json{{"objects", {good}}}.dump()).status,
            202);
  const json before = http(port, "GET", "/api/v1/dynamic-objects").json();
  auto refused = [&](json objects, const std::string& pointer) {
    auto r = http(port, "POST", "/api/v1/dynamic-objects", json{{"objects", objects}}.dump());
    EXPECT_EQ(r.status, 422) << r.body;
    EXPECT_EQ(r.json()["pointer"], pointer) << r.body;
    EXPECT_FALSE(r.json()["message"].get<std::string>().empty());
  };
  json bad = good;
  bad["prediction"][3]["t"] = 0.5;  // not after t[2] = 1.0
  refused({bad}, "/objects/0/prediction/3/t");
  bad = good;
  bad.erase("width");
  refused({good, bad}, "/objects/1");
  bad = good;
  bad["length"] = -1.0;
  refused({bad}, "/objects/0/length");
  bad = good;
  bad["expires_s"] = 0.0;
  refused({bad}, "/objects/0/expires_s");
  refused({good, good}, "/objects/1/id");
  auto nonfinite = http(port, "POST", "/api/v1/dynamic-objects",
                        R"({"objects":[{"id":"x","type":"car","length":4,"width":2,)"
                        R"("pose":{"x":1e999,"y":0,"yaw":0}}]})");
  EXPECT_EQ(nonfinite.status, 422) << nonfinite.body;
  EXPECT_EQ(nonfinite.json()["pointer"], "/objects/0/pose/x");
  EXPECT_EQ(http(port, "POST", "/api/v1/dynamic-objects", json{{"objects", {good}}}.dump(), kViewer)
                .status,
            403);
  EXPECT_EQ(http(port, "GET", "/api/v1/dynamic-objects").json(), before);
}
