// dockpilotd driving the real dockpilot-trucksim over the AF_UNIX datagram CAN transport: a full
// parking run, each injected fault, the emergency stop. Figures (fault-to-stop times, control-loop
// jitter, run metrics) are printed with "[figures]"; the assertions on times are loose sanity
// bounds, not timing targets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>
#include <thread>

#include "Eventually.hpp"
#include "Harness.hpp"
#include "TruckSimProcess.hpp"
#include "can/AliveCounterTracker.hpp"
#include "can/CandumpLog.hpp"
#include "can/FrameCodec.hpp"

using namespace dockpilot::it;
using namespace dockpilot::can;
using dockpilot::test::eventually;
using dockpilot::test::eventually_value;
using dockpilot::testsupport::slurp;
using dockpilot::testsupport::TruckSimProcess;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

// Scenario start (trailer-axle form) shared by the trucksim and the scenario.
struct Start {
  double beta, delta, x, y;
};

std::filesystem::path truck_candump(const std::filesystem::path& dir) {
  return dir / "truck.candump";
}

/// The lagged truck (steering lag and dead time, PlantOptions::lagged()) at `s` on the bus in
/// `dir`, with its own candump log.
std::unique_ptr<TruckSimProcess> start_truck(const std::filesystem::path& dir, const Start& s) {
  char init[160];
  std::snprintf(init, sizeof init, "%.9f,%.9f,%.9f,%.9f", s.beta, s.delta, s.x, s.y);
  return std::make_unique<TruckSimProcess>(
      dir, std::vector<std::string>{"--candump", truck_candump(dir).string(), "--plant", "lagged",
                                    "--realtime-priority", "20", "--initial-state", init});
}

json can_config(const std::filesystem::path& dir) {
  json c = test_config(dir);
  c["can"] = {{"transport", "unix"},
              {"local", TruckSimProcess::peer_socket(dir).string()},
              {"remote", TruckSimProcess::bus_socket(dir).string()},
              {"interface", "dpbus0"}};
  return c;
}

// A straight reverse of 14 m into a slot (the direct planner): the fault runs.
constexpr Start kLineStart{0.0, 0.0, 34.0, 10.0};
json line_scenario() {
  return {{"format_version", 1},
          {"name", "can-line"},
          {"workspace", {{"x_min", -10.0}, {"y_min", -20.0}, {"x_max", 90.0}, {"y_max", 40.0}}},
          {"initial",
           {{"beta", kLineStart.beta},
            {"delta", kLineStart.delta},
            {"x", kLineStart.x},
            {"y", kLineStart.y}}},
          {"slots",
           {{{"id", "A"},
             {"pose", {{"x", 20.0}, {"y", 10.0}, {"yaw", 0.0}}},
             {"width", 3.5},
             {"depth", 18.0}}}},
          {"target_slot", "A"}};
}

json health(unsigned short port) {
  return http(port, "GET", "/api/v1/health", "", "").json();
}

bool wait_truck_ready(unsigned short port, std::chrono::seconds timeout) {
  return eventually(
      [&] {
        const json h = health(port);
        return h["truck_state"]["ready"] == true && h["truck_state"]["fault"].is_null();
      },
      timeout, 20ms);
}

/// Health once the truck's feedback is fresh again (no "feedback older than" fault; up to 10 s).
json wait_feedback_fresh(unsigned short port) {
  return eventually_value(
      [&] { return health(port); },
      [](const json& h) {
        const json& f = h["truck_state"]["fault"];
        return f.is_null() || f.get<std::string>().find("feedback older than") == std::string::npos;
      },
      10s, 20ms);
}

/// Until the truck reverses faster than 0.3 m/s (up to 10 s).
bool wait_reversing(unsigned short port) {
  return eventually([&] { return health(port)["truck_state"]["speed"].get<double>() < -0.3; },
                    10s);
}

/// Until the truck's reported speed is zero (up to 5 s).
bool wait_standstill(unsigned short port) {
  return eventually(
      [&] { return std::abs(health(port)["truck_state"]["speed"].get<double>()) < 1e-3; }, 5s);
}

