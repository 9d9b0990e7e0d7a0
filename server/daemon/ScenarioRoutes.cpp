// /api/v1/scenarios: create, list, get, replace, delete; seed scenes on the first start.
#include "daemon/ScenarioRoutes.hpp"

#include <fstream>
#include <sstream>

#include <spdlog/spdlog.h>

#include "daemon/App.hpp"
#include "daemon/JsonUtil.hpp"
#include "daemon/ScenarioView.hpp"
#include "daemon/Utf8.hpp"

namespace dockpilot::server {

using nlohmann::json;

static json scenario_json(const ScenarioRow& r, bool with_body) {
  json j{
      {"id", r.id}, {"name", r.name}, {"created_at", r.created_at}, {"updated_at", r.updated_at}};
  if (with_body) j["scenario"] = json::parse(r.body);
  return j;
}

void ScenarioRoutes::add_to(Router& router) {
  router.add("GET", "/api/v1/scenarios", Role::Viewer, bind_handler(this, &ScenarioRoutes::list));
  router.add("POST", "/api/v1/scenarios", Role::Operator,
             bind_handler(this, &ScenarioRoutes::create));
  router.add("GET", "/api/v1/scenarios/{id}", Role::Viewer,
             bind_handler(this, &ScenarioRoutes::get));
  router.add("PUT", "/api/v1/scenarios/{id}", Role::Operator,
             bind_handler(this, &ScenarioRoutes::replace));
  // A scenario that plans name stays: their runs are guarded and replanned online in the stored
  // scenario as it is at the run (a crate added after planning stops the run), so a plan cannot
  // do without it. Plans do not keep a copy for the same reason.
  router.add("DELETE", "/api/v1/scenarios/{id}", Role::Operator,
             bind_handler(this, &ScenarioRoutes::remove));
}

Response ScenarioRoutes::list(const Request&, const PathParams&, const Principal&) {
  json out = json::array();
  for (const auto& r : app_.store().list_scenarios()) out.push_back(scenario_json(r, false));
  return json_response(200, {{"scenarios", out}});
}

Response ScenarioRoutes::create(const Request& req, const PathParams&, const Principal& who) {
  json body = parse_json_body(req.body);
  check(body);
  const ScenarioRow row = insert(body);
  app_.audit(who, req, "scenario_created", row.id, "'" + row.name + "'");
  Response r = json_response(201, scenario_json(row, true));
  r.headers.emplace_back("Location", "/api/v1/scenarios/" + row.id);
  return r;
}

Response ScenarioRoutes::get(const Request&, const PathParams& p, const Principal&) {
  auto row = app_.store().get_scenario(p.at("id"));
  if (!row) throw ApiError{404, "not_found", "no scenario " + p.at("id"), ""};
  return json_response(200, scenario_json(*row, true));
}

Response ScenarioRoutes::replace(const Request& req, const PathParams& p, const Principal& who) {
  if (!app_.store().get_scenario(p.at("id")))
    throw ApiError{404, "not_found", "no scenario " + p.at("id"), ""};
  json body = parse_json_body(req.body);
  check(body);
  if (!app_.store().replace_scenario(p.at("id"), body.at("name").get<std::string>(),
                                     dump_json(body)))
    throw ApiError{404, "not_found", "no scenario " + p.at("id"), ""};
  app_.audit(who, req, "scenario_replaced", p.at("id"),
             "'" + body.at("name").get<std::string>() + "'");
  return json_response(200, scenario_json(*app_.store().get_scenario(p.at("id")), true));
}

Response ScenarioRoutes::remove(const Request& req, const PathParams& p, const Principal& who) {
  const auto d = app_.store().delete_scenario(p.at("id"));
  if (!d.found) throw ApiError{404, "not_found", "no scenario " + p.at("id"), ""};
  if (!d.deleted) {
    auto count = [](std::int64_t n, const char* what) {
      return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
    };
    throw ApiError{409,
                   "scenario_in_use",
                   "scenario " + p.at("id") + " is what " + count(d.plans, "plan") + " and " +
                       count(d.runs, "run") + " refer to (runs are replanned in it): not deleted",
                   "",
                   {{"plans", d.plans}, {"runs", d.runs}}};
  }
  app_.audit(who, req, "scenario_deleted", p.at("id"), "");
  Response r;
  r.status = 204;
  r.content_type = "application/json";
  return r;
}

void ScenarioRoutes::check(const json& body) const {
  if (app_.has_schema("scenario")) app_.validate("scenario", body);
  check_scenario_fields(body, app_.control().vehicle());
}

ScenarioRow ScenarioRoutes::insert(const json& body) {
  ScenarioRow row;
  row.id = app_.new_id("sc-");
  row.name = body.at("name").get<std::string>();
  row.body = dump_json(body);
  row.created_at = row.updated_at = Store::now_iso();
  app_.store().insert_scenario(row);
  return row;
}

void ScenarioRoutes::seed() {
  if (!app_.config().seed_scenarios.empty() && app_.store().list_scenarios().empty()) {
    for (const auto& file : app_.config().seed_scenarios) {
      std::ifstream in(file);
      if (!in) throw std::runtime_error("seed_scenarios: cannot read " + file);
      std::stringstream text;
      text << in.rdbuf();
      json body;
      try {
        body = parse_json_body(text.str());
        check(body);
      } catch (const ApiError& e) {
        throw std::runtime_error("seed_scenarios: " + file + ": " +
                                 (e.pointer.empty() ? "" : e.pointer + ": ") + e.message);
      }
      const ScenarioRow row = insert(body);
      spdlog::info("seeded scenario {} ({}) from {}", row.id, row.name, file);
    }
  }
}

}  // namespace dockpilot::server
