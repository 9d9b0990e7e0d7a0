#pragma once

#include "daemon/HttpTypes.hpp"
#include "daemon/Router.hpp"

namespace dockpilot::server {

class App;

/// /api/v1/vehicle: read and replace the vehicle (stored, so a restart keeps it).
/// One member function per operation; the shared services (store, control loop, planners,
/// audit trail) are the App's (the composition root, which registers these routes).
class VehicleRoutes {
 public:
  explicit VehicleRoutes(App& app) : app_(app) {}
  VehicleRoutes(const VehicleRoutes&) = delete;
  VehicleRoutes& operator=(const VehicleRoutes&) = delete;

  /// Registers every operation of this resource on `router`, whose handlers call this object: it
  /// must not be called after this object is gone (App stops the server before it goes).
  void add_to(Router& router);

  /// GET /api/v1/vehicle
  Response get(const Request& req, const PathParams& p, const Principal& who);
  /// PUT /api/v1/vehicle: 409 run_active while a run is active
  Response replace(const Request& req, const PathParams& p, const Principal& who);

 private:
  App& app_;
};

}  // namespace dockpilot::server
