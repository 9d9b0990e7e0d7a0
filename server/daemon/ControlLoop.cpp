#include "daemon/ControlLoop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <SQLiteCpp/SQLiteCpp.h>
#include <spdlog/spdlog.h>

#include "can/RealtimeThread.hpp"
#include "daemon/Store.hpp"
#include "daemon/Utf8.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/execution/FootprintGuard.hpp"
#include "dockpilot/execution/PlanExecutor.hpp"

namespace dockpilot::server {

using nlohmann::json;
using clock_type = std::chrono::steady_clock;

namespace {

double ms_between(SteadyTime a, SteadyTime b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

RunPhase run_phase(DrivePhase p) {
  switch (p) {
    case DrivePhase::SteeringAtStandstill:
      return RunPhase::SteeringAtStandstill;
    case DrivePhase::Driving:
      return RunPhase::Driving;
    case DrivePhase::Braking:
      return RunPhase::Braking;
  }
  return RunPhase::Driving;
}

int sign(double v) {
  return v > 0.0 ? 1 : v < 0.0 ? -1 : 0;
}

}  // namespace

json execution_metrics_json(const ExecutionMetrics& m) {
  return {{"ef_lat_m", m.ef_lat_m},         {"ef_beta_deg", m.ef_beta_deg},
          {"ef_delta_deg", m.ef_delta_deg}, {"mo_lat_m", m.mo_lat_m},
          {"mae_lat_m", m.mae_lat_m},       {"iae_lat", m.iae_lat},
          {"duration_s", m.duration_s},     {"success", m.success}};
}

struct ControlLoop::ActiveRun {
  std::shared_ptr<const std::string> id;
  Plan plan;
  std::string candump_path;
  bool place_truck = true;  // the simulated truck is away from the plan's start: put it there
  std::unique_ptr<PlanFollower> follower;
  double t = 0.0;  // [s] since the run started
  std::int64_t seq = 0;
  int maneuver = 0;
  RunPhase phase = RunPhase::SteeringAtStandstill;
  FollowerCommand fc;
  // Footprint prediction on the run's static scene (none for a run without a scene).
  std::shared_ptr<const TwoLevelCollisionChecker> guard_checker;
  std::optional<FootprintGuard> guard;
  // Where the run is (RunState); Stopping carries its kind, end status and reason.
  RunState state = RunState::Following;
  BrakeCause brake = BrakeCause::Verdict;  // Braking / Held: why the replanner holds the truck
  StopKind kind = StopKind::Operator;
  std::string end_status, end_reason;
  SteadyTime stop_deadline{};
  // Fault-to-stop-command latency of a safety or emergency stop: the evidence's time until the
  // first stop command is sent (then reset).
  std::optional<SteadyTime> evidence;
  double fault_to_stop_ms = -1.0;
  // Control-loop period statistics during the run.
  std::vector<float> periods_ms;
  std::uint64_t misses_at_start = 0;
  double feedback_age_max_s = 0.0;  // while driving (before any stop)
  // Online replanning (4.3.3): 0 = no replanner for this run.
  std::uint64_t online_gen = 0;
  SteadyTime start_time{};           // t = 0 of the run clock
  OnlineReplanner::Verdict verdict;  // the latest taken
  double online_decel = 0.0;         // [m/s^2]
  int maneuver_offset = 0;  // index in the replanner's trajectory of the follower's maneuver 0
  OnlineAction last_action = OnlineAction::Continue;
  OnlineReason last_reason = OnlineReason::None;
  MetricsAccumulator earlier;  // the followers replaced by a resumption or a switch
  int stops = 0, emergency_stops = 0, switches = 0, resumes = 0;
  double paused_s = 0.0;
  std::string first_stop;
  // Replanner update times [ms] and verdict count, for the run's metrics.
  std::int64_t verdicts = 0;
  double update_ms_sum = 0.0, update_ms_max = 0.0;
};

ControlLoop::ControlLoop(Params params, const VehicleParams& vehicle, std::unique_ptr<Truck> truck,
                         Metrics& metrics, TelemetryWriter& writer, EventSink on_event)
    : params_(params),
      metrics_(metrics),
      writer_(writer),
      on_event_(std::move(on_event)),
      truck_(std::move(truck)),
      transport_(truck_->transport()),
      vehicle_(vehicle),
      limiter_(vehicle.alpha_max, vehicle.alpha_rate_max) {
  params_.execution.plant.dt = params_.period_s;
  replanner_ = std::make_unique<OnlineReplanner>(params_.online);
  // Before the thread runs (a simulated truck is ready at once; a CAN truck once it is heard).
  truck_state_ = truck_->read(clock_type::now());
}

ControlLoop::~ControlLoop() {
  shutdown("daemon stopped");
}

void ControlLoop::start() {
  thread_ = std::thread([this] { thread_main(); });
}

void ControlLoop::shutdown(const std::string& reason) {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    quit_reason_ = reason;
  }
  quit_.store(true);
  thread_.join();
}

std::optional<RunStartError> ControlLoop::start_run(const std::string& run_id, Plan plan,
                                                    const std::string& candump_path,
                                                    std::optional<Scenario> scene) {
  // The footprint guard's checker of the static scene, built before the lock: its integral
  // image takes milliseconds the control thread must not wait for.
  std::shared_ptr<const TwoLevelCollisionChecker> guard_checker;
  if (scene) {
    Scenario statics = *scene;
    statics.dynamic_obstacles.clear();
    statics.vehicle = vehicle();
    guard_checker = std::make_shared<const TwoLevelCollisionChecker>(statics);
  }
  std::lock_guard lock(mutex_);
  using Code = RunStartError::Code;
  if (run_active_)
    return RunStartError{Code::RunActive,
                         "run " + (view_ ? view_->run_id : std::string("?")) + " is active"};
  if (plan.maneuvers.empty() || plan.maneuvers.front().samples.empty())
    return RunStartError{Code::NoManeuvers, "the plan has no maneuvers"};
  const TruckState& st = truck_state_;
  if (!st.ready)
    return RunStartError{Code::TruckNotReady, "the truck is not ready: no feedback from it yet"};
  if (!st.fault.empty())
    return RunStartError{Code::TruckNotReady, "the truck is not ready: " + st.fault};
  if (st.driver_override)
    return RunStartError{Code::TruckNotReady, "the truck is not ready: the driver has taken over"};
  // A real truck starts where it is: the plan must start there (max_start_offset/heading). The
  // simulated truck is not moved either when it stands at the plan's start (a plan from the
  // truck's pose or a resumption; within kSimAtStart*, its measurement noise); else it is placed
  // at the plan's start (a plan from a scene's start pose elsewhere).
  constexpr double kSimAtStartOffset = 0.25, kSimAtStartHeading = 0.05;  // [m], [rad]
  const PlanSample& s0 = plan.maneuvers.front().samples.front();
  const double d = std::hypot(st.pose.x - s0.x_truck, st.pose.y - s0.y_truck);
  const double dh = std::max(std::abs(wrap_angle(st.pose.beta - s0.beta)),
                             std::abs(wrap_angle(st.pose.delta - s0.delta)));
  const bool sim = transport_ == "sim";
  const bool at_start = d <= (sim ? std::min(kSimAtStartOffset, params_.max_start_offset)
                                  : params_.max_start_offset) &&
                        dh <= (sim ? std::min(kSimAtStartHeading, params_.max_start_heading)
                                   : params_.max_start_heading);
  if (!sim) {
    if (!at_start) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "the truck is %.2f m and %.1f deg away from the plan's start (limits %.2f m, "
                    "%.1f deg)",
                    d, dh * 180.0 / std::numbers::pi, params_.max_start_offset,
                    params_.max_start_heading * 180.0 / std::numbers::pi);
      return RunStartError{Code::AwayFromStart, buf};
    }
  }
  // The candump log is opened here, on the API thread: creating a file can wait on the disk,
  // which the control thread never does. Frames are logged from now on.
  if (!candump_path.empty()) {
    try {
      truck_->start_log(candump_path);
    } catch (const std::exception& e) {
      spdlog::error("run {}: no candump log: {}", run_id, e.what());
    }
  }
  auto r = std::make_unique<ActiveRun>();
  r->id = std::make_shared<const std::string>(run_id);
  r->plan = std::move(plan);
  r->candump_path = candump_path;
  r->place_truck = !at_start;
  if (guard_checker) {
    r->guard_checker = guard_checker;
    r->guard.emplace(vehicle_, *guard_checker);
  }
  if (scene) {
    OnlineReplanner::RunSetup setup;
    setup.vehicle = vehicle_;
    setup.scene = std::move(*scene);
    setup.plan = r->plan;
    setup.execution = params_.execution;
    r->online_gen = replanner_->begin_run(std::move(setup));
  }
  const int n = static_cast<int>(r->plan.maneuvers.size());
  pending_ = std::move(r);
  run_active_ = true;
  stop_requested_.store(false);
  view_ = RunView{run_id, 0, n, RunPhase::SteeringAtStandstill, 0.0, 0, {}};
  return std::nullopt;
}

