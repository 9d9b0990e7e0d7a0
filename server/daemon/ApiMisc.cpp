// Routes: health, whoami, metrics, vehicle, dynamic objects, events, emergency stop, the telemetry
// WebSocket (listed only; served by HttpSession), static HMI files.
#include <memory>

#include "daemon/App.hpp"
#include "daemon/JsonUtil.hpp"
#include "daemon/StaticFiles.hpp"
#include "daemon/VehicleJson.hpp"

namespace dockpilot::server {

using nlohmann::json;
static json truck_state_json(const TruckState& t) {
  return {{"ready", t.ready},
          {"fault", t.fault.empty() ? json(nullptr) : json(t.fault)},
          {"driver_override", t.driver_override},
          {"speed", t.speed},
          {"steering", t.steering}};
}

static int limit_param(const Request& req, int fallback, int max) {
  std::string s = req.query_or("limit", "");
  if (s.empty()) return fallback;
  try {
    std::size_t used = 0;
    int v = std::stoi(s, &used);
    if (used != s.size() || v < 1 || v > max) throw std::invalid_argument("range");
    return v;
  } catch (const std::exception&) {
    throw ApiError{422, "invalid", "must be an integer in [1, " + std::to_string(max) + "]",
                   "/query/limit"};
  }
}

void App::register_misc_routes() {
  router_.add(
      "GET", "/api/v1/health", Role::None,
      [this](const Request&, const PathParams&, const Principal&) {
        const double up =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
        auto run = control_->active_run();
        return json_response(200, {{"status", "ok"},
                                   {"service", "dockpilotd"},
                                   {"version", "0.1.0"},
                                   {"schema_version", store_->schema_version()},
                                   {"uptime_s", up},
                                   {"active_run", run ? json(*run) : json(nullptr)},
                                   {"truck", config_.can.transport},
                                   {"truck_state", truck_state_json(control_->truck_state())}});
      });

  // Who the token belongs to: the HMI signs in with it and hides operator controls from viewers.
  router_.add("GET", "/api/v1/whoami", Role::Viewer,
              [](const Request&, const PathParams&, const Principal& who) {
                return json_response(200, {{"name", who.name}, {"role", role_name(who.role)}});
              });

  router_.add("GET", "/metrics", Role::Viewer,
              [this](const Request&, const PathParams&, const Principal&) {
                Response r;
                r.content_type = "text/plain; version=0.0.4; charset=utf-8";
                r.body = metrics_.render();
                return r;
              });

  router_.add("GET", "/api/v1/vehicle", Role::Viewer,
              [this](const Request&, const PathParams&, const Principal&) {
                return json_response(200, vehicle_to_json(control_->vehicle()));
              });
  router_.add(
      "PUT", "/api/v1/vehicle", Role::Operator,
      [this](const Request& req, const PathParams&, const Principal& who) {
        json body = parse_json_body(req.body);
        validate("vehicle", body);
        VehicleParams v = vehicle_from_json(body, "");
        const VehicleParams before = control_->vehicle();
        if (!control_->set_vehicle(v))
          throw ApiError{409, "run_active", "the vehicle cannot change while a run is active", ""};
        try {  // persisted, so a restart keeps it (migrations/0005_vehicle.sql)
          store_->save_vehicle(vehicle_to_json(v).dump(), who.name);
        } catch (...) {
          control_->set_vehicle(before);  // not stored: not in effect either
          throw;
        }
        return json_response(200, vehicle_to_json(v));
      });

  router_.add("GET", "/api/v1/dynamic-objects", Role::Viewer,
              [this](const Request&, const PathParams&, const Principal&) {
                std::lock_guard lock(dyn_mutex_);
                return json_response(
                    200, {{"objects", dynamic_objects_},
                          {"updated_at", dynamic_updated_at_.empty() ? json(nullptr)
                                                                     : json(dynamic_updated_at_)}});
              });
  router_.add(
      "POST", "/api/v1/dynamic-objects", Role::Operator,
      [this](const Request& req, const PathParams&, const Principal&) {
        json body = parse_json_body(req.body);
        validate("dynamic_objects", body);
        const json& objs = body.at("objects");
        for (std::size_t i = 0; i < objs.size(); ++i) {
          const auto& pred = objs[i].value("prediction", json::array());
          for (std::size_t k = 1; k < pred.size(); ++k) {
            if (!(pred[k].at("t").get<double>() > pred[k - 1].at("t").get<double>()))
              throw_invalid(
                  "/objects/" + std::to_string(i) + "/prediction/" + std::to_string(k) + "/t",
                  "must be greater than the previous t");
          }
        }
        std::lock_guard lock(dyn_mutex_);
        dynamic_objects_ = objs;
        dynamic_updated_at_ = Store::now_iso();
        queue_event({{"type", "event"}, {"kind", "dynamic_objects"}, {"count", objs.size()}});
        // The online replanner (issue 4/5) is not in this daemon yet: the objects are kept and
        // served, and the response says so.
        return json_response(202, {{"accepted", objs.size()}, {"replanner", "unavailable"}});
      });

  router_.add("GET", "/api/v1/events", Role::Viewer,
              [this](const Request& req, const PathParams&, const Principal&) {
                json out = json::array();
                for (const auto& e : store_->list_events(limit_param(req, 100, 1000)))
                  out.push_back({{"id", e.id},
                                 {"at", e.at},
                                 {"run_id", e.run_id.empty() ? json(nullptr) : json(e.run_id)},
                                 {"kind", e.kind},
                                 {"message", e.message}});
                return json_response(200, {{"events", out}});
              });

  // Any valid token may stop the truck.
  router_.add("POST", "/api/v1/emergency-stop", Role::Viewer,
              [this](const Request&, const PathParams&, const Principal& who) {
                auto run = control_->active_run();
                control_->emergency_stop(who.name);
                store_->add_event(run ? *run : "", "emergency_stop", "by " + who.name);
                return json_response(
                    202, {{"stopping", true}, {"run_id", run ? json(*run) : json(nullptr)}});
              });

  router_.add_listed("GET", "/api/v1/telemetry", Role::Viewer);

  // Not an API route: the HMI's files for GET/HEAD paths outside /api/ (StaticFiles).
  if (!config_.web_dir.empty()) {
    auto files = std::make_shared<StaticFiles>(config_.web_dir);
    router_.set_fallback([files](const Request& req) { return files->serve(req); });
  }
}

}  // namespace dockpilot::server