struct LogFrame {
  std::int64_t us;
  CanFrame frame;
};
std::vector<LogFrame> parse_log(const std::string& text) {
  std::vector<LogFrame> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    auto r = parse_candump(line);
    EXPECT_TRUE(r.ok()) << line << ": " << r.error;
    if (r.ok() && !r.value.error_frame) out.push_back({r.value.time_us, r.value.frame});
  }
  return out;
}

bool is_truck_frame(std::uint32_t id) {
  return id == SteeringFeedback::kId || id == VehicleFeedback::kId || id == LocalisationPose::kId ||
         id == TrailerAngle::kId;
}

// First Heartbeat the daemon sent at or after `from_us` in state Fault (the safety stop).
std::int64_t first_fault_heartbeat(const std::vector<LogFrame>& log, std::int64_t from_us) {
  for (const auto& f : log) {
    if (f.us < from_us || f.frame.id != Heartbeat::kId) continue;
    auto hb = decode<Heartbeat>(f.frame);
    if (hb.ok() && hb.value.state == DaemonState::Fault) return f.us;
  }
  return -1;
}

// The largest gap [ms] between consecutive VehicleFeedback frames of a candump log: in the truck's
// own log when it sent them, in the daemon's when they arrived; frames from `from_us` on (both
// logs are stamped by the same system clock).
double largest_feedback_gap_ms(const std::vector<LogFrame>& log, std::int64_t from_us = 0) {
  std::int64_t prev = -1, gap = 0;
  for (const auto& f : log) {
    if (f.frame.id != VehicleFeedback::kId || f.us < from_us) continue;
    if (prev >= 0) gap = std::max(gap, f.us - prev);
    prev = f.us;
  }
  return static_cast<double>(gap) / 1e3;
}

// "late periods N" from the trucksim's summary (written when it exits): periods its bus loop
// woke up too late for and caught up on.
std::string trucksim_late_periods(const std::string& log) {
  const auto at = log.find("late periods ");
  if (at == std::string::npos) return "?";
  return log.substr(at + 13, log.find(',', at) - at - 13);
}

void print_run_figures(const std::string& what, const json& run) {
  const json& m = run["metrics"];
  const json& cl = m["control_loop"];
  std::cout << "[figures] " << what << ": status " << run["status"] << ", ef_lat " << m["ef_lat_m"]
            << " m, ef_beta " << m["ef_beta_deg"] << " deg, ef_delta " << m["ef_delta_deg"]
            << " deg, MO_lat " << m["mo_lat_m"] << " m, MAE_lat " << m["mae_lat_m"]
            << " m, IAE_lat " << m["iae_lat"] << ", duration " << m["duration_s"]
            << " s; control loop " << cl["periods"] << " periods, period p50 "
            << cl.value("period_p50_ms", -1.0) << " ms, p99 " << cl.value("period_p99_ms", -1.0)
            << " ms, max " << cl.value("period_max_ms", -1.0) << " ms (at "
            << cl.value("period_max_at_s", -1.0) << " s), jitter p99 "
            << cl.value("jitter_p99_ms", -1.0) << " ms, deadline misses " << cl["deadline_misses"]
            << ", oldest feedback " << cl.value("feedback_age_max_ms", -1.0) << " ms"
            << "\n";
}

}  // namespace

TEST(CanRun, SocketCanWithoutKernelSupportFailsAtStartNamingIt) {
  TempDir d;
  json cfg = test_config(d.path);
  cfg["can"] = {{"transport", "socketcan"}, {"interface", "vcan0"}};
  std::ofstream(d.path / "sc.json") << cfg.dump();
  auto [code, out] = run_daemon_once({"--config", (d.path / "sc.json").string()});
  EXPECT_NE(code, 0);
  EXPECT_NE(out.find("socketcan interface 'vcan0'"), std::string::npos) << out;
  cfg["can"] = {{"transport", "unix"}, {"local", (d.path / "a.sock").string()}};
  std::ofstream(d.path / "nolocal.json") << cfg.dump();
  auto [code2, out2] = run_daemon_once({"--config", (d.path / "nolocal.json").string()});
  EXPECT_EQ(code2, 2);
  EXPECT_NE(out2.find("/can/remote"), std::string::npos) << out2;
}

