#include "daemon/App.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <SQLiteCpp/SQLiteCpp.h>
#include <spdlog/spdlog.h>

#include "daemon/CorePlannerAdapter.hpp"
#include "daemon/Foxglove.hpp"
#include "daemon/StaticFiles.hpp"
#include "daemon/Utf8.hpp"
#include "daemon/VehicleJson.hpp"
#include "io/SelectorJson.hpp"

namespace dockpilot::server {

using nlohmann::json;
namespace fs = std::filesystem;

static std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json estop_json(const EstopLatchState& l) {
  if (!l.latched)
    return {{"latched", false},
            {"source", nullptr},
            {"reason", nullptr},
            {"at", nullptr},
            {"by", nullptr}};
  return {{"latched", true},
          {"source", l.source},
          {"reason", l.reason},
          {"at", l.at},
          {"by", l.by.empty() ? json(nullptr) : json(l.by)}};
}

App::App(const Config& config) : config_(config), auth_(config.tokens), router_(auth_) {
  started_ = std::chrono::steady_clock::now();
  schemas_ = std::make_unique<SchemaValidator>(
      config_.schemas_dir,
      std::vector<std::string>{"plan_request", "run_request", "vehicle", "dynamic_objects",
                               "telemetry_state", "telemetry_event", "scenario"});
  foxglove_advertise_ =
      foxglove::advertise(read_text(fs::path(config_.schemas_dir) / "telemetry_state.schema.json"),
                          read_text(fs::path(config_.schemas_dir) / "telemetry_event.schema.json"));

  store_ = std::make_unique<Store>(config_.db_path, load_migrations(config_.migrations_dir));
  recovered_runs_ = store_->abort_active_runs("the daemon stopped while the run was active");
  for (const auto& id : recovered_runs_)
    spdlog::warn("run {} was active when the daemon died: marked aborted", id);

  if (EstopLatchState l = store_->estop_latch(); l.latched) {
    latch_.restore(l);
    spdlog::warn(
        "the emergency stop is latched since {} ({}: {}): runs are refused until an "
        "operator resets it (POST /api/v1/emergency-stop/reset)",
        l.at, l.source, log_safe(l.reason));
  }

  writer_ = std::make_unique<TelemetryWriter>(config_.db_path, config_.store_flush_interval_s);
  metrics_.extra.push_back([this](std::string& out) {
    out +=
        "# HELP dockpilot_store_telemetry_rows_total telemetry samples committed to SQLite\n"
        "# TYPE dockpilot_store_telemetry_rows_total "
        "counter\ndockpilot_store_telemetry_rows_total " +
        std::to_string(writer_->written()) + "\n";
    out +=
        "# HELP dockpilot_store_telemetry_dropped_total telemetry samples dropped before the store "
        "(queue full)\n"
        "# TYPE dockpilot_store_telemetry_dropped_total "
        "counter\ndockpilot_store_telemetry_dropped_total " +
        std::to_string(writer_->dropped()) + "\n";
    out +=
        "# HELP dockpilot_store_batch_errors_total telemetry batches that failed to commit\n"
        "# TYPE dockpilot_store_batch_errors_total counter\ndockpilot_store_batch_errors_total " +
        std::to_string(writer_->errors()) + "\n";
  });

  // The configuration holds the loop's parameters (daemon_settings(): period, stops, priority,
  // the online replanner's cruise speeds and switch delay).
  ControlLoop::Params cp = config_.control;
  // The standstill steering waits out the truck's dead time: the simulated truck's is known.
  if (config_.can.transport == "sim") cp.execution.plant.dead_time = config_.plant.dead_time;
  control_ = std::make_unique<ControlLoop>(cp, initial_vehicle(), make_truck(config_), metrics_,
                                           *writer_, [this](json e) { queue_event(std::move(e)); });
  control_->set_latch_sink([this](const std::string& source, const std::string& reason) {
    latch_estop(EstopLatchState{true, source, reason, Store::now_iso(), ""}, false);
  });

  std::map<std::string, std::shared_ptr<Planner>> planners;
  planners["direct"] = std::make_shared<DirectPlanner>();
  io::PlannerOptions core_options;
  core_options.search_threads = config_.planner_search_threads;
  try {  // read once: a bad selector file is a start-up error, not a per-plan one
    core_options.selector =
        std::make_shared<const SelectorModel>(io::load_selector_file(io::default_selector_path()));
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("cascade selector: ") + e.what());
  }
  for (const char* name : {"iam", "cascade", "clrrt"})
    planners[name] = std::make_shared<CorePlannerAdapter>(name, core_options);
  planners_ = std::make_unique<PlannerPool>(
      config_.planner_threads, std::move(planners), metrics_,
      [this](const PlanJob& j) { on_plan_done(j); }, config_.planner_max_queued);

