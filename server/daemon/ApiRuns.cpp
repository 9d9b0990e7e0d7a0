// Routes: /api/v1/runs (start, list, get with metrics, telemetry, stop).
#include "daemon/App.hpp"
#include "daemon/JsonUtil.hpp"
#include "daemon/ManeuverPath.hpp"

namespace dockpilot::server {

using nlohmann::json;

static json run_json(const RunRow& r) {
  return {{"id", r.id},
          {"plan_id", r.plan_id},
          {"status", r.status},
          {"reason", r.reason.empty() ? json(nullptr) : json(r.reason)},
          {"metrics", r.metrics.empty() ? json(nullptr) : json::parse(r.metrics)},
          {"started_at", r.started_at},
          {"ended_at", r.ended_at.empty() ? json(nullptr) : json(r.ended_at)}};
}

static std::int64_t int_param(const Request& req, const std::string& key, std::int64_t fallback,
                              std::int64_t min, std::int64_t max) {
  std::string s = req.query_or(key, "");
  if (s.empty()) return fallback;
  try {
    std::size_t used = 0;
    long long v = std::stoll(s, &used);
    if (used != s.size() || v < min || v > max) throw std::invalid_argument("range");
    return v;
  } catch (const std::exception&) {
    throw ApiError{
        422, "invalid",
        "must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]",
        "/query/" + key};
  }
}

void App::register_run_routes() {
  router_.add(
      "POST", "/api/v1/runs", Role::Operator,
      [this](const Request& req, const PathParams&, const Principal& who) {
        json body = parse_json_body(req.body);
        validate("run_request", body);
        const std::string plan_id = body.at("plan_id").get<std::string>();
        auto plan = store_->get_plan(plan_id);
        if (!plan) throw ApiError{404, "not_found", "no plan " + plan_id, "/plan_id"};
        if (plan->status != "succeeded" || plan->result.empty())
          throw ApiError{409, "plan_not_solved",
                         "plan " + plan_id + " is " + plan->status + ", not succeeded", "/plan_id"};
        if (control_->active_run())
          throw ApiError{409, "run_active", "run " + *control_->active_run() + " is active", ""};
        ExecutablePlan exec;
        try {
          exec = executable_plan_from_json(json::parse(plan->result), control_->vehicle());
        } catch (const std::exception& e) {
          throw ApiError{409, "plan_not_executable", e.what(), "/plan_id"};
        }
        RunRow row;
        row.id = new_id("run-");
        row.plan_id = plan_id;
        row.status = "active";
        row.started_at = Store::now_iso();
        // Row first, so a crash right after the start still leaves a run to mark aborted.
        store_->insert_run(row);
        if (!control_->start_run(row.id, std::move(exec))) {
          store_->end_run(row.id, "aborted", "another run started at the same moment");
          throw ApiError{409, "run_active", "another run is active", ""};
        }
        store_->add_event(row.id, "run_started", "plan " + plan_id + " by " + who.name);
        Response r = json_response(201, run_json(row));
        r.headers.emplace_back("Location", "/api/v1/runs/" + row.id);
        return r;
      });

  router_.add("GET", "/api/v1/runs", Role::Viewer,
              [this](const Request& req, const PathParams&, const Principal&) {
                json out = json::array();
                for (const auto& r :
                     store_->list_runs(static_cast<int>(int_param(req, "limit", 100, 1, 1000))))
                  out.push_back(run_json(r));
                return json_response(200, {{"runs", out}});
              });

  router_.add("GET", "/api/v1/runs/{id}", Role::Viewer,
              [this](const Request&, const PathParams& p, const Principal&) {
                auto row = store_->get_run(p.at("id"));
                if (!row) throw ApiError{404, "not_found", "no run " + p.at("id"), ""};
                json j = run_json(*row);
                auto view = control_->run_view();
                if (view && view->run_id == row->id) {
                  j["live"] = {{"maneuver", view->maneuver},
                               {"maneuvers", view->maneuvers},
                               {"state", phase_name(view->phase)},
                               {"t", view->t},
                               {"samples", view->samples}};
                } else {
                  j["live"] = nullptr;
                }
                j["telemetry_samples"] = store_->telemetry_count(row->id);
                return json_response(200, j);
              });

  router_.add(
      "GET", "/api/v1/runs/{id}/telemetry", Role::Viewer,
      [this](const Request& req, const PathParams& p, const Principal&) {
        if (!store_->get_run(p.at("id")))
          throw ApiError{404, "not_found", "no run " + p.at("id"), ""};
        const auto from = int_param(req, "from_seq", 0, 0, INT64_MAX);
        const auto limit = int_param(req, "limit", 1000, 1, 10000);
        auto samples = store_->telemetry(p.at("id"), from, static_cast<int>(limit));
        json arr = json::array();
        for (const auto& s : samples) arr.push_back(s);
        json next = samples.size() == static_cast<std::size_t>(limit) ? json(samples.back().seq + 1)
                                                                      : json(nullptr);
        return json_response(200, {{"run_id", p.at("id")}, {"samples", arr}, {"next_seq", next}});
      });

  router_.add("POST", "/api/v1/runs/{id}/stop", Role::Operator,
              [this](const Request&, const PathParams& p, const Principal& who) {
                auto row = store_->get_run(p.at("id"));
                if (!row) throw ApiError{404, "not_found", "no run " + p.at("id"), ""};
                auto active = control_->active_run();
                if (!active || *active != row->id)
                  throw ApiError{409, "not_active",
                                 "run " + row->id + " is " + row->status + ", not active", ""};
                control_->stop_run("stopped by " + who.name);
                return json_response(202, {{"id", row->id}, {"status", "stopping"}});
              });
}

}  // namespace dockpilot::server
