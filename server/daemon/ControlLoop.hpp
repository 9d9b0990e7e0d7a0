#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "can/PiMutex.hpp"
#include "daemon/Metrics.hpp"
#include "daemon/OnlineReplanner.hpp"
#include "daemon/RunStartError.hpp"
#include "daemon/TelemetrySample.hpp"
#include "daemon/TelemetryWriter.hpp"
#include "daemon/Truck.hpp"
#include "dockpilot/control/SteeringLimiter.hpp"
#include "dockpilot/execution/PlanFollower.hpp"

namespace dockpilot::server {

/// (5.1) metrics of a run as stored and served: core's ExecutionMetrics (the same figures as
/// `dockpilot run`), plus how the run ended.
nlohmann::json execution_metrics_json(const ExecutionMetrics& m);

/// The dedicated control thread: at a steady period (monotonic clock, overruns counted) it reads
/// the truck, runs the safety checks, then core's PlanFollower (maneuver state machine of 6.3.1,
/// forward/reverse controllers and longitudinal control of chapter 5) for the active run, and
/// commands the truck - the in-process plant ("sim") or a truck on CAN. Every sample of a run goes
/// to the TelemetryWriter queue; the latest sample is published for the WebSocket broadcaster. The
/// loop never touches disk or the network API itself.
///
/// Safety (issue 7): feedback older than the truck's timeout, a checksum or alive-counter error, a
/// fault the truck reports, a driver override or |hitch angle| > gamma_max bring the truck to a
/// controlled stop at safety_decel and end the run as "safety_stopped" with the reason; steering
/// commands pass a SteeringLimiter (angle and rate bounds of the vehicle) before every send.
///
/// Online replanning (4.3.3): a run started with its scene gets an OnlineReplanner (its own
/// thread). Every period the loop publishes the truck's state to it and reads its latest verdict:
/// a predicted collision ahead brakes the truck at the verdict's deceleration along the
/// trajectory (emergency deceleration when a smooth stop is too late) and holds it: the run is
/// paused, not ended; a switch or a resumption replaces the follower with the one the replanner
/// built; every change is a "replanning" event (WebSocket, and the store's events). With moving
/// objects pushed and no verdict for max_verdict_age_s, the truck is stopped the same way.
class ControlLoop {
 public:
  struct Params {
    double period_s = 0.01;           ///< [s] 100 Hz
    /// [-] periods per wall period_s (the simulated truck only, setting "sim/time_scale"); every
    /// period still advances the run by period_s
    double time_scale = 1.0;
    double decel = 0.5;               ///< [m/s^2] operator's controlled stop
    double safety_decel = 2.0;        ///< [m/s^2] controlled stop on a fault
    double estop_decel = 3.0;         ///< [m/s^2] emergency stop (the truck may brake harder)
    double standstill_speed = 0.005;  ///< [m/s] |v| below this (fresh feedback) is a standstill
    double max_start_offset = 1.0;    ///< [m] a real truck this far from the plan start: refused
    double max_start_heading = 0.2;   ///< [rad] same for the heading
    /// SCHED_FIFO priority of the control and CAN threads, 0 = normal scheduling (refused by the
    /// OS without CAP_SYS_NICE: logged, the daemon carries on). The daemon's default, so that
    /// the configuration does not declare a second one ("control/realtime_priority").
    int realtime_priority = 20;
    ExecutionParams execution;        ///< controllers, state machine, 5.1 criteria
    OnlineReplanner::Params online;   ///< the online replanner of the runs
    /// [s] with moving objects pushed, a verdict older than this stops the truck [1.0]
    double max_verdict_age_s = 1.0;
  };
  /// Called on the control thread for run events (started, maneuver switch, stop, end); must
  /// be quick (queue the event).
  using EventSink = std::function<void(nlohmann::json)>;
  /// Called on the control thread when a fault must latch the emergency stop: `source` "fault"
  /// (the feedback failed during a run), "bus" (the truck reported a fault during a run) or
  /// "control_loop" (a period threw). Must be quick (no I/O).
  using LatchSink = std::function<void(const std::string& source, const std::string& reason)>;