bool ControlLoop::stop_run(const std::string& reason) {
  std::lock_guard lock(mutex_);
  if (!run_active_) return false;
  stop_reason_ = reason;
  stop_requested_.store(true);
  return true;
}

void ControlLoop::emergency_stop(const std::string& who) {
  {
    std::lock_guard lock(mutex_);
    stop_reason_ = "emergency stop by " + who;
  }
  estop_requested_.store(true);
  // Onto the bus now; the next period takes over (and ends the run).
  truck_->emergency_now();
}

TruckState ControlLoop::truck_state_after_clearing_faults(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!thread_.joinable() || quit_.load()) return truck_state_;
  const std::uint64_t want = ++clear_requested_;
  state_published_.wait_for(lock, timeout, [&] { return clear_served_ >= want; });
  return truck_state_;
}

std::optional<std::string> ControlLoop::active_run() const {
  std::lock_guard lock(mutex_);
  if (!run_active_ || !view_) return std::nullopt;
  return view_->run_id;
}

TelemetrySample ControlLoop::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

TruckState ControlLoop::truck_state() const {
  std::lock_guard lock(mutex_);
  return truck_state_;
}

std::optional<ControlLoop::RunView> ControlLoop::run_view() const {
  std::lock_guard lock(mutex_);
  return view_;
}