// A docking case of the standard set (tests/data/scenarios/standard) whose IAM plan is a forward
// maneuver out of the row and a reverse one into slot D11.
constexpr const char* kDockingCase = "docking_s1_p1_e01_c3";

json docking_scenario() {
  std::ifstream in(std::string(DOCKPILOT_SOURCE_DIR) + "/tests/data/scenarios/standard/" +
                   kDockingCase + ".json");
  return json::parse(in);
}

TEST(CanRun, ParkingRunOverTheBusMeetsTheSuccessCriteria) {
  TempDir d;
  auto dm = std::make_unique<Daemon>(d.path, can_config(d.path));
  auto port = dm->port();
  // Planned through the API as a fleet system would: the cascade planner (selector, IAM or
  // CL-RRT, the daemon's smoothing and speed profile).
  const json scenario = docking_scenario();
  const std::string pid = plan_scenario(port, scenario, "cascade", std::chrono::seconds(60));
  const json plan = http(port, "GET", "/api/v1/plans/" + pid).json();
  ASSERT_EQ(plan["outcome"], "solved") << plan.dump().substr(0, 2000);
  int forward = 0, reverse = 0;
  for (const auto& mv : plan["plan"]["maneuvers"]) {
    forward += mv["direction"] == "forward";
    reverse += mv["direction"] == "reverse";
  }
  std::cout << "[figures] " << kDockingCase << " plan by " << plan["plan"]["planner"] << ": "
            << plan["plan"]["maneuvers"].size() << " maneuvers (" << forward << " forward, "
            << reverse << " reverse), " << plan["stats"]["length_m"] << " m\n";
  ASSERT_GE(forward, 1);
  ASSERT_GE(reverse, 1);
  const json& init = scenario["initial"];
  const Start start{init["beta"].get<double>(), init["delta"].get<double>(),
                    init["x"].get<double>(), init["y"].get<double>()};

  // No truck on the bus yet: the run is refused, nothing is commanded.
  auto refused = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  EXPECT_EQ(refused.status, 409) << refused.body;
  EXPECT_NE(refused.body.find("truck_not_ready"), std::string::npos) << refused.body;

  // The daemon's side does not lose its 100 Hz on a loaded machine (SCHED_FIFO threads, locks
  // with priority inheritance, no allocation handed between them and other threads): a run it
  // stops on stale feedback although the truck kept sending fails this test. The one exception
  // is the simulated truck itself, a test fixture standing for a real truck's ECU, starved by
  // the machine for the feedback timeout: its own log then shows the gap, the daemon was right
  // to stop, and the run is repeated once with a fresh truck and daemon (reported).
  std::unique_ptr<TruckSimProcess> truck;
  std::string rid;
  json r;
  for (int attempt = 1; attempt <= 2; ++attempt) {
    truck.reset();      // the old truck off the bus before anything new is on it
    if (attempt > 1) {  // a fresh daemon too (the same database): its counters start anew
      dm.reset();
      dm = std::make_unique<Daemon>(d.path, can_config(d.path));
      port = dm->port();
    }
    truck = start_truck(d.path, start);
    ASSERT_TRUE(wait_truck_ready(port, 10s)) << health(port).dump() << truck->log() << dm->log();
    auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
    ASSERT_EQ(run.status, 201) << run.body;
    rid = run.json()["id"];
    r = wait_run_end(port, rid, 400s);
    print_run_figures(std::string("CAN parking run (") + kDockingCase + ", " +
                          std::to_string(forward + reverse) +
                          " maneuvers, lagged trucksim), attempt " + std::to_string(attempt),
                      r);
    // Where the feedback went quiet: on the truck's side (it sent nothing) or on the daemon's
    // (sent, but not received in time); the truck's log is complete once it has exited.
    truck->stop();
    auto cd_run = http(port, "GET", "/api/v1/runs/" + rid + "/candump", "", kViewer);
    const auto run_log = parse_log(cd_run.body);
    const std::int64_t run_start_us = run_log.empty() ? 0 : run_log.front().us;
    const double sent_gap =
        largest_feedback_gap_ms(parse_log(slurp(truck_candump(d.path))), run_start_us);
    std::cout << "[figures] feedback during the run: largest VehicleFeedback gap as sent by the "
              << "truck " << sent_gap << " ms, as received by the daemon "
              << largest_feedback_gap_ms(run_log)
              << " ms; oldest feedback the control loop saw while driving "
              << r["metrics"]["control_loop"].value("feedback_age_max_ms", -1.0)
              << " ms (limit 100 ms); trucksim late periods " << trucksim_late_periods(truck->log())
              << "\n";
    const bool stale_stop =
        r["status"] == "safety_stopped" &&
        r["reason"].get<std::string>().find("feedback older than") != std::string::npos;
    // 90 ms: the truck's silence, plus the up to 10 ms until the daemon's next period.
    const bool truck_starved = stale_stop && sent_gap >= 90.0;
    if (!truck_starved) break;
    std::cout << "[figures] attempt " << attempt << ": the simulated truck was starved ("
              << sent_gap << " ms without sending): " << r["reason"] << "\n";
  }
  ASSERT_EQ(r["status"], "parked") << r.dump() << "\n" << dm->log();
  const json& m = r["metrics"];
  EXPECT_LT(m["ef_lat_m"].get<double>(), 0.10);
  EXPECT_LT(m["ef_beta_deg"].get<double>(), 3.0);
  EXPECT_LT(m["ef_delta_deg"].get<double>(), 3.0);
  EXPECT_LT(m["mo_lat_m"].get<double>(), 0.4);
  EXPECT_LT(m["mae_lat_m"].get<double>(), 0.10);
  EXPECT_TRUE(m["success"].get<bool>());
  EXPECT_EQ(m["execution_status"], "completed");
  // Loose sanity bound on the period (a shared 2-core machine): the p99 within 5 periods.
  EXPECT_LT(m["control_loop"]["period_p99_ms"].get<double>(), 50.0);

  // The run's candump log: served, replayable, every command frame at 100 Hz.
  auto cd = http(port, "GET", "/api/v1/runs/" + rid + "/candump", "", kViewer);
  ASSERT_EQ(cd.status, 200) << cd.body;
  EXPECT_EQ(r["candump"], "/api/v1/runs/" + rid + "/candump");
  const auto daemon_log = parse_log(cd.body);
  std::map<std::uint32_t, int> n;
  for (const auto& f : daemon_log) ++n[f.frame.id];
  const double periods = m["control_loop"]["periods"].get<double>();
  for (std::uint32_t id : {Heartbeat::kId, SteeringCommand::kId, LongitudinalCommand::kId}) {
    EXPECT_NEAR(n[id], periods, 3) << std::hex << id;
  }
  for (std::uint32_t id :
       {SteeringFeedback::kId, VehicleFeedback::kId, LocalisationPose::kId, TrailerAngle::kId}) {
    EXPECT_GT(n[id], 0.9 * periods) << std::hex << id;
  }

  // What the truck received: never beyond the steering angle and rate limits, and every frame
  // valid (checksum, counter) - read from the trucksim's own candump log.
  const double alpha_max = 0.68, rate_max = 0.6, period = 0.01;
  const double q = 1e-4;  // signal resolution [rad], [rad/s]
  AliveCounterTracker counters;
  std::optional<double> prev;
  int steering_frames = 0;
  for (const auto& f : parse_log(slurp(truck_candump(d.path)))) {
    if (f.frame.id != SteeringCommand::kId) continue;
    std::uint8_t counter = 0;
    auto sc = decode<SteeringCommand>(f.frame, &counter);
    ASSERT_TRUE(sc.ok()) << sc.error;
    EXPECT_NE(counters.observe(f.frame.id, counter).status, CounterStatus::Repeated);
    ++steering_frames;
    EXPECT_LE(std::abs(sc.value.target_angle), alpha_max + q);
    EXPECT_LE(sc.value.rate_limit, rate_max + q);
    if (prev) {
      EXPECT_LE(std::abs(sc.value.target_angle - *prev), rate_max * period + 2 * q);
    }
    prev = sc.value.target_angle;
  }
  EXPECT_GT(steering_frames, periods * 0.9);
  EXPECT_EQ(counters.totals(SteeringCommand::kId).lost, 0u);
}

