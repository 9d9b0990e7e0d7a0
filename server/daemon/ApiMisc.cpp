// Routes: health, whoami, metrics, vehicle, dynamic objects, events, emergency stop, the telemetry
// WebSocket (listed only; served by HttpSession), static HMI files.
#include <cmath>
#include <cstdio>
#include <memory>
#include <regex>

#include "daemon/App.hpp"
#include "daemon/JsonUtil.hpp"
#include "daemon/PushedObjects.hpp"
#include "daemon/StaticFiles.hpp"
#include "daemon/Utf8.hpp"
#include "daemon/VehicleJson.hpp"
#include "io/ScenarioJson.hpp"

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

// ?since= of GET /api/v1/audit: a UTC time YYYY-MM-DDTHH:MM:SS[.f]Z, returned in the store's
// form (milliseconds), so that comparing the text compares the times; "" when absent.
static std::string audit_since_param(const Request& req) {
  const std::string s = req.query_or("since", "");
  if (s.empty()) return s;
  static const std::regex re(
      "^([0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2})(\\.([0-9]{1,3}))?Z$");
  std::smatch m;
  if (!std::regex_match(s, m, re))
    throw ApiError{422, "invalid",
                   "must be a UTC time such as 2026-12-18T10:00:00Z or "
                   "2026-12-18T10:00:00.250Z",
                   "/query/since"};
  std::string ms = m[3].str();
  ms.resize(3, '0');
  return m[1].str() + "." + ms + "Z";
}

