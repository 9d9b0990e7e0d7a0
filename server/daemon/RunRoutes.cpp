// /api/v1/runs: start, list, get with metrics, telemetry, candump log, stop.
#include "daemon/RunRoutes.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "daemon/App.hpp"
#include "daemon/JsonUtil.hpp"
#include "daemon/ScenarioView.hpp"
#include "dockpilot/trajectory/SpeedProfile.hpp"
#include "io/PlanJson.hpp"

namespace dockpilot::server {

using nlohmann::json;

static json run_json(const RunRow& r) {
  return {
      {"id", r.id},
      {"plan_id", r.plan_id},
      {"status", r.status},
      {"reason", r.reason.empty() ? json(nullptr) : json(r.reason)},
      {"metrics", r.metrics.empty() ? json(nullptr) : json::parse(r.metrics)},
      {"started_at", r.started_at},
      {"ended_at", r.ended_at.empty() ? json(nullptr) : json(r.ended_at)},
      {"candump", r.candump.empty() ? json(nullptr) : json("/api/v1/runs/" + r.id + "/candump")}};
}

// The plan as core's PlanFollower drives it. A plan without a speed profile (every v = 0, e.g.
// from a planner whose post-processing is not wired yet) gets core's jerk-optimal profile with
// the configured cruise caps, as `dockpilot run` would after post-processing.
static Plan executable_plan(const json& stored, const VehicleParams& vehicle, double v_forward,
                            double v_reverse, bool& profiled) {
  Plan plan;
  try {
    // Only the maneuvers (and the status) matter for driving; planners report their own stats.
    json copy = stored;
    copy["stats"] = io::plan_to_json(Plan{}).at("stats");
    plan = io::plan_from_json(copy);
  } catch (const std::exception& e) {
    throw ApiError{409, "plan_not_executable", e.what(), "/plan_id"};
  }
  if (!plan.solved() || plan.maneuvers.empty())
    throw ApiError{409, "plan_not_executable", "the plan has no maneuvers", "/plan_id"};
  bool drivable = false;
  for (const auto& m : plan.maneuvers) {
    try {
      (void)reference_path(m);
      drivable = true;
    } catch (const std::invalid_argument&) {
    }
  }
  if (!drivable)
    throw ApiError{409, "plan_not_executable",
                   "no maneuver has two distinct samples: nothing to drive", "/plan_id"};
  plan.vehicle = vehicle;
  profiled = false;
  for (const auto& m : plan.maneuvers) {
    for (const auto& s : m.samples) profiled |= s.v != 0.0;
  }
  if (!profiled) {
    SpeedLimits limits;
    limits.v_forward = v_forward;
    limits.v_reverse = v_reverse;
    apply_speed_profile(plan, limits);
  }
  return plan;
}

// The static scene a run is replanned in (online CL-RRT): the plan request's scenario (inline or
// the stored one it names), the truck at the plan's start, the slot it plans into.
static std::optional<Scenario> run_scene(const PlanRow& plan, const Plan& exec, Store& store,
                                         const VehicleParams& vehicle) {
  json request = json::parse(plan.request, nullptr, false);
  if (request.is_discarded() || !request.is_object()) return std::nullopt;
  json doc;
  if (request.contains("scenario")) {
    doc = request["scenario"];
  } else if (request.contains("scenario_id")) {
    auto row = store.get_scenario(request["scenario_id"].get<std::string>());
    if (!row) return std::nullopt;
    doc = json::parse(row->body);
  } else {
    return std::nullopt;
  }
  ScenarioView view = scenario_view(doc, vehicle);
  Scenario scene = view.scene;
  scene.vehicle = vehicle;
  scene.initial = exec.maneuvers.front().samples.front().trailer_state();
  scene.target_slot = request.value("slot", scene.target_slot);
  return scene;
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

void RunRoutes::add_to(Router& router) {
  router.add("POST", "/api/v1/runs", Role::Operator, bind_handler(this, &RunRoutes::start));
  router.add("GET", "/api/v1/runs", Role::Viewer, bind_handler(this, &RunRoutes::list));
  router.add("GET", "/api/v1/runs/{id}", Role::Viewer, bind_handler(this, &RunRoutes::get));
  router.add("GET", "/api/v1/runs/{id}/telemetry", Role::Viewer,
             bind_handler(this, &RunRoutes::telemetry));
  router.add("GET", "/api/v1/runs/{id}/candump", Role::Viewer,
             bind_handler(this, &RunRoutes::candump));
  router.add("POST", "/api/v1/runs/{id}/stop", Role::Operator,
             bind_handler(this, &RunRoutes::stop));
}

Response RunRoutes::start(const Request& req, const PathParams&, const Principal& who) {
  json body = parse_json_body(req.body);
  app_.validate("run_request", body);
  app_.refuse_if_latched();
  const std::string plan_id = body.at("plan_id").get<std::string>();
  auto plan = app_.store().get_plan(plan_id);
  if (!plan) throw ApiError{404, "not_found", "no plan " + plan_id, "/plan_id"};
  if (plan->status != "succeeded" || plan->result.empty())
    throw ApiError{409, "plan_not_solved",
                   "plan " + plan_id + " is " + plan->status + ", not succeeded" +
                       (plan->reason.empty() ? "" : ": " + plan->reason),
                   "/plan_id"};
  if (app_.control().active_run())
    throw ApiError{409, "run_active", "run " + *app_.control().active_run() + " is active", ""};
  // Feedback errors latched while no run was active (a frame lost, or a truck whose ECU
  // restarted and counts its alive counters anew) are forgotten first, as the run's first
  // period forgets them anyway; the truck's state of the next period decides. Without this
  // the start was refused on the stale error for good: only a run start forgot it.
  // Then three feedback periods (100 Hz): an error that persists (a truck sending bad
  // checksums or a frozen counter) latches again and the start is refused as before,
  // instead of a run that starts and stops at once.
  if (app_.control().transport() != "sim") {
    app_.control().truck_state_after_clearing_faults(std::chrono::milliseconds(500));
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  bool profiled = false;
  Plan exec = executable_plan(json::parse(plan->result), app_.control().vehicle(),
                              app_.config().forward_speed(), app_.config().reverse_speed(), profiled);
  RunRow row;
  row.id = app_.new_id("run-");
  row.plan_id = plan_id;
  row.status = "active";
  row.started_at = Store::now_iso();
  std::string candump_abs;
  if (app_.config().can.candump && app_.control().transport() != "sim") {
    // Beside the database: <db>.candump/<run id>.log, stored relative to the db directory.
    const std::filesystem::path db(app_.config().db_path);
    const std::string dir = db.filename().string() + ".candump";
    std::error_code ec;
    std::filesystem::create_directories(db.parent_path() / dir, ec);
    if (ec)
      throw ApiError{500, "internal", "cannot create the candump directory: " + ec.message(), ""};
    row.candump = dir + "/" + row.id + ".log";
    candump_abs = (db.parent_path() / row.candump).string();
  }
  std::optional<Scenario> scene;
  try {
    scene = run_scene(*plan, exec, app_.store(), app_.control().vehicle());
  } catch (const std::exception&) {
    scene.reset();
  }
  if (!scene)
    throw ApiError{409, "scenario_missing",
                   "the scenario of plan " + plan_id +
                       " is gone: the run could not be replanned around moving objects",
                   "/plan_id"};
  // Row first, so a crash right after the start still leaves a run to mark aborted.
  app_.store().insert_run(row);
  if (auto why = app_.control().start_run(row.id, std::move(exec), candump_abs, std::move(scene))) {
    app_.store().end_run(row.id, "aborted", "not started: " + why->message);
    const char* code = why->code == RunStartError::Code::RunActive     ? "run_active"
                       : why->code == RunStartError::Code::NoManeuvers ? "plan_not_executable"
                                                                       : "truck_not_ready";
    throw ApiError{409, code, why->message, ""};
  }
  if (!profiled)
    app_.store().add_event(row.id, "speed_profile",
                           "plan " + plan_id + " had no speed profile: core's profile applied");
  app_.store().add_event(row.id, "run_started", "plan " + plan_id + " by " + who.name);
  app_.audit(who, req, "run_started", row.id, "plan " + plan_id);
  Response r = json_response(201, run_json(row));
  r.headers.emplace_back("Location", "/api/v1/runs/" + row.id);
  return r;
}

Response RunRoutes::list(const Request& req, const PathParams&, const Principal&) {
  json out = json::array();
  for (const auto& r :
       app_.store().list_runs(static_cast<int>(int_param(req, "limit", 100, 1, 1000))))
    out.push_back(run_json(r));
  return json_response(200, {{"runs", out}});
}

Response RunRoutes::get(const Request&, const PathParams& p, const Principal&) {
  auto row = app_.store().get_run(p.at("id"));
  if (!row) throw ApiError{404, "not_found", "no run " + p.at("id"), ""};
  json j = run_json(*row);
  auto view = app_.control().run_view();
  if (view && view->run_id == row->id) {
    j["live"] = {{"maneuver", view->maneuver},
                 {"maneuvers", view->maneuvers},
                 {"state", phase_name(view->phase)},
                 {"t", view->t},
                 {"samples", view->samples},
                 {"paused", view->paused.empty() ? json(nullptr) : json(view->paused)}};
  } else {
    j["live"] = nullptr;
  }
  j["telemetry_samples"] = app_.store().telemetry_count(row->id);
  return json_response(200, j);
}

Response RunRoutes::telemetry(const Request& req, const PathParams& p, const Principal&) {
  if (!app_.store().get_run(p.at("id")))
    throw ApiError{404, "not_found", "no run " + p.at("id"), ""};
  const auto from = int_param(req, "from_seq", 0, 0, INT64_MAX);
  const auto limit = int_param(req, "limit", 1000, 1, 10000);
  auto samples = app_.store().telemetry(p.at("id"), from, static_cast<int>(limit));
  json arr = json::array();
  for (const auto& s : samples) arr.push_back(s);
  json next = samples.size() == static_cast<std::size_t>(limit) ? json(samples.back().seq + 1)
                                                                : json(nullptr);
  return json_response(200, {{"run_id", p.at("id")}, {"samples", arr}, {"next_seq", next}});
}

Response RunRoutes::candump(const Request&, const PathParams& p, const Principal&) {
  auto row = app_.store().get_run(p.at("id"));
  if (!row) throw ApiError{404, "not_found", "no run " + p.at("id"), ""};
  if (row->candump.empty())
    throw ApiError{404, "no_candump",
                   "run " + row->id +
                       " has no CAN log (it ran on the in-process "
                       "simulated truck, or logging was off)",
                   ""};
  const auto path = std::filesystem::path(app_.config().db_path).parent_path() / row->candump;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ApiError{404, "no_candump", "the CAN log of run " + row->id + " is missing", ""};
  std::ostringstream ss;
  ss << in.rdbuf();
  Response r;
  r.status = 200;
  r.content_type = "text/plain; charset=utf-8";
  r.body = ss.str();
  r.headers.emplace_back("Content-Disposition", "attachment; filename=\"" + row->id + ".candump\"");
  return r;
}

Response RunRoutes::stop(const Request& req, const PathParams& p, const Principal& who) {
  auto row = app_.store().get_run(p.at("id"));
  if (!row) throw ApiError{404, "not_found", "no run " + p.at("id"), ""};
  auto active = app_.control().active_run();
  if (!active || *active != row->id)
    throw ApiError{409, "not_active", "run " + row->id + " is " + row->status + ", not active", ""};
  app_.control().stop_run("stopped by " + who.name);
  app_.audit(who, req, "run_stopped", row->id, "");
  return json_response(202, {{"id", row->id}, {"status", "stopping"}});
}

}  // namespace dockpilot::server
