// Routes: /api/v1/scenarios (create, list, get, replace, delete); seed scenes on first start.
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

void App::register_scenario_routes() {
  // Validation: the scenes schema when present, then the fields the daemon itself relies on.
  auto check = [this](const json& body) {
    if (schemas_->has("scenario")) validate("scenario", body);
    check_scenario_fields(body, control_->vehicle());
  };

  router_.add("GET", "/api/v1/scenarios", Role::Viewer,
              [this](const Request&, const PathParams&, const Principal&) {
                json out = json::array();
                for (const auto& r : store_->list_scenarios())
                  out.push_back(scenario_json(r, false));
                return json_response(200, {{"scenarios", out}});
              });

  router_.add("POST", "/api/v1/scenarios", Role::Operator,
              [this, check](const Request& req, const PathParams&, const Principal& who) {
                json body = parse_json_body(req.body);
                check(body);
                ScenarioRow row;
                row.id = new_id("sc-");
                row.name = body.at("name").get<std::string>();
                row.body = dump_json(body);
                row.created_at = row.updated_at = Store::now_iso();
                store_->insert_scenario(row);
                audit(who, req, "scenario_created", row.id, "'" + row.name + "'");
                Response r = json_response(201, scenario_json(row, true));
                r.headers.emplace_back("Location", "/api/v1/scenarios/" + row.id);
                return r;
              });

  router_.add("GET", "/api/v1/scenarios/{id}", Role::Viewer,
              [this](const Request&, const PathParams& p, const Principal&) {
                auto row = store_->get_scenario(p.at("id"));
                if (!row) throw ApiError{404, "not_found", "no scenario " + p.at("id"), ""};
                return json_response(200, scenario_json(*row, true));
              });

  router_.add("PUT", "/api/v1/scenarios/{id}", Role::Operator,
              [this, check](const Request& req, const PathParams& p, const Principal& who) {
                if (!store_->get_scenario(p.at("id")))
                  throw ApiError{404, "not_found", "no scenario " + p.at("id"), ""};
                json body = parse_json_body(req.body);
                check(body);
                if (!store_->replace_scenario(p.at("id"), body.at("name").get<std::string>(),
                                              dump_json(body)))
                  throw ApiError{404, "not_found", "no scenario " + p.at("id"), ""};
                audit(who, req, "scenario_replaced", p.at("id"),
                      "'" + body.at("name").get<std::string>() + "'");
                return json_response(200, scenario_json(*store_->get_scenario(p.at("id")), true));
              });

  // A scenario that plans name stays: their runs are guarded and replanned online in the stored
  // scenario as it is at the run (a crate added after planning stops the run), so a plan cannot
  // do without it. Plans do not keep a copy for the same reason.
  router_.add("DELETE", "/api/v1/scenarios/{id}", Role::Operator,
              [this](const Request& req, const PathParams& p, const Principal& who) {
                const auto d = store_->delete_scenario(p.at("id"));
                if (!d.found) throw ApiError{404, "not_found", "no scenario " + p.at("id"), ""};
                if (!d.deleted) {
                  auto count = [](std::int64_t n, const char* what) {
                    return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
                  };
                  throw ApiError{409,
                                 "scenario_in_use",
                                 "scenario " + p.at("id") + " is what " + count(d.plans, "plan") +
                                     " and " + count(d.runs, "run") +
                                     " refer to (runs are replanned in it): not deleted",
                                 "",
                                 {{"plans", d.plans}, {"runs", d.runs}}};
                }
                audit(who, req, "scenario_deleted", p.at("id"), "");
                Response r;
                r.status = 204;
                r.content_type = "application/json";
                return r;
              });

  // Seed scenes ("seed_scenarios"): stored on the first start (an empty scenario table), so a
  // fresh daemon has a scene to open in the HMI. A bad file stops the start naming file and field.
  if (!config_.seed_scenarios.empty() && store_->list_scenarios().empty()) {
    for (const auto& file : config_.seed_scenarios) {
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
      ScenarioRow row;
      row.id = new_id("sc-");
      row.name = body.at("name").get<std::string>();
      row.body = dump_json(body);
      row.created_at = row.updated_at = Store::now_iso();
      store_->insert_scenario(row);
      spdlog::info("seeded scenario {} ({}) from {}", row.id, row.name, file);
    }
  }
}

}  // namespace dockpilot::server
