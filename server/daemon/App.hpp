#pragma once

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "daemon/Auth.hpp"
#include "daemon/Config.hpp"
#include "daemon/ControlLoop.hpp"
#include "daemon/DynamicObjectRoutes.hpp"
#include "daemon/EmergencyStopRoutes.hpp"
#include "daemon/EstopLatch.hpp"
#include "daemon/EventQueue.hpp"
#include "daemon/HistoryRoutes.hpp"
#include "daemon/IdGenerator.hpp"
#include "daemon/Metrics.hpp"
#include "daemon/PlanRoutes.hpp"
#include "daemon/PlannerPool.hpp"
#include "daemon/Router.hpp"
#include "daemon/RunRoutes.hpp"
#include "daemon/ScenarioRoutes.hpp"
#include "daemon/SchemaValidator.hpp"
#include "daemon/ServiceRoutes.hpp"
#include "daemon/Store.hpp"
#include "daemon/TelemetryHub.hpp"
#include "daemon/TelemetryWriter.hpp"
#include "daemon/VehicleRoutes.hpp"

namespace dockpilot::server {

/// The latch as the API and the telemetry show it: {latched, source, reason, at, by}.
nlohmann::json estop_json(const EstopLatchState& l);

/// Everything of dockpilotd except the network, the composition root: it builds the store,
/// planner pool and control loop, and registers the API routes, one class per resource
/// (ScenarioRoutes, PlanRoutes, RunRoutes, ...; the handlers are their member functions). Tests
/// drive it through router().handle() without a socket; the network layer (Server.cpp) serves
/// the same router.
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

  // Shared by the route classes (RunRoutes, PlanRoutes, ...): the services and the operations
  // every resource needs.
  PlannerPool& planners() { return *planners_; }
  EstopLatch& latch() { return latch_; }
  std::chrono::steady_clock::time_point started() const { return started_; }
  /// A new random id "<prefix><16 hex digits>".
  std::string new_id(const std::string& prefix) { return ids_.next(prefix); }
  /// Throws ApiError 422 naming the deepest failing field (SchemaValidator::validate).
  void validate(const std::string& schema, const nlohmann::json& doc) const;
  bool has_schema(const std::string& schema) const;
  /// Latches the emergency stop (first cause kept), stores it and tells the WebSocket clients.
  /// `persist_now`: stored before returning (API threads); else through the telemetry writer
  /// (the control thread never touches the disk).
  void latch_estop(const EstopLatchState& cause, bool persist_now);
  /// Throws ApiError 409 emergency_stop_latched while the emergency stop is latched.
  void refuse_if_latched() const;
  /// An event for the WebSocket clients (sent with the next telemetry_items()).
  void queue_event(nlohmann::json event) { events_.push(std::move(event)); }
  /// Appends to the audit trail (Store::add_audit) what `who` did. An action has taken effect
  /// when this is called: a store failure here is logged with the whole row (so the trail is at
  /// least in the log) and counted, never turned into an error response.
  void audit(const Principal& who, const Request& req, const std::string& action,
             const std::string& target, const std::string& detail);

 private:
  /// Every route: one object per resource, then the listed WebSocket route and the HMI's files.
  void register_routes();
  /// The vehicle stored by PUT /api/v1/vehicle, else the configuration file's.
  VehicleParams initial_vehicle();
  /// A finished plan job: its row (and its alternatives' rows) stored, an event queued.
  void on_plan_done(const PlanJob& job);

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

  IdGenerator ids_;
  EventQueue events_;

  std::unique_ptr<ServiceRoutes> service_routes_;
  std::unique_ptr<VehicleRoutes> vehicle_routes_;
  std::unique_ptr<DynamicObjectRoutes> dynamic_object_routes_;
  std::unique_ptr<HistoryRoutes> history_routes_;
  std::unique_ptr<EmergencyStopRoutes> emergency_stop_routes_;
  std::unique_ptr<ScenarioRoutes> scenario_routes_;
  std::unique_ptr<PlanRoutes> plan_routes_;
  std::unique_ptr<RunRoutes> run_routes_;

  bool shut_down_ = false;
  std::mutex shutdown_mutex_;
};

}  // namespace dockpilot::server