TEST(CanRun, EachInjectedFaultStopsTheTruckAndTheRunRecordsWhy) {
  struct Case {
    const char* fault;
    const char* reason;  // expected in the run's reason
  };
  const Case cases[] = {{"drop-feedback", "feedback older than 100 ms"},
                        {"freeze-pose", "alive counter error on LocalisationPose"},
                        {"corrupt-checksum", "checksum error"},
                        {"driver-override", "driver override"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.fault);
    TempDir d;
    auto truck_process = start_truck(d.path, kLineStart);
    TruckSimProcess& truck = *truck_process;
    Daemon dm(d.path, can_config(d.path));
    const auto port = dm.port();
    const std::string pid = plan_scenario(port, line_scenario(), "direct");
    ASSERT_TRUE(wait_truck_ready(port, 10s)) << health(port).dump() << truck.log();
    auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
    ASSERT_EQ(run.status, 201) << run.body;
    const std::string rid = run.json()["id"];
    // Moving in reverse at > 0.3 m/s, then the fault.
    ASSERT_TRUE(wait_reversing(port)) << http(port, "GET", "/api/v1/runs/" + rid).body;
    ASSERT_EQ(truck.control(std::string(c.fault) + " on"), "ok");
    const json r = wait_run_end(port, rid, 20s);
    EXPECT_EQ(r["status"], "safety_stopped") << r.dump();
    EXPECT_NE(r["reason"].get<std::string>().find(c.reason), std::string::npos) << r.dump();
    // The event log has it too.
    const std::string events = http(port, "GET", "/api/v1/events?limit=50").body;
    EXPECT_NE(events.find(c.reason), std::string::npos) << events;

    // The truck comes to rest: clear the fault so the feedback is readable again, then the
    // speed is zero and stays there.
    EXPECT_EQ(truck.control(std::string(c.fault) + " off"), "ok");
    EXPECT_TRUE(wait_standstill(port)) << health(port).dump();
    const json h1 = health(port);
    std::this_thread::sleep_for(300ms);  // under test: it stays at rest for 300 ms
    const json h2 = health(port);
    EXPECT_NEAR(h1["truck_state"]["speed"].get<double>(), 0.0, 1e-3) << h1.dump();
    EXPECT_NEAR(h2["truck_state"]["speed"].get<double>(), 0.0, 1e-3) << h2.dump();

    // Fault to stop command, from the daemon's candump log of the run (arrival times of the
    // truck's frames, send times of the daemon's).
    auto cd = http(port, "GET", "/api/v1/runs/" + rid + "/candump", "", kViewer);
    ASSERT_EQ(cd.status, 200);
    const auto log = parse_log(cd.body);
    std::int64_t evidence = -1;
    const std::string fault = c.fault;
    if (fault == "drop-feedback") {
      // The log ends with the run, before the fault is cleared: the last frame of each feedback
      // message is where it went silent; the first message to exceed the timeout is the evidence.
      std::map<std::uint32_t, std::int64_t> last;
      for (const auto& f : log)
        if (is_truck_frame(f.frame.id)) last[f.frame.id] = f.us;
      std::int64_t first_silent = INT64_MAX;
      for (const auto& [id, us] : last) first_silent = std::min(first_silent, us);
      evidence = first_silent + 100000;  // the 100 ms feedback timeout
    } else {
      AliveCounterTracker counters;
      for (const auto& f : log) {
        if (!is_truck_frame(f.frame.id)) continue;
        auto dec = decode_frame(f.frame);
        bool bad = false;
        if (fault == "corrupt-checksum") bad = !dec.ok() && dec.status == CanStatus::BadChecksum;
        if (dec.ok()) {
          const auto cc = counters.observe(f.frame.id, dec.value.counter);
          if (fault == "freeze-pose")
            bad = f.frame.id == LocalisationPose::kId && cc.status == CounterStatus::Repeated;
          if (fault == "driver-override" && f.frame.id == VehicleFeedback::kId) {
            VehicleFeedback vf;
            from_values(dec.value.values, vf);
            bad = vf.driver_override;
          }
        }
        if (bad) {
          evidence = f.us;
          break;
        }
      }
    }
    ASSERT_GT(evidence, 0) << "no evidence of " << fault << " in the run's candump log";
    const std::int64_t stop = first_fault_heartbeat(log, evidence - 1000);
    ASSERT_GT(stop, 0) << "no stop command after the fault";
    const double measured_ms = static_cast<double>(stop - evidence) / 1e3;
    const double daemon_ms = r["metrics"]["safety"]["fault_to_stop_ms"].get<double>();
    std::cout << "[figures] fault " << fault << ": fault evidence -> stop command " << measured_ms
              << " ms (candump), " << daemon_ms << " ms (daemon's own clock); run " << r["status"]
              << ": " << r["reason"].get<std::string>() << "\n";
    print_run_figures(std::string("fault run ") + fault, r);
    // Sanity bounds only (one period is the target; a loaded 2-core machine can be late).
    EXPECT_GE(measured_ms, -1.0);
    EXPECT_LT(measured_ms, 100.0);
    EXPECT_LT(daemon_ms, 100.0);
  }
}

