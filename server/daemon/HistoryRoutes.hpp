#pragma once

#include "daemon/HttpTypes.hpp"
#include "daemon/Router.hpp"

namespace dockpilot::server {

class App;

/// What happened: /api/v1/events (the run and daemon events) and /api/v1/audit (who did
/// what; operators only).
/// One member function per operation; the shared services (store, control loop, planners,
/// audit trail) are the App's (the composition root, which registers these routes).
class HistoryRoutes {
 public:
  explicit HistoryRoutes(App& app) : app_(app) {}
  HistoryRoutes(const HistoryRoutes&) = delete;
  HistoryRoutes& operator=(const HistoryRoutes&) = delete;

  /// Registers every operation of this resource on `router`, whose handlers call this object: it
  /// must not be called after this object is gone (App stops the server before it goes).
  void add_to(Router& router);

  /// GET /api/v1/events: newest first, at most ?limit
  Response events(const Request& req, const PathParams& p, const Principal& who);
  /// GET /api/v1/audit: newest first, at most ?limit, from ?since
  Response audit(const Request& req, const PathParams& p, const Principal& who);

 private:
  App& app_;
};

}  // namespace dockpilot::server