VehicleParams ControlLoop::vehicle() const {
  std::lock_guard lock(mutex_);
  return vehicle_;
}

bool ControlLoop::set_vehicle(const VehicleParams& v) {
  std::lock_guard lock(mutex_);
  if (run_active_) return false;
  // Applied by the control thread on its next period (it owns the truck).
  vehicle_ = v;
  pending_vehicle_ = v;
  return true;
}

void ControlLoop::thread_main() {
  if (auto why = can::set_realtime_priority(params_.realtime_priority); !why.empty())
    spdlog::warn("control loop: normal scheduling ({})", why);
  const auto period = std::chrono::duration_cast<clock_type::duration>(
      std::chrono::duration<double>(params_.period_s / params_.time_scale));
  auto next = clock_type::now();
  auto last_start = next;
  bool first = true;
  bool quitting = false;
  auto quit_deadline = clock_type::now();
  for (;;) {
    std::this_thread::sleep_until(next);
    const auto start = clock_type::now();
    const auto scheduled = next;
    if (start > scheduled) {
      const auto late = static_cast<std::uint64_t>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(start - scheduled).count());
      auto prev = metrics_.control_max_wakeup_late_ns.load();
      while (late > prev &&
             !metrics_.control_max_wakeup_late_ns.compare_exchange_weak(prev, late)) {
      }
    }
    double measured = params_.period_s;
    if (!first) {
      const auto p =
          std::chrono::duration_cast<std::chrono::nanoseconds>(start - last_start).count();
      measured = static_cast<double>(p) * 1e-9;
      metrics_.control_period_seconds.observe(measured);
      auto prev = metrics_.control_max_period_ns.load();
      while (static_cast<std::uint64_t>(p) > prev &&
             !metrics_.control_max_period_ns.compare_exchange_weak(prev,
                                                                   static_cast<std::uint64_t>(p))) {
      }
    }
    first = false;
    last_start = start;

    if (quit_.load() && !quitting) {
      quitting = true;
      quit_deadline = start + std::chrono::seconds(10);
      std::string reason;
      {
        std::lock_guard lock(mutex_);
        reason = quit_reason_;
      }
      if (run_) begin_stop(StopKind::Operator, "aborted", reason, truck_state_, start);
    }
    try {
      tick(start, measured);
    } catch (const std::exception& e) {
      tick_failed(e.what(), start);
    } catch (...) {
      tick_failed("a non-standard exception", start);
    }
    metrics_.control_ticks.fetch_add(1, std::memory_order_relaxed);
    if (quitting) {
      // Leave once the truck stands still (the run then has ended), or after the deadline.
      bool pending;
      TruckState st;
      {
        std::lock_guard lock(mutex_);
        pending = pending_ != nullptr;
        st = truck_state_;
      }
      const bool standstill = std::abs(st.speed) < params_.standstill_speed;
      if ((standstill && !run_ && !pending) || clock_type::now() > quit_deadline) {
        if (run_) finish("aborted", "daemon stopped before the truck came to rest", st);
        break;
      }
    }

    next += period;
    const auto end = clock_type::now();
    if (end > next) {
      metrics_.control_deadline_misses.fetch_add(1, std::memory_order_relaxed);
      // Whichever took longer: the wait for a CPU before the period began, or the period's work.
      if (start - scheduled > end - start)
        metrics_.control_misses_late_wakeup.fetch_add(1, std::memory_order_relaxed);
      else
        metrics_.control_misses_overrun.fetch_add(1, std::memory_order_relaxed);
      // Never burst to catch up: resume the grid from now.
      if (end > next + period) next = end;
    }
  }
}

void ControlLoop::tick_failed(const std::string& what, SteadyTime now) {
  // Last resort: an exception in a period must not end the thread with the truck moving. The
  // run ends as a fault through the emergency stop (held by the following periods, whose tick
  // may fail again: then this runs again), and the bus gets the emergency stop at once.
  metrics_.control_internal_errors.fetch_add(1, std::memory_order_relaxed);
  const std::string reason = "internal error in the control loop: " + log_safe(what);
  try {
    spdlog::error("{}", reason);
    if (on_latch_) on_latch_("control_loop", reason);
    if (run_) {
      begin_stop(StopKind::Emergency, "aborted", reason, truck_state_, now);
    } else {
      estop_active_ = true;
      estop_deadline_ = now + std::chrono::seconds(10);
    }
  } catch (...) {
  }
  try {
    truck_->emergency_now();
    TruckCommand cmd;
    cmd.mode = TruckMode::Fault;
    cmd.emergency_stop = true;
    cmd.steering = last_cmd_.steering;
    {
      std::lock_guard lock(mutex_);
      cmd.steering_rate = vehicle_.alpha_rate_max;
    }
    cmd.steering_enable = true;
    cmd.gear = last_cmd_.gear;
    cmd.accel = -params_.estop_decel;
    truck_->command(cmd);
    last_cmd_ = cmd;
  } catch (...) {
    // The bus itself failed: the truck's own feedback timeout stops it.
  }
}