TEST(CanRun, EmergencyStopReachesTheBusAtOnce) {
  TempDir d;
  auto truck = start_truck(d.path, kLineStart);
  Daemon dm(d.path, can_config(d.path));
  const auto port = dm.port();
  const std::string pid = plan_scenario(port, line_scenario(), "direct");
  ASSERT_TRUE(wait_truck_ready(port, 10s)) << health(port).dump();
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  ASSERT_EQ(run.status, 201) << run.body;
  const std::string rid = run.json()["id"];
  ASSERT_TRUE(wait_reversing(port));
  const std::int64_t before_us = unix_time_us();
  EXPECT_EQ(http(port, "POST", "/api/v1/emergency-stop", "", kViewer).status, 202);
  const std::int64_t after_us = unix_time_us();
  const json r = wait_run_end(port, rid, 20s);
  EXPECT_EQ(r["status"], "emergency_stopped") << r.dump();
  // A bound, not a wait: at rest within 200 ms of the run's end.
  std::this_thread::sleep_for(200ms);
  EXPECT_NEAR(health(port)["truck_state"]["speed"].get<double>(), 0.0, 1e-3);
  // The first Heartbeat with EmergencyStop the truck received (its own candump log).
  std::int64_t seen = -1;
  for (const auto& f : parse_log(slurp(truck_candump(d.path)))) {
    if (f.frame.id != Heartbeat::kId || f.us < before_us) continue;
    auto hb = decode<Heartbeat>(f.frame);
    if (hb.ok() && hb.value.emergency_stop) {
      seen = f.us;
      break;
    }
  }
  ASSERT_GT(seen, 0);
  std::cout << "[figures] emergency stop: request sent -> EmergencyStop heartbeat received by the "
            << "truck " << static_cast<double>(seen - before_us) / 1e3 << " ms (HTTP round trip "
            << static_cast<double>(after_us - before_us) / 1e3 << " ms)\n";
  EXPECT_LT(seen - before_us, 200000);  // sanity bound; one period is the target
}

