#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "daemon/HttpTypes.hpp"
#include "daemon/Router.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"

namespace dockpilot::server {

class App;

/// /api/v1/plans: submit (202; planned on the PlannerPool), list, get with status, plan,
/// stats and tree, cancel.
/// One member function per operation; the shared services (store, control loop, planners,
/// audit trail) are the App's (the composition root, which registers these routes).
class PlanRoutes {
 public:
  explicit PlanRoutes(App& app) : app_(app) {}
  PlanRoutes(const PlanRoutes&) = delete;
  PlanRoutes& operator=(const PlanRoutes&) = delete;

  /// Registers every operation of this resource on `router`, whose handlers call this object: it
  /// must not be called after this object is gone (App stops the server before it goes).
  void add_to(Router& router);

  /// POST /api/v1/plans: 202 with Location; 503 with Retry-After when the queue is full
  Response submit(const Request& req, const PathParams& p, const Principal& who);
  /// GET /api/v1/plans
  Response list(const Request& req, const PathParams& p, const Principal& who);
  /// GET /api/v1/plans/{id}: ?tree=true adds the search tree
  Response get(const Request& req, const PathParams& p, const Principal& who);
  /// DELETE /api/v1/plans/{id}
  Response cancel(const Request& req, const PathParams& p, const Principal& who);

 private:
  App& app_;
  /// The plan as the API shows it: the live job while queued or running, else the stored row.
  /// Throws ApiError 404.
  nlohmann::json plan_view(const std::string& id, bool with_tree);
  /// The start of a plan request with from_truck: the truck's measured pose (trailer axle);
  /// 409 when no truck state is known, its feedback is faulty or it is moving.
  TrailerAxleState truck_start_for_plan();
};

}  // namespace dockpilot::server