void ControlLoop::begin_stop(StopKind kind, const std::string& status, const std::string& reason,
                             const TruckState& st, SteadyTime evidence) {
  if (!run_) return;
  auto& r = *run_;
  // A stop only escalates (operator < safety < emergency); the first reason of a kind stays.
  if (r.state == RunState::Stopping && kind <= r.kind) return;
  r.state = RunState::Stopping;
  r.kind = kind;
  r.end_status = status;
  r.end_reason = reason;
  r.phase = RunPhase::Stopping;
  const double decel = stop_decel(kind);
  // Without trustworthy speed feedback the stop is timed: the braking time from the last known
  // speed plus a margin.
  r.stop_deadline =
      clock_type::now() + std::chrono::duration_cast<clock_type::duration>(
                              std::chrono::duration<double>(std::abs(st.speed) / decel + 2.0));
  if (kind != StopKind::Operator) r.evidence = evidence;
  on_event_({{"type", "event"},
             {"kind", kind == StopKind::Emergency ? "emergency_stop"
                      : kind == StopKind::Safety  ? "safety_stop"
                                                  : "stopping"},
             {"run_id", *r.id},
             {"status", status},
             {"message", reason}});
  // Logged by the writer thread: a slow log sink never delays a period.
  writer_.push_action([msg = "run " + *r.id + ": stopping (" + status +
                             "): " + reason](SQLite::Database&) { spdlog::warn("{}", msg); });
}

void ControlLoop::finish(const std::string& status, const std::string& reason,
                         const TruckState& st) {
  auto& r = *run_;
  // The candump log is completed by the writer thread, before the run's end is recorded.
  std::function<void()> close_log = truck_->stop_log();
  if (r.online_gen != 0) replanner_->end_run();
  ExecutionMetrics em = r.follower->metrics(st.pose, r.t);
  if (r.stops + r.switches > 0)
    em = r.earlier.combined(
        em, r.follower->finished() && r.follower->status() == ExecutionStatus::Completed,
        params_.execution.criteria);
  std::string final_status = status, final_reason = reason;
  if (status == "completed") {
    final_status = em.success ? "parked" : "failed";
    if (!em.success) final_reason = "plan completed outside the success criteria of 5.1";
  }
  json mj = execution_metrics_json(em);
  {
    // The limits of 5.1 the run was judged by, beside the values (the HMI says which one missed).
    constexpr double to_deg = 180.0 / std::numbers::pi;
    const ParkingSuccessCriteria& c = params_.execution.criteria;
    mj["criteria"] = {{"ef_lat_m", c.ef_lat},
                      {"ef_beta_deg", c.ef_beta * to_deg},
                      {"ef_delta_deg", c.ef_delta * to_deg},
                      {"mo_lat_m", c.mo_lat},
                      {"mae_lat_m", c.mae_lat}};
  }
  mj["execution_status"] =
      r.follower->finished() ? to_string(r.follower->status()) : std::string("interrupted");
  // Control-loop period during the run [ms]: jitter = |period - nominal|.
  {
    std::vector<float> p = r.periods_ms;
    json cl{{"periods", p.size()},
            {"deadline_misses", metrics_.control_deadline_misses.load() - r.misses_at_start},
            {"feedback_age_max_ms", r.feedback_age_max_s * 1e3}};
    if (!p.empty()) {
      const double nominal = params_.period_s * 1e3;
      std::vector<float> jit(p.size());
      for (std::size_t i = 0; i < p.size(); ++i)
        jit[i] = static_cast<float>(std::abs(p[i] - nominal));
      auto pct = [](std::vector<float>& v, double q) {
        const auto k = static_cast<std::size_t>(std::min<double>(
            static_cast<double>(v.size()) - 1.0, std::floor(q * static_cast<double>(v.size()))));
        std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
        return static_cast<double>(v[k]);
      };
      cl["period_p50_ms"] = pct(p, 0.50);
      cl["period_p99_ms"] = pct(p, 0.99);
      const auto longest = std::max_element(r.periods_ms.begin(), r.periods_ms.end());
      cl["period_max_ms"] = static_cast<double>(*longest);
      cl["period_max_at_s"] =
          static_cast<double>(longest - r.periods_ms.begin()) * params_.period_s;
      cl["jitter_p99_ms"] = pct(jit, 0.99);
    }
    mj["control_loop"] = cl;
  }
  if (r.online_gen != 0) {
    mj["online"] = {{"stops", r.stops},
                    {"emergency_stops", r.emergency_stops},
                    {"switches", r.switches},
                    {"resumes", r.resumes},
                    {"paused_s", r.paused_s},
                    {"verdicts", r.verdicts},
                    {"update_ms_mean", r.verdicts > 0 ? r.update_ms_sum / r.verdicts : 0.0},
                    {"update_ms_max", r.update_ms_max},
                    {"first_stop", r.first_stop.empty() ? json(nullptr) : json(r.first_stop)}};
  }
  if (r.fault_to_stop_ms >= 0.0) {
    mj["safety"] = {{"reason", r.end_reason}, {"fault_to_stop_ms", r.fault_to_stop_ms}};
  }
  const std::string id = *r.id;
  const std::string ended = Store::now_iso();
  writer_.push_action([id, final_status, final_reason, mj, ended,
                       close_log = std::move(close_log)](SQLite::Database& db) {
    if (close_log) close_log();
    SQLite::Statement u(
        db, "UPDATE runs SET status = ?, reason = ?, metrics = ?, ended_at = ? WHERE id = ?");
    u.bind(1, final_status);
    if (final_reason.empty())
      u.bind(2);
    else
      u.bind(2, final_reason);
    u.bind(3, dump_json(mj));
    u.bind(4, ended);
    u.bind(5, id);
    u.exec();
    SQLite::Statement ev(
        db, "INSERT INTO events(at, run_id, kind, message) VALUES(?, ?, 'run_ended', ?)");
    ev.bind(1, ended);
    ev.bind(2, id);
    ev.bind(3, final_status + (final_reason.empty() ? "" : ": " + final_reason));
    ev.exec();
  });
  on_event_({{"type", "event"},
             {"kind", "run_ended"},
             {"run_id", id},
             {"status", final_status},
             {"message", final_reason},
             {"metrics", mj}});
  metrics_.runs_finished.fetch_add(1);
  writer_.push_action([msg = "run " + id + " ended " + final_status + " " +
                             final_reason](SQLite::Database&) { spdlog::info("{}", msg); });
  run_.reset();
  std::lock_guard lock(mutex_);
  run_active_ = false;
  view_.reset();
}

