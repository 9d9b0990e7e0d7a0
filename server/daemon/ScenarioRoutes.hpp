#pragma once

#include <nlohmann/json.hpp>

#include "daemon/HttpTypes.hpp"
#include "daemon/Router.hpp"
#include "daemon/Store.hpp"

namespace dockpilot::server {

class App;

/// /api/v1/scenarios: create, list, get, replace, delete; the seed scenes of a fresh store.
/// One member function per operation; the shared services (store, control loop, planners,
/// audit trail) are the App's (the composition root, which registers these routes).
class ScenarioRoutes {
 public:
  explicit ScenarioRoutes(App& app) : app_(app) {}
  ScenarioRoutes(const ScenarioRoutes&) = delete;
  ScenarioRoutes& operator=(const ScenarioRoutes&) = delete;

  /// Registers every operation of this resource on `router`, whose handlers call this object: it
  /// must not be called after this object is gone (App stops the server before it goes).
  void add_to(Router& router);

  /// GET /api/v1/scenarios
  Response list(const Request& req, const PathParams& p, const Principal& who);
  /// POST /api/v1/scenarios: 201 with Location
  Response create(const Request& req, const PathParams& p, const Principal& who);
  /// GET /api/v1/scenarios/{id}
  Response get(const Request& req, const PathParams& p, const Principal& who);
  /// PUT /api/v1/scenarios/{id}
  Response replace(const Request& req, const PathParams& p, const Principal& who);
  /// DELETE /api/v1/scenarios/{id}: 409 scenario_in_use while plans or runs name it
  Response remove(const Request& req, const PathParams& p, const Principal& who);
  /// Seed scenes ("seed_scenarios"): stored on the first start (an empty scenario table), so a
  /// fresh daemon has a scene to open in the HMI. A bad file stops the start naming file and
  /// field (std::runtime_error).
  void seed();

 private:
  App& app_;
  /// Validation: the scenes schema when present, then the fields the daemon itself relies on.
  void check(const nlohmann::json& body) const;
  /// Stores a checked scenario document under a new id.
  ScenarioRow insert(const nlohmann::json& body);
};

}  // namespace dockpilot::server
