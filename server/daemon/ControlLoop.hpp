#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "daemon/InterimTracker.hpp"
#include "daemon/ManeuverPath.hpp"
#include "daemon/Metrics.hpp"
#include "daemon/TelemetrySample.hpp"
#include "daemon/TelemetryWriter.hpp"
#include "model/PlantModel.hpp"

namespace dockpilot::server {

/// Metrics of a parking run (5.1). Lateral error at the truck rear axle forward, the trailer
/// axle in reverse.
struct RunMetrics {
  double ef_lat_m = 0.0;      ///< final lateral error
  double ef_beta_deg = 0.0;   ///< final truck heading error
  double ef_delta_deg = 0.0;  ///< final trailer heading error
  double mo_lat_m = 0.0;      ///< maximum |lateral error|
  double mae_lat_m = 0.0;     ///< mean |lateral error|
  double iae_lat = 0.0;       ///< integral of |lateral error| dt [m s]
  bool success = false;       ///< ef_lat < 0.10, ef_beta < 3, ef_delta < 3, MO < 0.4, MAE < 0.10
  nlohmann::json to_json() const;
};

/// The dedicated control thread: at a steady period (monotonic clock, overruns counted) it reads
/// the truck state, runs the maneuver state machine and the tracker for the active run, and
/// commands the truck, which here is the in-process PlantModel (until the CAN path exists).
/// Every sample of a run goes to the TelemetryWriter queue; the latest sample is published for
/// the WebSocket broadcaster. The loop never touches disk or network itself.
class ControlLoop {
 public:
  struct Params {
    double period_s = 0.01;
    double forward_speed = 1.0;  ///< [m/s]
    double reverse_speed = 0.6;  ///< [m/s]
    double decel = 0.5;          ///< [m/s^2] controlled stop
  };
  /// Called on the control thread for run events (started, maneuver switch, stop, end); must
  /// be quick (queue the event).
  using EventSink = std::function<void(nlohmann::json)>;

  ControlLoop(Params params, const VehicleParams& vehicle, const PlantOptions& plant,
              const TrailerAxleState& initial, Metrics& metrics, TelemetryWriter& writer,
              EventSink on_event);
  ~ControlLoop();

  void start();
  /// Stops the truck (controlled stop, bounded time), ends an active run as "aborted" with
  /// `reason`, and joins the thread.
  void shutdown(const std::string& reason);

  /// Starts executing `plan` as run `run_id`. False when a run is already active.
  bool start_run(const std::string& run_id, ExecutablePlan plan);
  /// Controlled stop of the active run; false when none is active.
  bool stop_run(const std::string& reason);
  /// Immediate zero-speed command, taken on the next period; ends the active run as
  /// "emergency_stopped".
  void emergency_stop(const std::string& who);

  std::optional<std::string> active_run() const;
  TelemetrySample latest() const;
  VehicleParams vehicle() const;
  /// Replaces the vehicle (the simulated truck keeps its pose); false while a run is active.
  bool set_vehicle(const VehicleParams& v);

  /// Live state of the active run for GET /runs/{id}.
  struct RunView {
    std::string run_id;
    int maneuver = -1;
    int maneuvers = 0;
    RunPhase phase = RunPhase::Idle;
    double t = 0.0;
    std::int64_t samples = 0;
  };
  std::optional<RunView> run_view() const;

 private:
  struct ActiveRun;
  void thread_main();
  void tick(double dt);
  void finish(const std::string& status, const std::string& reason);
  void begin_stop(const std::string& status, const std::string& reason, bool emergency);

  Params params_;
  Metrics& metrics_;
  TelemetryWriter& writer_;
  EventSink on_event_;

  mutable std::mutex mutex_;  // guards pending_, vehicle_ change, latest_, view_
  std::unique_ptr<ActiveRun> pending_;
  VehicleParams vehicle_;
  std::optional<VehicleParams> pending_vehicle_;
  std::unique_ptr<PlantModel> plant_;
  PlantOptions plant_options_;
  TelemetrySample latest_;
  std::optional<RunView> view_;
  bool run_active_ = false;  // guarded by mutex_: true from start_run until finish

  // Control-thread state.
  std::unique_ptr<ActiveRun> run_;
  std::int64_t idle_seq_ = 0;

  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> estop_requested_{false};
  std::string stop_reason_;  // guarded by mutex_
  std::atomic<bool> quit_{false};
  std::string quit_reason_;
  std::thread thread_;
};

}  // namespace dockpilot::server