void ControlLoop::online_event(const std::string& action, const std::string& message, bool paused) {
  auto& r = *run_;
  on_event_({{"type", "event"},
             {"kind", "replanning"},
             {"run_id", *r.id},
             {"action", action},
             {"message", message},
             {"object", r.verdict.conflict_object},
             {"t", r.t}});
  const std::string at = Store::now_iso();
  writer_.push_action([id = *r.id, at, text = action + ": " + message](SQLite::Database& db) {
    SQLite::Statement ev(
        db, "INSERT INTO events(at, run_id, kind, message) VALUES(?, ?, 'replanning', ?)");
    ev.bind(1, at);
    ev.bind(2, id);
    ev.bind(3, text);
    ev.exec();
    spdlog::info("run {}: {}", id, text);
  });
  std::lock_guard lock(mutex_);
  if (view_) view_->paused = paused ? action + ": " + message : std::string();
}

void ControlLoop::online_step(const TruckState& st, SteadyTime now) {
  auto& r = *run_;
  OnlineReplanner::Verdict& v = r.verdict;
  OnlineTruckState ts;
  ts.state = st.pose;
  ts.speed = st.speed;
  ts.maneuver = r.maneuver_offset + std::max(0, r.maneuver);
  const double now_s = std::chrono::duration<double>(now - r.start_time).count();
  const std::size_t pushed =
      replanner_->publish(r.online_gen, ts, now_s, now, r.state == RunState::Held);
  char buf[320];
  // A replacement follower (switch, resumption): the old one's figures count for the run.
  auto take_follower = [&] {
    r.earlier.add(r.follower->metrics(st.pose, r.t));
    r.follower = std::move(v.follower);
    r.maneuver_offset = v.maneuver_offset;
    r.maneuver = 0;
    r.state = RunState::Following;
    r.brake = BrakeCause::Verdict;
  };
  if (replanner_->take(r.online_gen, v)) {
    ++r.verdicts;
    r.update_ms_sum += v.update_ms;
    r.update_ms_max = std::max(r.update_ms_max, v.update_ms);
    const bool changed = v.action != r.last_action || v.reason != r.last_reason;
    const bool braking = r.state == RunState::Braking || r.state == RunState::Held;
    const bool held = r.state == RunState::Held;
    switch (v.action) {
      case OnlineAction::SmoothStop:
      case OnlineAction::EmergencyStop: {
        const bool emergency = v.action == OnlineAction::EmergencyStop;
        const bool first = !braking || r.brake == BrakeCause::Stale;
        // A new verdict every update: the deceleration follows the remaining room.
        r.online_decel = std::max(v.decel, 0.1);
        r.brake = emergency && !held ? BrakeCause::Emergency : BrakeCause::Verdict;
        if (!braking) {
          r.state = RunState::Braking;
          ++r.stops;
          if (emergency) ++r.emergency_stops;
        } else if (emergency && changed) {
          ++r.emergency_stops;
        }
        if (first || changed) {
          if (!v.error.empty()) {
            std::snprintf(buf, sizeof buf, "%s", v.error.c_str());
          } else if (emergency) {
            std::snprintf(buf, sizeof buf,
                          "collision with %s predicted %.1f m ahead, too close for a smooth stop: "
                          "braking at %.1f m/s^2",
                          v.conflict_object.c_str(), v.conflict_distance, r.online_decel);
          } else if (v.reason == OnlineReason::PredictedCollision) {
            if (held || v.stop_distance == 0.0)
              std::snprintf(buf, sizeof buf,
                            "collision with %s predicted %.1f m ahead: holding the truck",
                            v.conflict_object.c_str(), v.conflict_distance);
            else
              std::snprintf(buf, sizeof buf,
                            "collision with %s predicted %.1f m ahead in %.1f s: braking at %.2f "
                            "m/s^2 to stand within %.1f m",
                            v.conflict_object.c_str(), v.conflict_distance, v.conflict_time,
                            r.online_decel, v.stop_distance);
          } else {
            std::snprintf(buf, sizeof buf, "%s", to_string(v.reason));
          }
          if (r.first_stop.empty()) r.first_stop = buf;
          online_event(emergency ? "emergency_stop" : "smooth_stop", buf, true);
        }
        break;
      }
      case OnlineAction::Switched:
        if (v.follower) {
          take_follower();
          ++r.switches;
          std::snprintf(buf, sizeof buf, "switched to a new trajectory of %d maneuvers",
                        r.follower->maneuver_count());
          {
            std::lock_guard lock(mutex_);
            if (view_) view_->maneuvers = r.follower->maneuver_count();
          }
          online_event("switched", buf, false);
        }
        break;
      case OnlineAction::Continue:
        if (braking && !held) {
          // Cleared before the truck stood: drive on with the same follower.
          r.state = RunState::Following;
          r.brake = BrakeCause::Verdict;
          ++r.resumes;
          online_event("resumed", "the way is clear again (before standstill)", false);
        } else if (braking && v.follower) {
          take_follower();
          ++r.resumes;
          std::snprintf(buf, sizeof buf,
                        "the way is clear: resuming at maneuver %d after %.1f s paused",
                        std::max(0, r.maneuver_offset) + 1, r.paused_s);  // from 1, as the HMI
          online_event("resumed", buf, false);
        }
        // Held without a follower yet: the next update (which knows the truck is held) brings it.
        break;
    }
    r.last_action = v.action;
    r.last_reason = v.reason;
  }
  // With objects about, a missing verdict is no verdict: stop until one comes.
  // (Until the first verdict, counted from the run's start.)
  const SteadyTime last = v.seq > 0 ? v.at : r.start_time;
  const bool fresh = std::chrono::duration<double>(now - last).count() <= params_.max_verdict_age_s;
  if (pushed > 0 && !fresh && r.state != RunState::Braking && r.state != RunState::Held) {
    r.state = RunState::Braking;
    r.brake = BrakeCause::Stale;
    r.online_decel = params_.online.online.comfort_decel;
    ++r.stops;
    std::snprintf(buf, sizeof buf,
                  "no verdict from the online replanner for %.2f s with %zu moving objects pushed",
                  params_.max_verdict_age_s, pushed);
    if (r.first_stop.empty()) r.first_stop = buf;
    online_event("stale", buf, true);
  }
}

