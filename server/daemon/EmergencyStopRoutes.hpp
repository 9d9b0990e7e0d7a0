#pragma once

#include "daemon/HttpTypes.hpp"
#include "daemon/Router.hpp"

namespace dockpilot::server {

class App;

/// /api/v1/emergency-stop: stop the truck at once (any valid token; the stop latches) and the
/// deliberate reset of the latch (operators; the truck standing, the fault gone).
/// One member function per operation; the shared services (store, control loop, planners,
/// audit trail) are the App's (the composition root, which registers these routes).
class EmergencyStopRoutes {
 public:
  explicit EmergencyStopRoutes(App& app) : app_(app) {}
  EmergencyStopRoutes(const EmergencyStopRoutes&) = delete;
  EmergencyStopRoutes& operator=(const EmergencyStopRoutes&) = delete;

  /// Registers every operation of this resource on `router`, whose handlers call this object: it
  /// must not be called after this object is gone (App stops the server before it goes).
  void add_to(Router& router);

  /// POST /api/v1/emergency-stop: 202; latches the emergency stop
  Response stop(const Request& req, const PathParams& p, const Principal& who);
  /// POST /api/v1/emergency-stop/reset: 200; 409 while a run stops, the truck moves or the fault is
  /// present
  Response reset(const Request& req, const PathParams& p, const Principal& who);

 private:
  App& app_;
};

}  // namespace dockpilot::server
