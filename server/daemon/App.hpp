#pragma once

#include <chrono>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "can/PiMutex.hpp"
#include "daemon/Auth.hpp"
#include "daemon/Config.hpp"
#include "daemon/ControlLoop.hpp"
#include "daemon/EstopLatch.hpp"
#include "daemon/Metrics.hpp"
#include "daemon/PlannerPool.hpp"
#include "daemon/Router.hpp"
#include "daemon/SchemaValidator.hpp"
#include "daemon/Store.hpp"
#include "daemon/TelemetryHub.hpp"
#include "daemon/TelemetryWriter.hpp"

namespace dockpilot::server {

/// The latch as the API and the telemetry show it: {latched, source, reason, at, by}.
nlohmann::json estop_json(const EstopLatchState& l);

/// Everything of dockpilotd except the network: store, planner pool, control loop, the API
/// routes. Tests drive it through router().handle() without a socket; the network layer
/// (Server.cpp) serves the same router.
class App {
 public:
  /// Opens and migrates the store, marks runs left active as aborted, builds the services and
  /// registers every route. Throws std::runtime_error on start-up failures.
  explicit App(const Config& config);
  ~App();

  /// Starts the control loop thread.
  void start();
  /// Stops the truck and ends an active run (aborted), cancels planning, flushes the store.
  /// Idempotent.
  void shutdown(const std::string& reason);

  const Router& router() const { return router_; }
  const Auth& auth() const { return auth_; }
  Metrics& metrics() { return metrics_; }
  TelemetryHub& hub() { return hub_; }
  Store& store() { return *store_; }
  TelemetryWriter& writer() { return *writer_; }
  ControlLoop& control() { return *control_; }
  const PlannerPool& planners() const { return *planners_; }
  const Config& config() const { return config_; }
  const std::vector<std::string>& recovered_runs() const { return recovered_runs_; }
  EstopLatchState estop_latch() const { return latch_.state(); }

  /// The state message plus queued events, built once for all WebSocket clients.
  std::vector<TelemetryItem> telemetry_items();
  /// The Foxglove advertise message (channel schemas from api/schemas).
  const std::string& foxglove_advertise() const { return foxglove_advertise_; }

 private:
  void register_misc_routes();
  void register_scenario_routes();
  void register_plan_routes();
  void register_run_routes();

  /// The vehicle stored by PUT /api/v1/vehicle, else the configuration file's.
  VehicleParams initial_vehicle();
  std::string new_id(const std::string& prefix);
  void validate(const std::string& schema, const nlohmann::json& doc) const;
  void on_plan_done(const PlanJob& job);
  /// Latches the emergency stop (first cause kept), stores it and tells the WebSocket clients.
  /// `persist_now`: stored before returning (API threads); else through the telemetry writer
  /// (the control thread never touches the disk).
  void latch_estop(const EstopLatchState& cause, bool persist_now);
  /// Throws ApiError 409 emergency_stop_latched while the emergency stop is latched.
  void refuse_if_latched() const;
  /// The start of a plan request with from_truck: the truck's measured pose (trailer axle);
  /// 409 when no truck state is known, its feedback is faulty or it is moving.
  TrailerAxleState truck_start_for_plan();
  void queue_event(nlohmann::json event);
  /// Appends to the audit trail (Store::add_audit) what `who` did. An action has taken effect
  /// when this is called: a store failure here is logged with the whole row (so the trail is at
  /// least in the log) and counted, never turned into an error response.
  void audit(const Principal& who, const Request& req, const std::string& action,
             const std::string& target, const std::string& detail);
  nlohmann::json plan_view(const std::string& id, bool with_tree);

  Config config_;
  Auth auth_;
  Router router_;
  Metrics metrics_;
  TelemetryHub hub_;
  std::unique_ptr<SchemaValidator> schemas_;
  std::unique_ptr<Store> store_;
  std::unique_ptr<TelemetryWriter> writer_;
  std::unique_ptr<ControlLoop> control_;
  std::unique_ptr<PlannerPool> planners_;
  std::vector<std::string> recovered_runs_;
  EstopLatch latch_;
  std::string foxglove_advertise_;
  std::chrono::steady_clock::time_point started_;

  std::mutex id_mutex_;
  std::mt19937_64 id_rng_;

  can::PiMutex events_mutex_;  // queue_event() on the control thread: priority inheritance
  std::vector<nlohmann::json> events_;

  std::mutex dyn_mutex_;
  nlohmann::json dynamic_objects_ = nlohmann::json::array();
  std::string dynamic_updated_at_;

  bool shut_down_ = false;
  std::mutex shutdown_mutex_;
};

}  // namespace dockpilot::server