// The validated document's objects as the replanner takes them: an oriented box of length x
// width centred on the pose, prediction times relative to the push. Checks what the schema
// cannot: strictly increasing prediction times, unique ids. Throws ApiError 422 naming the field.
std::vector<PushedObject> pushed_objects(const json& objs) {
  std::vector<PushedObject> out;
  out.reserve(objs.size());
  auto pose = [](const json& j) {
    return Pose2{j.at("x").get<double>(), j.at("y").get<double>(), j.at("yaw").get<double>()};
  };
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const json& o = objs[i];
    const std::string at = "/objects/" + std::to_string(i);
    PushedObject p;
    p.object.id = o.at("id").get<std::string>();
    for (std::size_t k = 0; k < i; ++k)
      if (objs[k].at("id") == o.at("id"))
        throw_invalid(at + "/id", "duplicates /objects/" + std::to_string(k) + "/id");
    const std::string type = o.at("type").get<std::string>();
    for (ObstacleType t : {ObstacleType::Pedestrian, ObstacleType::Bicycle, ObstacleType::Car,
                           ObstacleType::Truck, ObstacleType::Generic})
      if (type == obstacle_type_name(t)) p.object.type = t;
    p.object.shape =
        OrientedBox{{0.0, 0.0, 0.0}, o.at("length").get<double>(), o.at("width").get<double>()};
    p.object.pose = pose(o.at("pose"));
    const json pred = o.value("prediction", json::array());
    for (std::size_t k = 0; k < pred.size(); ++k) {
      const double t = pred[k].at("t").get<double>();
      if (k > 0 && !(t > p.object.prediction.back().t))
        throw_invalid(at + "/prediction/" + std::to_string(k) + "/t",
                      "must be greater than the previous t");
      p.object.prediction.push_back({t, pose(pred[k].at("pose"))});
    }
    if (o.contains("expires_s")) p.expires_s = o.at("expires_s").get<double>();
    out.push_back(std::move(p));
  }
  return out;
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
                                   {"truck_state", truck_state_json(control_->truck_state())},
                                   {"emergency_stop", estop_json(latch_.state())}});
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
          store_->save_vehicle(dump_json(vehicle_to_json(v)), who.name);
        } catch (...) {
          control_->set_vehicle(before);  // not stored: not in effect either
          throw;
        }
        // The top-level settings that changed ("L1, trailer"), as the short detail.
        const json was = vehicle_to_json(before), now = vehicle_to_json(v);
        std::string changed;
        for (auto it = now.begin(); it != now.end(); ++it)
          if (!was.contains(it.key()) || was.at(it.key()) != it.value())
            changed += (changed.empty() ? "" : ", ") + it.key();
        audit(who, req, "vehicle_changed", "",
              changed.empty() ? "unchanged" : "changed " + changed);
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
        const auto received = std::chrono::steady_clock::now();
        json body = parse_json_body(req.body);
        validate("dynamic_objects", body);
        const json& objs = body.at("objects");
        // Every object is checked against the run's trajectory each replanner cycle: the count is
        // bounded so that a push cannot starve the replanner (or the memory); nothing is replaced.
        if (objs.size() > config_.max_dynamic_objects) {
          metrics_.refused_objects.fetch_add(1);
          throw ApiError{409, "too_many_objects",
                         std::to_string(objs.size()) + " objects pushed; at most " +
                             std::to_string(config_.max_dynamic_objects) +
                             " (dynamic_objects/max_objects): nothing was replaced",
                         "/objects"};
        }
        std::vector<PushedObject> pushed = pushed_objects(objs);
        std::lock_guard lock(dyn_mutex_);
        dynamic_objects_ = objs;
        dynamic_updated_at_ = Store::now_iso();
        control_->replanner().set_objects(std::move(pushed), received);
        queue_event({{"type", "event"}, {"kind", "dynamic_objects"}, {"count", objs.size()}});
        auto run = control_->active_run();
        return json_response(202, {{"accepted", objs.size()},
                                   {"replanner", run ? "active" : "idle"},
                                   {"run_id", run ? json(*run) : json(nullptr)}});
      });
  // One object gone (perception lost it, an operator saw it leave): the others stay as pushed.
  router_.add(
      "DELETE", "/api/v1/dynamic-objects/{id}", Role::Operator,
      [this](const Request&, const PathParams& p, const Principal&) {
        std::lock_guard lock(dyn_mutex_);
        json kept = json::array();
        for (const json& o : dynamic_objects_)
          if (o.at("id") != p.at("id")) kept.push_back(o);
        if (kept.size() == dynamic_objects_.size())
          throw ApiError{404, "not_found", "no moving object " + p.at("id"), ""};
        dynamic_objects_ = std::move(kept);
        dynamic_updated_at_ = Store::now_iso();
        control_->replanner().remove_object(p.at("id"));
        queue_event(
            {{"type", "event"}, {"kind", "dynamic_objects"}, {"count", dynamic_objects_.size()}});
        Response r;
        r.status = 204;
        r.body.clear();
        return r;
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

  // Any valid token may stop the truck. The stop latches: runs are refused until an operator
  // resets it.
  router_.add("POST", "/api/v1/emergency-stop", Role::Viewer,
              [this](const Request& req, const PathParams&, const Principal& who) {
                auto run = control_->active_run();
                control_->emergency_stop(who.name);  // the truck first, the bookkeeping after
                latch_estop(EstopLatchState{true, "api",
                                            "emergency stop by " + who.name +
                                                (run ? " during run " + *run : ""),
                                            Store::now_iso(), who.name},
                            true);
                store_->add_event(run ? *run : "", "emergency_stop", "by " + who.name);
                audit(who, req, "emergency_stop", run ? *run : "",
                      run ? "during run " + *run : "no run active");
                return json_response(202, {{"stopping", true},
                                           {"run_id", run ? json(*run) : json(nullptr)},
                                           {"emergency_stop", estop_json(latch_.state())}});
              });

  // The deliberate reset of a latched emergency stop: only with the truck standing and the
  // fault gone. It does not start anything: the operator starts the next run.
  router_.add(
      "POST", "/api/v1/emergency-stop/reset", Role::Operator,
      [this](const Request& req, const PathParams&, const Principal& who) {
        const std::uint64_t generation = latch_.generation();
        const EstopLatchState was = latch_.state();
        if (!was.latched)
          throw ApiError{409, "not_latched", "the emergency stop is not latched", ""};
        const json details{{"emergency_stop", estop_json(was)}};
        if (auto run = control_->active_run())
          throw ApiError{409, "run_active",
                         "run " + *run + " is still stopping: reset once it has ended", "",
                         details};
        const TruckState st =
            control_->truck_state_after_clearing_faults(std::chrono::milliseconds(500));
        if (!st.ready)
          throw ApiError{409, "truck_not_ready",
                         "no feedback from the truck: its standstill cannot be confirmed", "",
                         details};
        if (!st.fault.empty())
          throw ApiError{409, "fault_present", "the fault is still present: " + st.fault, "",
                         details};
        if (std::abs(st.speed) >= control_->standstill_speed()) {
          char buf[120];
          std::snprintf(buf, sizeof buf, "the truck is still moving (%.3f m/s)", st.speed);
          throw ApiError{409, "truck_moving", buf, "", details};
        }
        // Stored first: a reset that is not stored would come back latched after a restart.
        store_->reset_estop_latch(who.name, was);
        if (!latch_.clear(generation)) {
          store_->save_estop_latch(latch_.state());  // the newer latch, over the stored reset
          throw ApiError{
              409,
              "latched_again",
              "the emergency stop latched again while resetting: " + latch_.state().reason,
              "",
              {{"emergency_stop", estop_json(latch_.state())}}};
        }
        queue_event({{"type", "event"}, {"kind", "emergency_stop_reset"}, {"by", who.name}});
        audit(who, req, "emergency_stop_reset", "",
              "latched by " + was.source + " at " + was.at + ": " + was.reason);
        return json_response(200, {{"emergency_stop", estop_json(latch_.state())},
                                   {"reset_by", who.name},
                                   {"was", estop_json(was)}});
      });

  // The audit trail (migrations/0007_audit.sql): operators only, newest first.
  router_.add("GET", "/api/v1/audit", Role::Operator,
              [this](const Request& req, const PathParams&, const Principal&) {
                const std::string since = audit_since_param(req);
                json out = json::array();
                for (const auto& a : store_->list_audit(limit_param(req, 100, 1000), since))
                  out.push_back({{"id", a.id},
                                 {"at", a.at},
                                 {"actor", a.actor},
                                 {"role", a.role},
                                 {"action", a.action},
                                 {"target", a.target.empty() ? json(nullptr) : json(a.target)},
                                 {"detail", a.detail},
                                 {"remote", a.remote.empty() ? json(nullptr) : json(a.remote)}});
                return json_response(200, {{"entries", out}});
              });

  router_.add_listed("GET", "/api/v1/telemetry", Role::Viewer);

  // Not an API route: the HMI's files for GET/HEAD paths outside /api/ (StaticFiles).
  if (!config_.web_dir.empty()) {
    auto files = std::make_shared<StaticFiles>(config_.web_dir);
    router_.set_fallback([files](const Request& req) { return files->serve(req); });
  }
}

}  // namespace dockpilot::server