  register_routes();
}

void App::register_routes() {
  service_routes_ = std::make_unique<ServiceRoutes>(*this);
  vehicle_routes_ = std::make_unique<VehicleRoutes>(*this);
  dynamic_object_routes_ = std::make_unique<DynamicObjectRoutes>(*this);
  history_routes_ = std::make_unique<HistoryRoutes>(*this);
  emergency_stop_routes_ = std::make_unique<EmergencyStopRoutes>(*this);
  scenario_routes_ = std::make_unique<ScenarioRoutes>(*this);
  plan_routes_ = std::make_unique<PlanRoutes>(*this);
  run_routes_ = std::make_unique<RunRoutes>(*this);
  service_routes_->add_to(router_);
  vehicle_routes_->add_to(router_);
  dynamic_object_routes_->add_to(router_);
  history_routes_->add_to(router_);
  emergency_stop_routes_->add_to(router_);
  router_.add_listed("GET", "/api/v1/telemetry", Role::Viewer);  // served by HttpSession
  scenario_routes_->add_to(router_);
  scenario_routes_->seed();
  plan_routes_->add_to(router_);
  run_routes_->add_to(router_);

  // Not an API route: the HMI's files for GET/HEAD paths outside /api/ (StaticFiles).
  if (!config_.web_dir.empty()) {
    auto files = std::make_shared<StaticFiles>(config_.web_dir);
    router_.set_fallback([files](const Request& req) { return files->serve(req); });
  }
}

VehicleParams App::initial_vehicle() {
  const auto stored = store_->stored_vehicle();
  if (!stored) return config_.vehicle;
  try {
    VehicleParams v = vehicle_from_json(json::parse(*stored), "");
    spdlog::info("vehicle: the one last set through PUT /api/v1/vehicle (stored), not the file's");
    return v;
  } catch (const ApiError& e) {
    throw std::runtime_error("stored vehicle (table vehicle): " + e.pointer + ": " + e.message);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("stored vehicle (table vehicle): ") + e.what());
  }
}

void App::on_plan_done(const PlanJob& job) {
  const auto snap = job.snapshot();
  PlanRow row;
  row.id = job.id;
  row.status = snap.status;
  row.planner = job.request.planner;
  json stats = snap.outcome.stats;
  stats["elapsed_ms"] = snap.elapsed_ms;
  stats["outcome"] = snap.outcome.status;
  // Alternatives (request alternatives > 1): each further plan is a plan of its own (its id is
  // what POST /runs takes), stored before this one finishes so that a client that sees this
  // plan succeeded finds them all; this plan lists them, itself first.
  if (snap.outcome.solved && job.request.alternatives > 1) {
    const auto mine = store_->get_plan(job.id);
    json list = json::array();
    json first = stats.value("figures", json::object());
    first["id"] = job.id;
    first["rank"] = 1;
    first["planner"] = job.request.planner;
    list.push_back(first);
    int rank = 1;
    for (const PlanOutcome& alt : snap.outcome.alternatives) {
      PlanRow a;
      a.id = new_id("pl-");
      a.scenario_id = mine ? mine->scenario_id : "";
      a.request = mine ? mine->request : "";
      a.status = "succeeded";
      a.planner = alt.stats.value("alternative_planner", job.request.planner);
      a.created_at = mine ? mine->created_at : Store::now_iso();
      json as = alt.stats;
      as["outcome"] = alt.status;
      as["elapsed_ms"] = snap.elapsed_ms;
      as["alternative_of"] = job.id;
      as["rank"] = ++rank;
      a.stats = dump_json(as);
      a.result = dump_json(alt.plan);
      store_->insert_plan(a);
      a.finished_at = Store::now_iso();
      store_->update_plan(a);
      json entry = alt.stats.value("figures", json::object());
      entry["id"] = a.id;
      entry["rank"] = rank;
      entry["planner"] = a.planner;
      list.push_back(entry);
    }
    stats["alternatives"] = list;
  }
  row.stats = dump_json(stats);
  row.reason = snap.outcome.reason;
  if (snap.outcome.solved) row.result = dump_json(snap.outcome.plan);
  if (!snap.outcome.tree.is_null()) row.tree = dump_json(snap.outcome.tree);
  row.finished_at = Store::now_iso();
  store_->update_plan(row);
  queue_event({{"type", "event"},
               {"kind", "plan_finished"},
               {"plan_id", job.id},
               {"status", snap.status},
               {"outcome", snap.outcome.status}});
}

