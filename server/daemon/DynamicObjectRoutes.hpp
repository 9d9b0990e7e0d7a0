#pragma once

#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "daemon/HttpTypes.hpp"
#include "daemon/Router.hpp"

namespace dockpilot::server {

class App;

/// /api/v1/dynamic-objects: the moving objects pushed for the online replanner (4.3.3), as
/// pushed (the document) and as the replanner takes them (PushedObject).
/// One member function per operation; the shared services (store, control loop, planners,
/// audit trail) are the App's (the composition root, which registers these routes).
class DynamicObjectRoutes {
 public:
  explicit DynamicObjectRoutes(App& app) : app_(app) {}
  DynamicObjectRoutes(const DynamicObjectRoutes&) = delete;
  DynamicObjectRoutes& operator=(const DynamicObjectRoutes&) = delete;

  /// Registers every operation of this resource on `router`, whose handlers call this object: it
  /// must not be called after this object is gone (App stops the server before it goes).
  void add_to(Router& router);

  /// GET /api/v1/dynamic-objects: the last pushed document and when
  Response list(const Request& req, const PathParams& p, const Principal& who);
  /// POST /api/v1/dynamic-objects: replaces every object (202); 409 beyond the maximum
  Response push(const Request& req, const PathParams& p, const Principal& who);
  /// DELETE /api/v1/dynamic-objects/{id}: one object gone, the others stay
  Response remove(const Request& req, const PathParams& p, const Principal& who);

 private:
  App& app_;
  std::mutex mutex_;  // guards objects_, updated_at_
  nlohmann::json objects_ = nlohmann::json::array();
  std::string updated_at_;  ///< ISO time of the last change, "" before any
};

}  // namespace dockpilot::server
