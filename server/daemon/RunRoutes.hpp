#pragma once

#include "daemon/HttpTypes.hpp"
#include "daemon/Router.hpp"

namespace dockpilot::server {

class App;

/// /api/v1/runs: start a run of a solved plan, list, get (with its live state), telemetry,
/// candump log, stop.
/// One member function per operation; the shared services (store, control loop, planners,
/// audit trail) are the App's (the composition root, which registers these routes).
class RunRoutes {
 public:
  explicit RunRoutes(App& app) : app_(app) {}
  RunRoutes(const RunRoutes&) = delete;
  RunRoutes& operator=(const RunRoutes&) = delete;

  /// Registers every operation of this resource on `router`, whose handlers call this object: it
  /// must not be called after this object is gone (App stops the server before it goes).
  void add_to(Router& router);

  /// POST /api/v1/runs: starts a run of a solved plan (201); typed refusals of
  /// ControlLoop::start_run become 409
  Response start(const Request& req, const PathParams& p, const Principal& who);
  /// GET /api/v1/runs
  Response list(const Request& req, const PathParams& p, const Principal& who);
  /// GET /api/v1/runs/{id}: the stored run plus its live state while active
  Response get(const Request& req, const PathParams& p, const Principal& who);
  /// GET /api/v1/runs/{id}/telemetry: stored samples from ?from_seq, at most ?limit
  Response telemetry(const Request& req, const PathParams& p, const Principal& who);
  /// GET /api/v1/runs/{id}/candump: the CAN log of a run on a CAN truck
  Response candump(const Request& req, const PathParams& p, const Principal& who);
  /// POST /api/v1/runs/{id}/stop: controlled stop of the active run (202)
  Response stop(const Request& req, const PathParams& p, const Principal& who);

 private:
  App& app_;
};

}  // namespace dockpilot::server
