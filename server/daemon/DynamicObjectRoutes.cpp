// /api/v1/dynamic-objects: the moving objects pushed for the online replanner (4.3.3).
#include "daemon/DynamicObjectRoutes.hpp"

#include <chrono>
#include <mutex>

#include "daemon/App.hpp"
#include "daemon/JsonUtil.hpp"
#include "daemon/PushedObjects.hpp"
#include "io/ScenarioJson.hpp"

namespace dockpilot::server {

using nlohmann::json;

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

void DynamicObjectRoutes::add_to(Router& router) {
  router.add("GET", "/api/v1/dynamic-objects", Role::Viewer,
             bind_handler(this, &DynamicObjectRoutes::list));
  router.add("POST", "/api/v1/dynamic-objects", Role::Operator,
             bind_handler(this, &DynamicObjectRoutes::push));
  // One object gone (perception lost it, an operator saw it leave): the others stay as pushed.
  router.add("DELETE", "/api/v1/dynamic-objects/{id}", Role::Operator,
             bind_handler(this, &DynamicObjectRoutes::remove));
}

Response DynamicObjectRoutes::list(const Request&, const PathParams&, const Principal&) {
  std::lock_guard lock(mutex_);
  return json_response(200,
                       {{"objects", objects_},
                        {"updated_at", updated_at_.empty() ? json(nullptr) : json(updated_at_)}});
}

Response DynamicObjectRoutes::push(const Request& req, const PathParams&, const Principal&) {
  const auto received = std::chrono::steady_clock::now();
  json body = parse_json_body(req.body);
  app_.validate("dynamic_objects", body);
  const json& objs = body.at("objects");
  // Every object is checked against the run's trajectory each replanner cycle: the count is
  // bounded so that a push cannot starve the replanner (or the memory); nothing is replaced.
  if (objs.size() > app_.config().max_dynamic_objects) {
    app_.metrics().refused_objects.fetch_add(1);
    throw ApiError{409, "too_many_objects",
                   std::to_string(objs.size()) + " objects pushed; at most " +
                       std::to_string(app_.config().max_dynamic_objects) +
                       " (dynamic_objects/max_objects): nothing was replaced",
                   "/objects"};
  }
  std::vector<PushedObject> pushed = pushed_objects(objs);
  std::lock_guard lock(mutex_);
  objects_ = objs;
  updated_at_ = Store::now_iso();
  app_.control().replanner().set_objects(std::move(pushed), received);
  app_.queue_event({{"type", "event"}, {"kind", "dynamic_objects"}, {"count", objs.size()}});
  auto run = app_.control().active_run();
  return json_response(202, {{"accepted", objs.size()},
                             {"replanner", run ? "active" : "idle"},
                             {"run_id", run ? json(*run) : json(nullptr)}});
}

Response DynamicObjectRoutes::remove(const Request&, const PathParams& p, const Principal&) {
  std::lock_guard lock(mutex_);
  json kept = json::array();
  for (const json& o : objects_)
    if (o.at("id") != p.at("id")) kept.push_back(o);
  if (kept.size() == objects_.size())
    throw ApiError{404, "not_found", "no moving object " + p.at("id"), ""};
  objects_ = std::move(kept);
  updated_at_ = Store::now_iso();
  app_.control().replanner().remove_object(p.at("id"));
  app_.queue_event({{"type", "event"}, {"kind", "dynamic_objects"}, {"count", objects_.size()}});
  Response r;
  r.status = 204;
  r.body.clear();
  return r;
}

}  // namespace dockpilot::server