double ControlLoop::stop_decel(StopKind kind) const {
  return kind == StopKind::Emergency ? params_.estop_decel
         : kind == StopKind::Safety  ? params_.safety_decel
                                     : params_.decel;
}

void ControlLoop::tick(SteadyTime now, double measured_period) {
  const Requests req = take_requests(now);
  const TruckState st = truck_->read(now);
  if (run_) {
    if (run_->seq == 0) limiter_.reset(st.steering);
    run_->periods_ms.push_back(static_cast<float>(measured_period * 1e3));
    if (run_->state != RunState::Stopping)
      run_->feedback_age_max_s = std::max(run_->feedback_age_max_s, st.feedback_age_s);
  }
  take_stop_requests(st, now);
  safety_checks(st, req.vehicle, now);
  // The online replanner's verdict: stop, hold, switch, resume.
  if (run_ && run_->state != RunState::Stopping && run_->online_gen != 0) online_step(st, now);
  TruckCommand cmd;
  const double v_ref = command(st, req.vehicle, now, cmd);
  publish(st, req.vehicle, cmd, v_ref, req.clear_served);
  end_of_run(st, now);
}

ControlLoop::Requests ControlLoop::take_requests(SteadyTime now) {
  Requests req;
  std::lock_guard lock(mutex_);
  if (clear_requested_ != clear_served_ && !run_ && !pending_) {
    truck_->clear_faults();
    req.clear_served = clear_requested_;
  }
  if (pending_vehicle_ && !run_) {
    truck_->set_vehicle(*pending_vehicle_);
    limiter_ = SteeringLimiter(pending_vehicle_->alpha_max, pending_vehicle_->alpha_rate_max);
    pending_vehicle_.reset();
  }
  req.vehicle = vehicle_;
  if (pending_) {
    run_ = std::move(pending_);
    auto& r = *run_;
    const PlanSample& s0 = r.plan.maneuvers.front().samples.front();
    // The simulated truck is placed at the plan's start unless it stands there already (a
    // real truck starts where it is).
    if (r.place_truck) truck_->place(s0.trailer_state(), s0.steering);
    truck_->clear_faults();
    r.start_time = now;
    r.follower = std::make_unique<PlanFollower>(vehicle_, params_.execution, r.plan);
    r.misses_at_start = metrics_.control_deadline_misses.load();
    r.periods_ms.reserve(1 << 16);
    metrics_.runs_started.fetch_add(1);
    on_event_({{"type", "event"},
               {"kind", "run_started"},
               {"run_id", *r.id},
               {"maneuvers", r.plan.maneuvers.size()}});
  }
  return req;
}

