#include "daemon/ControlLoop.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

#include <SQLiteCpp/SQLiteCpp.h>
#include <spdlog/spdlog.h>

#include "daemon/Store.hpp"

namespace dockpilot::server {

using nlohmann::json;
using clock_type = std::chrono::steady_clock;

json RunMetrics::to_json() const {
  return {{"ef_lat_m", ef_lat_m}, {"ef_beta_deg", ef_beta_deg}, {"ef_delta_deg", ef_delta_deg},
          {"mo_lat_m", mo_lat_m}, {"mae_lat_m", mae_lat_m},     {"iae_lat", iae_lat},
          {"success", success}};
}

struct ControlLoop::ActiveRun {
  std::shared_ptr<const std::string> id;
  ExecutablePlan plan;
  std::size_t maneuver = 0;
  RunPhase phase = RunPhase::SteeringAtStandstill;
  double hint_s = 0.0;
  double t = 0.0;           // [s] since the run started
  double maneuver_t = 0.0;  // [s] since the current maneuver started moving
  std::int64_t seq = 0;
  double v_cmd = 0.0;
  double steering_cmd = 0.0;
  double e_lat = 0.0;
  // Error statistics while moving.
  double max_abs_e = 0.0, sum_abs_e = 0.0, iae = 0.0;
  std::int64_t n_e = 0;
  // Stopping.
  bool stopping = false;
  bool emergency = false;
  std::string end_status, end_reason;
};

ControlLoop::ControlLoop(Params params, const VehicleParams& vehicle, const PlantOptions& plant,
                         const TrailerAxleState& initial, Metrics& metrics, TelemetryWriter& writer,
                         EventSink on_event)
    : params_(params),
      metrics_(metrics),
      writer_(writer),
      on_event_(std::move(on_event)),
      vehicle_(vehicle),
      plant_options_(plant) {
  plant_options_.dt = params_.period_s;
  plant_ = std::make_unique<PlantModel>(vehicle_, plant_options_, to_truck_axle(initial, vehicle_));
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

bool ControlLoop::start_run(const std::string& run_id, ExecutablePlan plan) {
  std::lock_guard lock(mutex_);
  if (run_active_) return false;
  auto r = std::make_unique<ActiveRun>();
  r->id = std::make_shared<const std::string>(run_id);
  r->plan = std::move(plan);
  pending_ = std::move(r);
  run_active_ = true;
  stop_requested_.store(false);
  estop_requested_.store(false);
  view_ = RunView{
      run_id, 0, static_cast<int>(pending_->plan.maneuvers.size()), RunPhase::SteeringAtStandstill,
      0.0,    0};
  return true;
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
  // Applied by the control thread on its next period (it owns plant_).
  vehicle_ = v;
  pending_vehicle_ = v;
  return true;
}

void ControlLoop::thread_main() {
  const auto period = std::chrono::duration_cast<clock_type::duration>(
      std::chrono::duration<double>(params_.period_s));
  auto next = clock_type::now();
  auto last_start = next;
  bool first = true;
  bool quitting = false;
  auto quit_deadline = clock_type::now();
  for (;;) {
    std::this_thread::sleep_until(next);
    const auto start = clock_type::now();
    if (!first) {
      const auto p =
          std::chrono::duration_cast<std::chrono::nanoseconds>(start - last_start).count();
      metrics_.control_period_seconds.observe(static_cast<double>(p) * 1e-9);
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
      if (run_) begin_stop("aborted", reason, false);
    }
    tick(params_.period_s);
    metrics_.control_ticks.fetch_add(1, std::memory_order_relaxed);
    if (quitting) {
      // Leave once the truck stands still (the run then has ended), or after the deadline.
      const bool standstill = std::abs(plant_->speed()) < 1e-3;
      bool pending;
      {
        std::lock_guard lock(mutex_);
        pending = pending_ != nullptr;
      }
      if ((standstill && !run_ && !pending) || clock_type::now() > quit_deadline) {
        if (run_) finish("aborted", "daemon stopped before the truck came to rest");
        break;
      }
    }

    next += period;
    const auto end = clock_type::now();
    if (end > next) {
      metrics_.control_deadline_misses.fetch_add(1, std::memory_order_relaxed);
      // Never burst to catch up: resume the grid from now.
      if (end > next + period) next = end;
    }
  }
}

void ControlLoop::begin_stop(const std::string& status, const std::string& reason, bool emergency) {
  if (!run_ || (run_->stopping && !(emergency && !run_->emergency))) return;
  run_->stopping = true;
  run_->emergency = emergency || run_->emergency;
  run_->end_status = status;
  run_->end_reason = reason;
  run_->phase = RunPhase::Stopping;
  on_event_({{"type", "event"},
             {"kind", emergency ? "emergency_stop" : "stopping"},
             {"run_id", *run_->id},
             {"message", reason}});
}

void ControlLoop::finish(const std::string& status, const std::string& reason) {
  auto& r = *run_;
  const auto& goal = r.plan.goal;
  const VehicleParams vehicle = plant_->params();
  const TruckAxleState truck = plant_->measured();
  const TrailerAxleState trailer = plant_->measured_trailer();
  RunMetrics m;
  const bool last_reverse = r.plan.maneuvers.back().reverse;
  double gx, gy, px, py;
  if (last_reverse) {
    gx = goal.x, gy = goal.y, px = trailer.x, py = trailer.y;
  } else {
    TruckAxleState g = to_truck_axle(goal, vehicle);
    gx = g.x, gy = g.y, px = truck.x, py = truck.y;
  }
  // Lateral offset from the goal's axis (goal trailer heading delta).
  m.ef_lat_m = std::abs(-(px - gx) * std::sin(goal.delta) + (py - gy) * std::cos(goal.delta));
  m.ef_beta_deg = std::abs(wrap_angle(truck.beta - goal.beta)) * 180.0 / std::numbers::pi;
  m.ef_delta_deg = std::abs(wrap_angle(truck.delta - goal.delta)) * 180.0 / std::numbers::pi;
  m.mo_lat_m = r.max_abs_e;
  m.mae_lat_m = r.n_e ? r.sum_abs_e / static_cast<double>(r.n_e) : 0.0;
  m.iae_lat = r.iae;
  m.success = m.ef_lat_m < 0.10 && m.ef_beta_deg < 3.0 && m.ef_delta_deg < 3.0 &&
              m.mo_lat_m < 0.4 && m.mae_lat_m < 0.10;
  std::string final_status = status, final_reason = reason;
  if (status == "completed") {
    final_status = m.success ? "parked" : "failed";
    if (!m.success) final_reason = "plan completed outside the success criteria of 5.1";
  }
  const json mj = m.to_json();
  const std::string id = *r.id;
  const std::string ended = Store::now_iso();
  writer_.push_action([id, final_status, final_reason, mj, ended](SQLite::Database& db) {
    SQLite::Statement u(
        db, "UPDATE runs SET status = ?, reason = ?, metrics = ?, ended_at = ? WHERE id = ?");
    u.bind(1, final_status);
    if (final_reason.empty())
      u.bind(2);
    else
      u.bind(2, final_reason);
    u.bind(3, mj.dump());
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
  spdlog::info("run {} ended {} {}", id, final_status, final_reason);
  run_.reset();
  std::lock_guard lock(mutex_);
  run_active_ = false;
  view_.reset();
}

void ControlLoop::tick(double dt) {
  // 1. Commands from the API.
  {
    std::lock_guard lock(mutex_);
    if (pending_vehicle_ && !run_) {
      plant_ = std::make_unique<PlantModel>(*pending_vehicle_, plant_options_, plant_->truth());
      pending_vehicle_.reset();
    }
    if (pending_) {
      run_ = std::move(pending_);
      // Simulated truck: it is placed at the plan's start (a real truck starts where it is).
      const auto& m0 = run_->plan.maneuvers.front();
      plant_ = std::make_unique<PlantModel>(
          vehicle_, plant_options_, to_truck_axle(m0.start, vehicle_), plant_->steering(), 0.0);
      metrics_.runs_started.fetch_add(1);
      on_event_({{"type", "event"},
                 {"kind", "run_started"},
                 {"run_id", *run_->id},
                 {"maneuvers", run_->plan.maneuvers.size()}});
    }
  }
  const TruckAxleState truck = plant_->measured();
  const TrailerAxleState trailer = plant_->measured_trailer();
  const double steering = plant_->steering();
  const double speed = plant_->speed();
  PlantCommand cmd;
  cmd.steering = steering;
  cmd.speed = 0.0;

  if (run_) {
    auto& r = *run_;
    if (estop_requested_.exchange(false)) {
      std::string why;
      {
        std::lock_guard lock(mutex_);
        why = stop_reason_;
      }
      begin_stop("emergency_stopped", why, true);
    }
    if (stop_requested_.exchange(false)) {
      std::string why;
      {
        std::lock_guard lock(mutex_);
        why = stop_reason_;
      }
      begin_stop("stopped", why, false);
    }
    const auto& path = r.plan.maneuvers[r.maneuver];
    const double gx = path.reverse ? trailer.x : truck.x;
    const double gy = path.reverse ? trailer.y : truck.y;
    const auto proj = path.project(gx, gy, r.hint_s);
    r.e_lat = proj.e_lat;

    if (r.stopping) {
      cmd.steering = r.steering_cmd;
      if (r.emergency) {
        r.v_cmd = 0.0;
      } else {
        const double mag = std::max(0.0, std::abs(r.v_cmd) - params_.decel * dt);
        r.v_cmd = std::copysign(mag, r.v_cmd);
      }
      cmd.speed = r.v_cmd;
    } else if (r.phase == RunPhase::SteeringAtStandstill) {
      r.steering_cmd = std::clamp(path.initial_steering, -plant_->params().alpha_max,
                                  plant_->params().alpha_max);
      cmd.steering = r.steering_cmd;
      r.v_cmd = 0.0;
      if (std::abs(steering - r.steering_cmd) < 0.005 && std::abs(speed) < 1e-3) {
        r.phase = RunPhase::Driving;
        r.hint_s = path.project(gx, gy, 0.0, 1.0).s;
        r.maneuver_t = 0.0;
      }
    } else {
      r.hint_s = std::max(r.hint_s, proj.s);
      const double remaining = path.length() - proj.s;
      InterimTracker tracker(plant_->params());
      r.steering_cmd = tracker.steering(path, truck, proj);
      const double cruise = path.reverse ? params_.reverse_speed : params_.forward_speed;
      const double v_brake = std::sqrt(2.0 * params_.decel * std::max(remaining, 0.0));
      double target = std::min(cruise, std::max(v_brake, 0.05));
      if (remaining <= 0.005) target = 0.0;
      // Ramp up at the braking deceleration too (comfort), down as the braking curve says.
      const double mag = std::min(target, std::abs(r.v_cmd) + params_.decel * dt);
      r.v_cmd = path.reverse ? -mag : mag;
      r.phase = v_brake < cruise ? RunPhase::Braking : RunPhase::Driving;
      cmd.steering = r.steering_cmd;
      cmd.speed = r.v_cmd;
      r.maneuver_t += dt;
      const double abs_e = std::abs(proj.e_lat);
      r.max_abs_e = std::max(r.max_abs_e, abs_e);
      r.sum_abs_e += abs_e;
      r.iae += abs_e * dt;
      ++r.n_e;
      const double gamma = hitch_angle(truck.beta, truck.delta);
      if (std::abs(gamma) > plant_->params().gamma_max) {
        begin_stop("failed", "hitch angle beyond gamma_max", false);
      } else if (abs_e > 2.0) {
        begin_stop("failed", "lateral error above 2 m", false);
      } else if (r.maneuver_t > 3.0 * path.length() / cruise + 30.0) {
        begin_stop("failed", "maneuver took too long", false);
      } else if (target == 0.0 && std::abs(speed) < 1e-3) {
        // Maneuver done: next one, or the run is complete.
        if (r.maneuver + 1 < r.plan.maneuvers.size()) {
          ++r.maneuver;
          r.phase = RunPhase::SteeringAtStandstill;
          r.hint_s = 0.0;
          on_event_({{"type", "event"},
                     {"kind", "maneuver"},
                     {"run_id", *r.id},
                     {"maneuver", r.maneuver}});
        } else {
          r.phase = RunPhase::Done;
        }
      }
    }
    if (r.stopping) cmd.speed = r.v_cmd;
  }

  plant_->step(cmd);

  TelemetrySample s;
  s.truck = truck;
  s.trailer = trailer;
  s.steering = steering;
  s.steering_cmd = cmd.steering;
  s.v = speed;
  s.v_cmd = cmd.speed;
  if (run_) {
    auto& r = *run_;
    s.seq = r.seq++;
    s.t = r.t;
    r.t += dt;
    s.maneuver = static_cast<int>(r.maneuver);
    s.phase = r.phase;
    s.e_lat = r.e_lat;
    writer_.push(r.id, s);
  } else {
    s.seq = idle_seq_++;
  }
  {
    std::lock_guard lock(mutex_);
    latest_ = s;
    if (run_ && view_) {
      view_->maneuver = s.maneuver;
      view_->phase = s.phase;
      view_->t = s.t;
      view_->samples = s.seq + 1;
    }
  }
  if (run_) {
    if (run_->phase == RunPhase::Done) {
      finish("completed", "");
    } else if (run_->stopping && std::abs(plant_->speed()) < 1e-3 && std::abs(run_->v_cmd) < 1e-9) {
      finish(run_->end_status, run_->end_reason);
    }
  }
}

}  // namespace dockpilot::server