// A fault that stops a run latches the emergency stop (issue 14 item 5): no run until an
// operator resets it, and the reset is refused while the fault is still there.
TEST(CanRun, AFaultLatchesTheEmergencyStopUntilItIsGoneAndReset) {
  TempDir d;
  auto truck_process = start_truck(d.path, kLineStart);
  TruckSimProcess& truck = *truck_process;
  Daemon dm(d.path, can_config(d.path));
  const auto port = dm.port();
  const std::string pid = plan_scenario(port, line_scenario(), "direct");
  ASSERT_TRUE(wait_truck_ready(port, 10s)) << health(port).dump() << truck.log();
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  ASSERT_EQ(run.status, 201) << run.body;
  const std::string rid = run.json()["id"];
  ASSERT_TRUE(wait_reversing(port));
  ASSERT_EQ(truck.control("drop-feedback on"), "ok");
  EXPECT_EQ(wait_run_end(port, rid, 20s)["status"], "safety_stopped");
  const json h = health(port);
  ASSERT_EQ(h["emergency_stop"]["latched"], true) << h.dump();
  EXPECT_EQ(h["emergency_stop"]["source"], "fault");
  EXPECT_NE(h["emergency_stop"]["reason"].get<std::string>().find("feedback older than"),
            std::string::npos)
      << h.dump();

  auto present = http(port, "POST", "/api/v1/emergency-stop/reset");
  EXPECT_EQ(present.status, 409) << present.body;
  EXPECT_EQ(present.json()["error"], "fault_present") << present.body;
  EXPECT_EQ(health(port)["emergency_stop"]["latched"], true);

  ASSERT_EQ(truck.control("drop-feedback off"), "ok");
  // Feedback back (fresh again; the frames lost meanwhile stay latched as an alive-counter error
  // until a run start or the reset forgets them): the next run is still refused, the reset is
  // accepted and the truck is ready.
  const json hb = wait_feedback_fresh(port);
  ASSERT_EQ(hb["truck_state"]["fault"].dump().find("feedback older than"), std::string::npos)
      << hb.dump();
  auto refused = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  EXPECT_EQ(refused.status, 409);
  EXPECT_EQ(refused.json()["error"], "emergency_stop_latched");
  auto reset = http(port, "POST", "/api/v1/emergency-stop/reset");
  EXPECT_EQ(reset.status, 200) << reset.body;
  EXPECT_EQ(health(port)["emergency_stop"]["latched"], false);
  EXPECT_TRUE(wait_truck_ready(port, 2s)) << health(port).dump();
  EXPECT_EQ(health(port)["active_run"], nullptr);  // the reset started nothing
}