void ControlLoop::take_stop_requests(const TruckState& st, SteadyTime now) {
  if (estop_requested_.exchange(false)) {
    std::string why;
    {
      std::lock_guard lock(mutex_);
      why = stop_reason_;
    }
    if (run_) {
      begin_stop(StopKind::Emergency, "emergency_stopped", why, st, now);
    } else {
      estop_active_ = true;
      estop_deadline_ = now + std::chrono::seconds(10);
    }
  }
  if (run_ && stop_requested_.exchange(false)) {
    std::string why;
    {
      std::lock_guard lock(mutex_);
      why = stop_reason_;
    }
    begin_stop(StopKind::Operator, "stopped", why, st, now);
  }
}

void ControlLoop::safety_checks(const TruckState& st, const VehicleParams& vehicle,
                                SteadyTime now) {
  if (!run_) return;
  if (!(run_->state == RunState::Stopping && run_->kind != StopKind::Operator)) {
    const double gamma = hitch_angle(st.pose.beta, st.pose.delta);
    // A fault of the truck or of its feedback latches the emergency stop; a driver override, the
    // hitch angle and a predicted contact do not: they are no defect of the equipment, and the
    // operator may plan again from where the truck stands.
    if (!st.fault.empty()) {
      begin_stop(StopKind::Safety, "safety_stopped", "safety: " + st.fault, st, st.fault_at);
      if (on_latch_)
        on_latch_(st.fault_from_truck ? "bus" : "fault", "run " + *run_->id + ": " + st.fault);
    } else if (st.driver_override) {
      begin_stop(StopKind::Safety, "safety_stopped", "safety: driver override", st, st.fault_at);
    } else if (!st.ready) {
      begin_stop(StopKind::Safety, "safety_stopped", "safety: feedback missing", st, now);
      if (on_latch_) on_latch_("fault", "run " + *run_->id + ": feedback missing");
    } else if (std::abs(gamma) > vehicle.gamma_max) {
      char buf[120];
      std::snprintf(buf, sizeof buf, "safety: hitch angle %.1f deg beyond gamma_max %.1f deg",
                    gamma * 180.0 / std::numbers::pi, vehicle.gamma_max * 180.0 / std::numbers::pi);
      begin_stop(StopKind::Safety, "safety_stopped", buf, st, now);
    }
  }

  // A predicted contact of the measured footprint stops the truck before it enters a safety
  // zone, an occupied cell or the workspace edge: smoothly when the safety deceleration stops
  // it short of the contact, else at the emergency deceleration.
  if (run_->state != RunState::Stopping && run_->guard && run_->fc.phase == DrivePhase::Driving &&
      run_->seq % kGuardEvery == 0) {
    auto& r = *run_;
    const FollowerFeedback fb{st.pose, st.steering, st.speed};
    const auto poses =
        r.follower->predict(fb, PlanExecutor::kGuardHorizon, PlanExecutor::kGuardStep);
    if (auto hit = r.guard->check_path(st.pose, poses, PlanExecutor::kGuardStep)) {
      const double v = std::abs(st.speed);
      const bool smooth = v * v / (2.0 * params_.safety_decel) + 0.2 < hit->distance;
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "predicted contact: the footprint would enter a safety zone, an occupied "
                    "cell or the workspace edge in %.2f s (%.2f m) at truck (%.2f, %.2f)",
                    hit->time, hit->distance, hit->pose.x, hit->pose.y);
      begin_stop(smooth ? StopKind::Safety : StopKind::Emergency, "contact_stopped", buf, st, now);
    }
  }
}