App::~App() {
  shutdown("daemon stopped");
}

void App::start() {
  control_->start();
}

void App::shutdown(const std::string& reason) {
  std::lock_guard lock(shutdown_mutex_);
  if (shut_down_) return;
  shut_down_ = true;
  // The truck first, then planning, then the store.
  if (control_) control_->shutdown(reason);
  if (planners_) planners_->shutdown();
  if (writer_) writer_->stop();
  spdlog::info("shutdown complete ({} telemetry rows written)", writer_ ? writer_->written() : 0);
}

void App::validate(const std::string& schema, const json& doc) const {
  schemas_->validate(schema, doc);
}

bool App::has_schema(const std::string& schema) const {
  return schemas_->has(schema);
}

void App::latch_estop(const EstopLatchState& cause, bool persist_now) {
  if (!latch_.latch(cause)) return;  // already latched: the first cause stays
  queue_event({{"type", "event"},
               {"kind", "emergency_stop_latched"},
               {"source", cause.source},
               {"message", cause.reason}});
  if (persist_now) {
    try {
      store_->save_estop_latch(cause);
    } catch (const std::exception& e) {
      // Latched in memory all the same: refusing runs does not need the disk.
      spdlog::error("the emergency stop latch could not be stored: {}", log_safe(e.what()));
    }
  } else {
    writer_->push_action([cause](SQLite::Database& db) {
      write_estop_latch(db, cause);
      spdlog::warn("emergency stop latched ({}): {}", cause.source, log_safe(cause.reason));
    });
  }
}

void App::refuse_if_latched() const {
  const EstopLatchState l = latch_.state();
  if (!l.latched) return;
  throw ApiError{409,
                 "emergency_stop_latched",
                 "the emergency stop is latched (" + l.source + ", " + l.at + ": " + l.reason +
                     "); an operator resets it with POST /api/v1/emergency-stop/reset",
                 "",
                 {{"emergency_stop", estop_json(l)}}};
}

void App::audit(const Principal& who, const Request& req, const std::string& action,
                const std::string& target, const std::string& detail) {
  AuditRow row;
  row.actor = who.name;
  row.role = role_name(who.role);
  row.action = action;
  row.target = target;
  row.detail = detail;
  row.remote = req.remote;
  try {
    store_->add_audit(row);
  } catch (const std::exception& e) {
    metrics_.audit_failures.fetch_add(1);
    spdlog::error("audit row not stored ({}): {} {} {} {} [{}]", log_safe(e.what()),
                  log_safe(row.actor), log_safe(row.action), log_safe(row.target),
                  log_safe(row.detail), log_safe(row.remote));
  }
}

std::vector<TelemetryItem> App::telemetry_items() {
  std::vector<TelemetryItem> out;
  const auto stamp =
      static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count());
  for (auto& e : events_.take()) {
    auto text = std::make_shared<const std::string>(dump_json(e));
    out.push_back(TelemetryItem{Channel::Events, stamp, text, text});
  }
  const TelemetrySample s = control_->latest();
  const auto view = control_->run_view();
  json j{{"type", "telemetry"},
         {"run_id", view ? json(view->run_id) : json(nullptr)},
         {"run_status", view ? "active" : "idle"},
         {"maneuvers", view ? view->maneuvers : 0},
         {"state", s},
         {"emergency_stop", estop_json(latch_.state())}};
  auto text = std::make_shared<const std::string>(dump_json(j));
  out.push_back(TelemetryItem{Channel::State, stamp, text, text});
  return out;
}

}  // namespace dockpilot::server