  ControlLoop(Params params, const VehicleParams& vehicle, std::unique_ptr<Truck> truck,
              Metrics& metrics, TelemetryWriter& writer, EventSink on_event);
  ~ControlLoop();

  /// Before start(): where latching faults go (none by default).
  void set_latch_sink(LatchSink sink) { on_latch_ = std::move(sink); }
  void start();
  /// Stops the truck (controlled stop, bounded time), ends an active run as "aborted" with
  /// `reason`, and joins the thread.
  void shutdown(const std::string& reason);

  /// Starts executing `plan` (solved, with a speed profile) as run `run_id`; `candump_path`
  /// non-empty: every CAN frame of the run is logged there; `scene`: the plan's scene (static
  /// environment, slot), the run is then replanned online around the pushed moving objects
  /// (nullopt: not, e.g. a plan without a scene). Returns why not when the run cannot start: a
  /// run is active, the plan is empty, or the truck is not ready (no or faulty feedback, driver
  /// override, a real truck away from the plan's start).
  std::optional<RunStartError> start_run(const std::string& run_id, Plan plan,
                                         const std::string& candump_path,
                                         std::optional<Scenario> scene = std::nullopt);
  /// The online replanner (moving objects go to it).
  OnlineReplanner& replanner() { return *replanner_; }
  /// Controlled stop of the active run; false when none is active.
  bool stop_run(const std::string& reason);
  /// Emergency stop: onto the bus at once (CAN) and commanded every period until the truck stands
  /// still; ends the active run as "emergency_stopped".
  void emergency_stop(const std::string& who);

  std::optional<std::string> active_run() const;
  TelemetrySample latest() const;
  VehicleParams vehicle() const;
  /// Replaces the vehicle (the simulated truck keeps its pose); false while a run is active.
  bool set_vehicle(const VehicleParams& v);
  /// "sim", "unix" or "socketcan".
  std::string transport() const { return transport_; }
  /// The truck's state at the last period (for /health and the run-start checks).
  TruckState truck_state() const;

  /// [m/s] |v| below this (fresh feedback) is a standstill.
  double standstill_speed() const { return params_.standstill_speed; }
  /// For the reset of a latched emergency stop: forgets the truck's latched feedback errors
  /// (checksum, counter; as at a run start) on the control thread and returns the truck's state
  /// of the first period after that, so a fault still present shows and a past one does not.
  /// Without the control thread running (or after `timeout`): the last state known.
  TruckState truck_state_after_clearing_faults(std::chrono::milliseconds timeout);

  /// Live state of the active run for GET /runs/{id}.
  struct RunView {
    std::string run_id;
    int maneuver = -1;
    int maneuvers = 0;
    RunPhase phase = RunPhase::Idle;
    double t = 0.0;
    std::int64_t samples = 0;
    /// Non-empty while the online replanner holds the truck (why), e.g. a predicted collision.
    std::string paused;
  };
  std::optional<RunView> run_view() const;