double ControlLoop::command(const TruckState& st, const VehicleParams& vehicle, SteadyTime now,
                            TruckCommand& cmd) {
  const double dt = params_.period_s;
  cmd.steering_rate = vehicle.alpha_rate_max;
  cmd.steering = st.steering;
  double v_ref = 0.0;
  if (run_ && (run_->state == RunState::Braking || run_->state == RunState::Held)) {
    // Braking along the trajectory (steering from the follower) at the verdict's deceleration,
    // then held at standstill until the replanner lets the truck go on.
    auto& r = *run_;
    const bool standstill =
        st.speed_age_s < 3.0 * dt && std::abs(st.speed) < params_.standstill_speed;
    if (standstill) r.state = RunState::Held;
    r.phase = RunPhase::Paused;
    r.paused_s += dt;
    cmd.mode = TruckMode::Driving;
    cmd.steering_enable = true;
    cmd.accel = -r.online_decel;
    if (r.state != RunState::Held) {
      const FollowerCommand fc = r.follower->step({st.pose, st.steering, st.speed}, dt);
      cmd.steering = fc.steering;
      cmd.gear = sign(st.speed) != 0 ? sign(st.speed) : last_cmd_.gear;
      cmd.emergency_stop = r.brake == BrakeCause::Emergency;
      r.fc.e_lat = fc.e_lat;
    } else {
      cmd.steering = last_cmd_.steering;  // hold the wheels
      cmd.gear = 0;
    }
  } else if (run_ && run_->state == RunState::Following) {
    auto& r = *run_;
    const FollowerCommand fc = r.follower->step({st.pose, st.steering, st.speed}, dt);
    if (r.follower->finished()) {
      if (r.follower->status() == ExecutionStatus::Completed) {
        r.state = RunState::Completed;
      } else {
        begin_stop(StopKind::Safety, "failed",
                   std::string("controller: ") + to_string(r.follower->status()), st, now);
        r.evidence.reset();  // not a fault of the feedback: no latency figure
      }
    } else {
      if (fc.maneuver != r.maneuver) {
        on_event_({{"type", "event"},
                   {"kind", "maneuver"},
                   {"run_id", *r.id},
                   {"maneuver", r.maneuver_offset + fc.maneuver}});
      }
      r.maneuver = fc.maneuver;
      r.phase = run_phase(fc.phase);
      r.fc = fc;
      cmd.mode = TruckMode::Driving;
      cmd.steering = fc.steering;
      cmd.steering_enable = true;
      cmd.gear = fc.gear;
      cmd.accel = fc.gear * fc.accel;  // along the direction of travel
      v_ref = fc.v_ref;
    }
    if (r.state == RunState::Completed) {
      cmd.mode = TruckMode::Driving;
      cmd.steering = last_cmd_.steering;
      cmd.steering_enable = true;
      cmd.gear = 0;
      r.phase = RunPhase::Done;
    }
  }
  if (run_ && run_->state == RunState::Stopping) {
    const StopKind kind = run_->kind;
    cmd.mode = kind == StopKind::Safety ? TruckMode::Fault : TruckMode::Stopping;
    cmd.emergency_stop = kind == StopKind::Emergency;
    cmd.steering = last_cmd_.steering;  // hold the wheels
    cmd.steering_enable = !st.driver_override;
    cmd.gear = last_cmd_.gear != 0 ? last_cmd_.gear : sign(st.speed);
    cmd.accel = -stop_decel(kind);
  } else if (!run_) {
    limiter_.reset(st.steering);
    cmd.mode = st.fault.empty() ? TruckMode::Idle : TruckMode::Fault;
    cmd.steering_enable = false;
    if (estop_active_) {
      cmd.mode = TruckMode::Stopping;
      cmd.emergency_stop = true;
      cmd.gear = last_cmd_.gear != 0 ? last_cmd_.gear : sign(st.speed);
      cmd.accel = -params_.estop_decel;
      if ((std::abs(st.speed) < params_.standstill_speed && st.fault.empty()) ||
          now > estop_deadline_)
        estop_active_ = false;
    }
  }
  // The vehicle is never commanded beyond its steering angle and rate bounds.
  cmd.steering = limiter_.apply(cmd.steering, dt);
  truck_->command(cmd);
  last_cmd_ = cmd;
  if (run_ && run_->evidence) {
    run_->fault_to_stop_ms = ms_between(*run_->evidence, clock_type::now());
    run_->evidence.reset();
    writer_.push_action([id = *run_->id, ms = run_->fault_to_stop_ms](SQLite::Database&) {
      spdlog::info("run {}: stop command {:.3f} ms after the fault evidence", id, ms);
    });
  }
  return v_ref;
}

void ControlLoop::publish(const TruckState& st, const VehicleParams& vehicle,
                          const TruckCommand& cmd, double v_ref, std::uint64_t clear_served) {
  TelemetrySample s;
  s.truck = st.pose;
  s.trailer = to_trailer_axle(st.pose, vehicle);
  s.steering = st.steering;
  s.steering_cmd = cmd.steering;
  s.v = st.speed;
  s.v_cmd = v_ref;
  if (run_) {
    auto& r = *run_;
    s.seq = r.seq++;
    s.t = r.t;
    r.t += params_.period_s;
    s.maneuver = r.maneuver_offset + r.maneuver;
    s.phase = r.phase;
    s.e_lat = r.fc.e_lat;
    writer_.push(r.id, s);
  } else {
    s.seq = idle_seq_++;
  }
  bool notify = false;
  {
    std::lock_guard lock(mutex_);
    latest_ = s;
    truck_state_ = st;
    if (clear_served > clear_served_) {
      clear_served_ = clear_served;
      notify = true;
    }
    if (run_ && view_) {
      view_->maneuver = s.maneuver;
      view_->phase = s.phase;
      view_->t = s.t;
      view_->samples = s.seq + 1;
    }
  }
  if (notify) state_published_.notify_all();
}

void ControlLoop::end_of_run(const TruckState& st, SteadyTime now) {
  if (!run_) return;
  if (run_->state == RunState::Completed) {
    finish("completed", "", st);
  } else if (run_->state == RunState::Stopping) {
    const double dt = params_.period_s;
    const bool fresh_standstill =
        st.speed_age_s < 3.0 * dt && std::abs(st.speed) < params_.standstill_speed;
    if (fresh_standstill) {
      finish(run_->end_status, run_->end_reason, st);
    } else if (now > run_->stop_deadline) {
      finish(run_->end_status,
             run_->end_reason + " (standstill not confirmed by the truck's feedback)", st);
    }
  }
}

}  // namespace dockpilot::server
