// /api/v1/plans: submit (202, planned on the pool), list, get with status/plan/stats/tree, cancel.
#include "daemon/PlanRoutes.hpp"

#include <cmath>
#include <cstdio>

#include "daemon/App.hpp"
#include "daemon/JsonUtil.hpp"
#include "daemon/ScenarioView.hpp"
#include "daemon/Utf8.hpp"
#include "daemon/VehicleJson.hpp"

namespace dockpilot::server {

using nlohmann::json;

static json parse_or_null(const std::string& s) {
  return s.empty() ? json(nullptr) : json::parse(s);
}

void PlanRoutes::add_to(Router& router) {
  router.add("POST", "/api/v1/plans", Role::Operator, bind_handler(this, &PlanRoutes::submit));
  router.add("GET", "/api/v1/plans", Role::Viewer, bind_handler(this, &PlanRoutes::list));
  router.add("GET", "/api/v1/plans/{id}", Role::Viewer, bind_handler(this, &PlanRoutes::get));
  router.add("DELETE", "/api/v1/plans/{id}", Role::Operator,
             bind_handler(this, &PlanRoutes::cancel));
}

Response PlanRoutes::submit(const Request& req, const PathParams&, const Principal& who) {
  json body = parse_json_body(req.body);
  app_.validate("plan_request", body);
  json scenario;
  std::string scenario_id;
  if (body.contains("scenario_id")) {
    scenario_id = body["scenario_id"].get<std::string>();
    auto row = app_.store().get_scenario(scenario_id);
    if (!row) throw ApiError{404, "not_found", "no scenario " + scenario_id, "/scenario_id"};
    scenario = json::parse(row->body);
  } else {
    scenario = body.at("scenario");
    if (app_.has_schema("scenario")) {
      try {
        app_.validate("scenario", scenario);
      } catch (ApiError& e) {
        e.pointer = "/scenario" + (e.pointer == "/" ? "" : e.pointer);
        throw;
      }
    }
  }
  ScenarioView view = scenario_view(scenario, app_.control().vehicle(),
                                    body.contains("scenario") ? "/scenario" : "");
  PlanRequest pr;
  pr.scenario = scenario;
  pr.vehicle = view.scene.vehicle;
  pr.scene = view.scene;
  // from_truck: the truck's measured pose now instead of the scene's start (plan from
  // where the truck stands; the run then starts there without moving it).
  const bool from_truck = body.value("from_truck", false);
  if (from_truck && body.contains("start"))
    throw_invalid("/from_truck", "start and from_truck exclude each other");
  pr.start = from_truck ? truck_start_for_plan()
             : body.contains("start")
                 ? trailer_state_from_json(body["start"], "/start", view.scene.vehicle)
                 : view.scene.initial;
  const std::string slot_id = body.value("slot", view.scene.target_slot);
  const ParkingSlot* slot = view.slot(slot_id);
  if (!slot) throw_invalid("/slot", "names no slot of the scenario");
  pr.slot = *slot;
  pr.planner = body.value("planner", std::string("cascade"));
  pr.budget_s = body.value("budget_s", app_.config().planner_default_budget_s);
  if (pr.budget_s > app_.config().planner_max_budget_s)
    throw_invalid("/budget_s",
                  "must be <= " + std::to_string(app_.config().planner_max_budget_s) + " s");
  pr.seed = body.value("seed", std::uint64_t{1});
  pr.want_tree = body.value("tree", false);
  pr.alternatives = body.value("alternatives", 1);
  pr.forward_speed = app_.config().forward_speed();
  pr.reverse_speed = app_.config().reverse_speed();
  if (!app_.planners().knows(pr.planner)) throw_invalid("/planner", "unknown planner");
  // A place in the queue before anything is stored: a full queue leaves no trace.
  PlannerPool::Reservation place = app_.planners().reserve();
  if (!place) {
    app_.metrics().refused_plans.fetch_add(1);
    const int after = app_.planners().retry_after_s();
    throw ApiError{503,
                   "queue_full",
                   "the planning queue is full (" +
                       std::to_string(app_.config().planner_max_queued) +
                       " plans waiting, planner/max_queued): nothing was stored; try again "
                       "in " +
                       std::to_string(after) + " s",
                   "",
                   nullptr,
                   {{"Retry-After", std::to_string(after)}}};
  }

  auto job = std::make_shared<PlanJob>();
  job->id = app_.new_id("pl-");
  job->request = std::move(pr);
  PlanRow row;
  row.id = job->id;
  row.scenario_id = scenario_id;
  row.request = dump_json(body);
  row.status = "queued";
  row.planner = job->request.planner;
  row.created_at = Store::now_iso();
  app_.store().insert_plan(row);
  app_.planners().submit(job, std::move(place));
  app_.audit(who, req, "plan_submitted", job->id,
             "planner " + row.planner + ", " +
                 (scenario_id.empty() ? "inline scenario" : "scenario " + scenario_id) + ", slot " +
                 slot_id + (from_truck ? ", from the truck's pose" : ""));
  json accepted{{"id", job->id}, {"status", "queued"}, {"planner", row.planner}};
  if (from_truck) accepted["start"] = trailer_state_to_json(job->request.start);
  Response r = json_response(202, accepted);
  r.headers.emplace_back("Location", "/api/v1/plans/" + job->id);
  return r;
}

Response PlanRoutes::list(const Request&, const PathParams&, const Principal&) {
  json out = json::array();
  for (const auto& r : app_.store().list_plans(200)) {
    std::string status = r.status;
    if (r.finished_at.empty())
      if (auto job = app_.planners().find(r.id))
        status = job->snapshot().status == "queued" ? "queued" : "running";
    out.push_back({{"id", r.id},
                   {"status", status},
                   {"planner", r.planner},
                   {"created_at", r.created_at},
                   {"scenario_id", r.scenario_id.empty() ? json(nullptr) : json(r.scenario_id)}});
  }
  return json_response(200, {{"plans", out}});
}

Response PlanRoutes::get(const Request& req, const PathParams& p, const Principal&) {
  const std::string tree = req.query_or("tree", "false");
  if (tree != "true" && tree != "false") throw_invalid("/query/tree", "must be true or false");
  return json_response(200, plan_view(p.at("id"), tree == "true"));
}

Response PlanRoutes::cancel(const Request& req, const PathParams& p, const Principal& who) {
  auto row = app_.store().get_plan(p.at("id"));
  if (!row) throw ApiError{404, "not_found", "no plan " + p.at("id"), ""};
  if (!app_.planners().cancel(p.at("id")))
    throw ApiError{409, "finished",
                   "plan " + p.at("id") + " has already finished (" + row->status + ")", ""};
  app_.audit(who, req, "plan_cancelled", p.at("id"), "");
  return json_response(202, {{"id", p.at("id")}, {"status", "cancelling"}});
}

json PlanRoutes::plan_view(const std::string& id, bool with_tree) {
  // Prefer the live job (it may still be queued or running), else the stored row.
  auto row = app_.store().get_plan(id);
  if (!row) throw ApiError{404, "not_found", "no plan " + id, ""};
  json j{{"id", row->id},
         {"scenario_id", row->scenario_id.empty() ? json(nullptr) : json(row->scenario_id)},
         {"created_at", row->created_at},
         {"planner", row->planner.empty() ? json(nullptr) : json(row->planner)}};
  auto job = app_.planners().find(id);
  // The job leaves memory right after its row is updated: read past a finish in between.
  if (!job && row->finished_at.empty()) row = app_.store().get_plan(id);
  if (job && row->finished_at.empty()) {
    // A finished job is reported once its result is stored (the store is what runs read).
    const auto snap = job->snapshot();
    j["status"] = snap.status == "queued" ? "queued" : "running";
    j["finished_at"] = nullptr;
    j["outcome"] = nullptr;
    j["reason"] = nullptr;
    j["stats"] = nullptr;
    j["plan"] = nullptr;
    if (with_tree) j["tree"] = nullptr;
    return j;
  }
  j["status"] = row->status;
  j["finished_at"] = row->finished_at.empty() ? json(nullptr) : json(row->finished_at);
  json stats = parse_or_null(row->stats);
  j["outcome"] = stats.is_object() && stats.contains("outcome") ? stats["outcome"] : json(nullptr);
  j["reason"] = row->reason.empty() ? json(nullptr) : json(row->reason);
  // The alternatives of one request (issue 15) live in the stats row; the API names them.
  if (stats.is_object() && stats.contains("alternatives")) {
    j["alternatives"] = stats["alternatives"];
    stats.erase("alternatives");
  }
  if (stats.is_object() && stats.contains("alternative_of")) {
    j["alternative_of"] = stats["alternative_of"];
    stats.erase("alternative_of");
  }
  j["stats"] = stats;
  j["plan"] = parse_or_null(row->result);
  if (with_tree) j["tree"] = parse_or_null(row->tree);
  return j;
}

TrailerAxleState PlanRoutes::truck_start_for_plan() {
  const TruckState st = app_.control().truck_state();
  if (!st.ready)
    throw ApiError{409, "truck_state_unknown",
                   "no truck state is known: the truck is not connected or has sent no feedback "
                   "yet, so there is no position to plan from",
                   "/from_truck"};
  if (!st.fault.empty())
    throw ApiError{409, "truck_not_ready",
                   "the truck's feedback cannot be trusted (" + st.fault +
                       "): its position is not a start to plan from",
                   "/from_truck"};
  if (std::abs(st.speed) > app_.control().standstill_speed()) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "the truck is moving (%.2f m/s): plan from its position once it stands still",
                  st.speed);
    throw ApiError{409, "truck_moving", buf, "/from_truck"};
  }
  return to_trailer_axle(st.pose, app_.control().vehicle());
}

}  // namespace dockpilot::server
