// /api/v1/vehicle: the vehicle the daemon plans and drives with (stored, so a restart keeps it).
#include "daemon/VehicleRoutes.hpp"

#include "daemon/App.hpp"
#include "daemon/JsonUtil.hpp"
#include "daemon/Utf8.hpp"
#include "daemon/VehicleJson.hpp"

namespace dockpilot::server {

using nlohmann::json;

void VehicleRoutes::add_to(Router& router) {
  router.add("GET", "/api/v1/vehicle", Role::Viewer, bind_handler(this, &VehicleRoutes::get));
  router.add("PUT", "/api/v1/vehicle", Role::Operator, bind_handler(this, &VehicleRoutes::replace));
}

Response VehicleRoutes::get(const Request&, const PathParams&, const Principal&) {
  return json_response(200, vehicle_to_json(app_.control().vehicle()));
}

Response VehicleRoutes::replace(const Request& req, const PathParams&, const Principal& who) {
  json body = parse_json_body(req.body);
  app_.validate("vehicle", body);
  VehicleParams v = vehicle_from_json(body, "");
  const VehicleParams before = app_.control().vehicle();
  if (!app_.control().set_vehicle(v))
    throw ApiError{409, "run_active", "the vehicle cannot change while a run is active", ""};
  try {  // persisted, so a restart keeps it (migrations/0005_vehicle.sql)
    app_.store().save_vehicle(dump_json(vehicle_to_json(v)), who.name);
  } catch (...) {
    app_.control().set_vehicle(before);  // not stored: not in effect either
    throw;
  }
  // The top-level settings that changed ("L1, trailer"), as the short detail.
  const json was = vehicle_to_json(before), now = vehicle_to_json(v);
  std::string changed;
  for (auto it = now.begin(); it != now.end(); ++it)
    if (!was.contains(it.key()) || was.at(it.key()) != it.value())
      changed += (changed.empty() ? "" : ", ") + it.key();
  app_.audit(who, req, "vehicle_changed", "", changed.empty() ? "unchanged" : "changed " + changed);
  return json_response(200, vehicle_to_json(v));
}

}  // namespace dockpilot::server
