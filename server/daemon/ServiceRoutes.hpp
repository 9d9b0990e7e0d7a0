#pragma once

#include "daemon/HttpTypes.hpp"
#include "daemon/Router.hpp"

namespace dockpilot::server {

class App;

/// The daemon itself: /api/v1/health (public), /api/v1/whoami, /metrics (Prometheus text).
/// One member function per operation; the shared services (store, control loop, planners,
/// audit trail) are the App's (the composition root, which registers these routes).
class ServiceRoutes {
 public:
  explicit ServiceRoutes(App& app) : app_(app) {}
  ServiceRoutes(const ServiceRoutes&) = delete;
  ServiceRoutes& operator=(const ServiceRoutes&) = delete;

  /// Registers every operation of this resource on `router`, whose handlers call this object: it
  /// must not be called after this object is gone (App stops the server before it goes).
  void add_to(Router& router);

  /// GET /api/v1/health: public: status, versions, uptime, the truck and the latch
  Response health(const Request& req, const PathParams& p, const Principal& who);
  /// GET /api/v1/whoami
  Response whoami(const Request& req, const PathParams& p, const Principal& who);
  /// GET /metrics: Prometheus text format 0.0.4
  Response metrics(const Request& req, const PathParams& p, const Principal& who);

 private:
  App& app_;
};

}  // namespace dockpilot::server