 private:
  static constexpr int kGuardEvery = 5;  ///< control periods between footprint predictions
  struct ActiveRun;
  enum class StopKind { Operator = 0, Safety = 1, Emergency = 2 };
  /// The one state of the active run. Following -> Completed (the follower ended Completed:
  /// finished after that period's sample); Following <-> Braking -> Held (the online replanner's
  /// stop: braking along the trajectory, then standing until it lets the truck go on, 4.3.3);
  /// Held -> Following (the replanner resumes the trajectory or switches to a new one);
  /// any -> Stopping (operator, safety or emergency stop, StopKind; ends at standstill).
  enum class RunState { Following, Completed, Braking, Held, Stopping };
  /// Why the online replanner brakes or holds the truck (RunState::Braking / Held).
  enum class BrakeCause {
    Verdict,    ///< a stop verdict (smooth, or emergency once the truck is held)
    Emergency,  ///< an emergency-stop verdict before standstill: emergency deceleration
    Stale,      ///< no fresh verdict with moving objects pushed
  };
  /// What tick() took from the API threads for this period.
  struct Requests {
    VehicleParams vehicle;
    std::uint64_t clear_served = 0;  ///< fault-clear request served this period (0: none)
  };
  void thread_main();
  /// One control period: the named steps below, in this order.
  void tick(SteadyTime now, double measured_period);
  /// Fault clearing, a new vehicle and a pending run from the API (they apply between runs).
  Requests take_requests(SteadyTime now);
  /// Emergency and operator stops requested by the API.
  void take_stop_requests(const TruckState& st, SteadyTime now);
  /// Feedback faults, driver override, hitch angle, predicted footprint contact.
  void safety_checks(const TruckState& st, const VehicleParams& vehicle, SteadyTime now);
  /// The period's truck command from the run state (limited, sent); returns v_ref [m/s].
  double command(const TruckState& st, const VehicleParams& vehicle, SteadyTime now,
                 TruckCommand& cmd);
  /// The period's telemetry sample: writer queue (runs), latest_, truck_state_, run view.
  void publish(const TruckState& st, const VehicleParams& vehicle, const TruckCommand& cmd,
               double v_ref, std::uint64_t clear_served);
  /// Finishes a completed run, or a stopping one at standstill or its deadline.
  void end_of_run(const TruckState& st, SteadyTime now);
  /// [m/s^2] the deceleration of a stop of `kind`.
  double stop_decel(StopKind kind) const;
  void finish(const std::string& status, const std::string& reason, const TruckState& st);
  void tick_failed(const std::string& what, SteadyTime now);
  void begin_stop(StopKind kind, const std::string& status, const std::string& reason,
                  const TruckState& st, SteadyTime evidence);
  /// Publishes the truck to the online replanner and applies its latest verdict.
  void online_step(const TruckState& st, SteadyTime now);
  /// A change of the online state: event on the WebSocket and in the store, the run's view.
  void online_event(const std::string& action, const std::string& message, bool paused);

  Params params_;
  Metrics& metrics_;
  TelemetryWriter& writer_;
  EventSink on_event_;
  LatchSink on_latch_;
  std::unique_ptr<Truck> truck_;
  std::string transport_;
  std::unique_ptr<OnlineReplanner> replanner_;

  // guards pending_, vehicle_ change, latest_, view_, truck_state_; shared by the control thread
  // and the API threads, hence priority inheritance
  mutable can::PiMutex mutex_;
  std::unique_ptr<ActiveRun> pending_;
  VehicleParams vehicle_;
  std::optional<VehicleParams> pending_vehicle_;
  TelemetrySample latest_;
  TruckState truck_state_;
  std::optional<RunView> view_;
  bool run_active_ = false;  // guarded by mutex_: true from start_run until finish
  // truck_state_after_clearing_faults(): requests (API) and the request the last published
  // truck_state_ was read after (control thread), both guarded by mutex_.
  std::uint64_t clear_requested_ = 0, clear_served_ = 0;
  std::condition_variable_any state_published_;

  // Control-thread state.
  std::unique_ptr<ActiveRun> run_;
  std::int64_t idle_seq_ = 0;
  SteeringLimiter limiter_;
  TruckCommand last_cmd_;
  bool estop_active_ = false;  // emergency stop without a run: braking until standstill
  SteadyTime estop_deadline_{};

  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> estop_requested_{false};
  std::string stop_reason_;  // guarded by mutex_
  std::atomic<bool> quit_{false};
  std::string quit_reason_;
  std::thread thread_;
};

}  // namespace dockpilot::server