// Found by the soak test (tools/bench/daemon_soak.py): a truck whose ECU restarts while no run is
// active starts its alive counters anew, the daemon latches "alive counter error ... frame(s)
// lost", and every later run start was refused on it (409 truck_not_ready) until the daemon was
// restarted: only a run's first period forgot latched feedback errors, and no run could start.
TEST(CanRun, ARunStartsAfterTheTruckRestartedWhileIdle) {
  TempDir d;
  auto truck = start_truck(d.path, kLineStart);
  Daemon dm(d.path, can_config(d.path));
  const auto port = dm.port();
  const std::string pid = plan_scenario(port, line_scenario(), "direct");
  ASSERT_TRUE(wait_truck_ready(port, 10s)) << health(port).dump() << truck->log();
  truck.reset();  // the ECU goes off the bus ...
  eventually([&] { return !health(port)["truck_state"]["fault"].is_null(); }, 10s, 20ms);
  truck = start_truck(d.path, kLineStart);  // ... and comes back, its counters from 0
  // Its feedback is fresh again; the counter jump stays latched while no run is active.
  const json h = wait_feedback_fresh(port);
  std::cout << "[figures] truck back on the bus, daemon's truck state " << h["truck_state"].dump()
            << "\n";
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  ASSERT_EQ(run.status, 201) << run.body;
  const json r = wait_run_end(port, run.json()["id"].get<std::string>(), 120s);
  EXPECT_EQ(r["status"], "parked") << r.dump().substr(0, 1000);
}

// The other side of the one above: an error that persists while idle (a truck sending bad
// checksums) is not forgotten into a run that starts and stops at once: the start is refused,
// nothing latches.
TEST(CanRun, APersistentFeedbackErrorStillRefusesTheStart) {
  TempDir d;
  auto truck = start_truck(d.path, kLineStart);
  Daemon dm(d.path, can_config(d.path));
  const auto port = dm.port();
  const std::string pid = plan_scenario(port, line_scenario(), "direct");
  ASSERT_TRUE(wait_truck_ready(port, 10s)) << health(port).dump() << truck->log();
  ASSERT_EQ(truck->control("corrupt-checksum on"), "ok");
  eventually([&] { return !health(port)["truck_state"]["fault"].is_null(); }, 5s);
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pid}}.dump());
  EXPECT_EQ(run.status, 409) << run.body;
  EXPECT_NE(run.body.find("checksum error"), std::string::npos) << run.body;
  EXPECT_EQ(health(port)["emergency_stop"]["latched"], false);
  EXPECT_EQ(health(port)["active_run"], nullptr);
  ASSERT_EQ(truck->control("corrupt-checksum off"), "ok");
}
