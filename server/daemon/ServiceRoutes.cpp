// The daemon itself: health (public), whoami, Prometheus metrics.
#include "daemon/ServiceRoutes.hpp"

#include <chrono>

#include "daemon/App.hpp"

namespace dockpilot::server {

using nlohmann::json;

static json truck_state_json(const TruckState& t) {
  return {{"ready", t.ready},
          {"fault", t.fault.empty() ? json(nullptr) : json(t.fault)},
          {"driver_override", t.driver_override},
          {"speed", t.speed},
          {"steering", t.steering}};
}

void ServiceRoutes::add_to(Router& router) {
  router.add("GET", "/api/v1/health", Role::None, bind_handler(this, &ServiceRoutes::health));
  // Who the token belongs to: the HMI signs in with it and hides operator controls from viewers.
  router.add("GET", "/api/v1/whoami", Role::Viewer, bind_handler(this, &ServiceRoutes::whoami));
  router.add("GET", "/metrics", Role::Viewer, bind_handler(this, &ServiceRoutes::metrics));
}

Response ServiceRoutes::health(const Request&, const PathParams&, const Principal&) {
  const double up =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - app_.started()).count();
  auto run = app_.control().active_run();
  return json_response(200, {{"status", "ok"},
                             {"service", "dockpilotd"},
                             {"version", "0.1.0"},
                             {"schema_version", app_.store().schema_version()},
                             {"uptime_s", up},
                             {"active_run", run ? json(*run) : json(nullptr)},
                             {"truck", app_.config().can.transport},
                             {"truck_state", truck_state_json(app_.control().truck_state())},
                             {"emergency_stop", estop_json(app_.latch().state())}});
}

Response ServiceRoutes::whoami(const Request&, const PathParams&, const Principal& who) {
  return json_response(200, {{"name", who.name}, {"role", role_name(who.role)}});
}

Response ServiceRoutes::metrics(const Request&, const PathParams&, const Principal&) {
  Response r;
  r.content_type = "text/plain; version=0.0.4; charset=utf-8";
  r.body = app_.metrics().render();
  return r;
}

}  // namespace dockpilot::server
