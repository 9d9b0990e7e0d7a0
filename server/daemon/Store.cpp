#include "daemon/Store.hpp"

#include <chrono>
#include <ctime>

#include <SQLiteCpp/SQLiteCpp.h>

namespace dockpilot::server {

std::unique_ptr<SQLite::Database> open_database(const std::string& path) {
  auto db = std::make_unique<SQLite::Database>(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
  db->setBusyTimeout(5000);
  db->exec("PRAGMA journal_mode = WAL");
  db->exec("PRAGMA synchronous = NORMAL");
  db->exec("PRAGMA foreign_keys = ON");
  return db;
}

std::string Store::now_iso() {
  using namespace std::chrono;
  auto now = system_clock::now();
  auto ms = duration_cast<milliseconds>(now.time_since_epoch()).count() % 1000;
  std::time_t t = system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms));
  return out;
}

Store::Store(const std::string& path, const std::vector<Migration>& migrations) : path_(path) {
  db_ = open_database(path);
  apply_migrations(*db_, migrations);
}

Store::~Store() = default;

int Store::schema_version() {
  std::lock_guard lock(mutex_);
  return server::schema_version(*db_);
}

static std::string col_text(SQLite::Statement& q, int i) {
  auto c = q.getColumn(i);
  return c.isNull() ? std::string() : c.getString();
}

static void bind_text_or_null(SQLite::Statement& q, int i, const std::string& s) {
  if (s.empty())
    q.bind(i);
  else
    q.bind(i, s);
}

std::vector<std::string> Store::abort_active_runs(const std::string& reason) {
  std::lock_guard lock(mutex_);
  std::vector<std::string> ids;
  SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
  SQLite::Statement q(*db_, "SELECT id FROM runs WHERE status = 'active'");
  while (q.executeStep()) ids.push_back(q.getColumn(0).getString());
  SQLite::Statement u(*db_,
                      "UPDATE runs SET status = 'aborted', reason = ?, ended_at = ? WHERE id = ?");
  SQLite::Statement ev(
      *db_, "INSERT INTO events(at, run_id, kind, message) VALUES(?, ?, 'run_aborted', ?)");
  for (const auto& id : ids) {
    u.bind(1, reason);
    u.bind(2, now_iso());
    u.bind(3, id);
    u.exec();
    u.reset();
    ev.bind(1, now_iso());
    ev.bind(2, id);
    ev.bind(3, reason);
    ev.exec();
    ev.reset();
  }
  tx.commit();
  return ids;
}

void Store::insert_scenario(const ScenarioRow& row) {
  std::lock_guard lock(mutex_);
  SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
  SQLite::Statement q(
      *db_, "INSERT INTO scenarios(id, name, body, created_at, updated_at) VALUES(?, ?, ?, ?, ?)");
  q.bind(1, row.id);
  q.bind(2, row.name);
  q.bind(3, row.body);
  q.bind(4, row.created_at);
  q.bind(5, row.updated_at);
  q.exec();
  tx.commit();
}

bool Store::replace_scenario(const std::string& id, const std::string& name,
                             const std::string& body) {
  std::lock_guard lock(mutex_);
  SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
  SQLite::Statement q(*db_, "UPDATE scenarios SET name = ?, body = ?, updated_at = ? WHERE id = ?");
  q.bind(1, name);
  q.bind(2, body);
  q.bind(3, now_iso());
  q.bind(4, id);
  int n = q.exec();
  tx.commit();
  return n > 0;
}

Store::ScenarioDelete Store::delete_scenario(const std::string& id) {
  std::lock_guard lock(mutex_);
  SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
  ScenarioDelete out;
  SQLite::Statement f(*db_, "SELECT COUNT(*) FROM scenarios WHERE id = ?");
  f.bind(1, id);
  f.executeStep();
  out.found = f.getColumn(0).getInt64() > 0;
  if (!out.found) return out;
  SQLite::Statement c(*db_,
                      "SELECT (SELECT COUNT(*) FROM plans WHERE scenario_id = ?1), "
                      "(SELECT COUNT(*) FROM runs WHERE plan_id IN "
                      "(SELECT id FROM plans WHERE scenario_id = ?1))");
  c.bind(1, id);
  c.executeStep();
  out.plans = c.getColumn(0).getInt64();
  out.runs = c.getColumn(1).getInt64();
  if (out.plans > 0) return out;  // rolled back: nothing changed
  SQLite::Statement q(*db_, "DELETE FROM scenarios WHERE id = ?");
  q.bind(1, id);
  out.deleted = q.exec() > 0;
  tx.commit();
  return out;
}

static ScenarioRow read_scenario(SQLite::Statement& q) {
  return ScenarioRow{col_text(q, 0), col_text(q, 1), col_text(q, 2), col_text(q, 3),
                     col_text(q, 4)};
}

std::optional<ScenarioRow> Store::get_scenario(const std::string& id) {
  std::lock_guard lock(mutex_);
  SQLite::Statement q(*db_,
                      "SELECT id, name, body, created_at, updated_at FROM scenarios WHERE id = ?");
  q.bind(1, id);
  if (!q.executeStep()) return std::nullopt;
  return read_scenario(q);
}

std::vector<ScenarioRow> Store::list_scenarios() {
  std::lock_guard lock(mutex_);
  SQLite::Statement q(
      *db_, "SELECT id, name, body, created_at, updated_at FROM scenarios ORDER BY created_at, id");
  std::vector<ScenarioRow> out;
  while (q.executeStep()) out.push_back(read_scenario(q));
  return out;
}

void Store::insert_plan(const PlanRow& r) {
  std::lock_guard lock(mutex_);
  SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
  SQLite::Statement q(*db_,
                      "INSERT INTO plans(id, scenario_id, request, status, planner, created_at) "
                      "VALUES(?, ?, ?, ?, ?, ?)");
  q.bind(1, r.id);
  bind_text_or_null(q, 2, r.scenario_id);
  q.bind(3, r.request);
  q.bind(4, r.status);
  bind_text_or_null(q, 5, r.planner);
  q.bind(6, r.created_at);
  q.exec();
  tx.commit();
}

void Store::update_plan(const PlanRow& r) {
  std::lock_guard lock(mutex_);
  SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
  SQLite::Statement q(*db_,
                      "UPDATE plans SET status = ?, planner = ?, result = ?, stats = ?, reason = "
                      "?, tree = ?, finished_at = ? WHERE id = ?");
  q.bind(1, r.status);
  bind_text_or_null(q, 2, r.planner);
  bind_text_or_null(q, 3, r.result);
  bind_text_or_null(q, 4, r.stats);
  bind_text_or_null(q, 5, r.reason);
  bind_text_or_null(q, 6, r.tree);
  bind_text_or_null(q, 7, r.finished_at);
  q.bind(8, r.id);
  q.exec();
  tx.commit();
}

static const char* kPlanCols =
    "SELECT id, scenario_id, request, status, planner, result, stats, reason, tree, created_at, "
    "finished_at FROM plans";

static PlanRow read_plan(SQLite::Statement& q) {
  PlanRow r;
  r.id = col_text(q, 0);
  r.scenario_id = col_text(q, 1);
  r.request = col_text(q, 2);
  r.status = col_text(q, 3);
  r.planner = col_text(q, 4);
  r.result = col_text(q, 5);
  r.stats = col_text(q, 6);
  r.reason = col_text(q, 7);
  r.tree = col_text(q, 8);
  r.created_at = col_text(q, 9);
  r.finished_at = col_text(q, 10);
  return r;
}

std::optional<PlanRow> Store::get_plan(const std::string& id) {
  std::lock_guard lock(mutex_);
  SQLite::Statement q(*db_, std::string(kPlanCols) + " WHERE id = ?");
  q.bind(1, id);
  if (!q.executeStep()) return std::nullopt;
  return read_plan(q);
}

std::vector<PlanRow> Store::list_plans(int limit) {
  std::lock_guard lock(mutex_);
  // Without result and tree: a list of 200 plans with their trees would be tens of megabytes
  // held for one answer that shows neither.
  SQLite::Statement q(
      *db_,
      "SELECT id, scenario_id, request, status, planner, NULL, stats, reason, NULL, "
      "created_at, finished_at FROM plans ORDER BY created_at DESC, id LIMIT ?");
  q.bind(1, limit);
  std::vector<PlanRow> out;
  while (q.executeStep()) out.push_back(read_plan(q));
  return out;
}

void Store::insert_run(const RunRow& r) {
  std::lock_guard lock(mutex_);
  SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
  SQLite::Statement q(
      *db_, "INSERT INTO runs(id, plan_id, status, started_at, candump) VALUES(?, ?, ?, ?, ?)");
  q.bind(1, r.id);
  q.bind(2, r.plan_id);
  q.bind(3, r.status);
  q.bind(4, r.started_at);
  bind_text_or_null(q, 5, r.candump);
  q.exec();
  tx.commit();
}

void Store::end_run(const std::string& id, const std::string& status, const std::string& reason) {
  std::lock_guard lock(mutex_);
  SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
  SQLite::Statement q(*db_, "UPDATE runs SET status = ?, reason = ?, ended_at = ? WHERE id = ?");
  q.bind(1, status);
  q.bind(2, reason);
  q.bind(3, now_iso());
  q.bind(4, id);
  q.exec();
  tx.commit();
}

static RunRow read_run(SQLite::Statement& q) {
  return RunRow{col_text(q, 0), col_text(q, 1), col_text(q, 2), col_text(q, 3),
                col_text(q, 4), col_text(q, 5), col_text(q, 6), col_text(q, 7)};
}

std::optional<RunRow> Store::get_run(const std::string& id) {
  std::lock_guard lock(mutex_);
  SQLite::Statement q(
      *db_,
      "SELECT id, plan_id, status, reason, metrics, started_at, ended_at, candump FROM runs "
      "WHERE id = ?");
  q.bind(1, id);
  if (!q.executeStep()) return std::nullopt;
  return read_run(q);
}

std::vector<RunRow> Store::list_runs(int limit) {
  std::lock_guard lock(mutex_);
  SQLite::Statement q(*db_,
                      "SELECT id, plan_id, status, reason, metrics, started_at, ended_at, candump "
                      "FROM runs ORDER BY started_at DESC, id LIMIT ?");
  q.bind(1, limit);
  std::vector<RunRow> out;
  while (q.executeStep()) out.push_back(read_run(q));
  return out;
}

std::vector<TelemetrySample> Store::telemetry(const std::string& run_id, std::int64_t from_seq,
                                              int limit) {
  std::lock_guard lock(mutex_);
  SQLite::Statement q(*db_,
                      "SELECT seq, t, x_truck, y_truck, x_trailer, y_trailer, beta, delta, "
                      "steering, steering_cmd, v, v_cmd, maneuver, state, e_lat "
                      "FROM run_telemetry WHERE run_id = ? AND seq >= ? ORDER BY seq LIMIT ?");
  q.bind(1, run_id);
  q.bind(2, static_cast<std::int64_t>(from_seq));
  q.bind(3, limit);
  std::vector<TelemetrySample> out;
  while (q.executeStep()) {
    TelemetrySample s;
    s.seq = q.getColumn(0).getInt64();
    s.t = q.getColumn(1).getDouble();
    s.truck.x = q.getColumn(2).getDouble();
    s.truck.y = q.getColumn(3).getDouble();
    s.trailer.x = q.getColumn(4).getDouble();
    s.trailer.y = q.getColumn(5).getDouble();
    s.truck.beta = s.trailer.beta = q.getColumn(6).getDouble();
    s.truck.delta = s.trailer.delta = q.getColumn(7).getDouble();
    s.steering = q.getColumn(8).getDouble();
    s.steering_cmd = q.getColumn(9).getDouble();
    s.v = q.getColumn(10).getDouble();
    s.v_cmd = q.getColumn(11).getDouble();
    s.maneuver = q.getColumn(12).getInt();
    std::string st = q.getColumn(13).getString();
    for (auto p :
         {RunPhase::Idle, RunPhase::Driving, RunPhase::Braking, RunPhase::SteeringAtStandstill,
          RunPhase::Stopping, RunPhase::Done, RunPhase::Paused})
      if (st == phase_name(p)) s.phase = p;
    s.e_lat = q.getColumn(14).getDouble();
    out.push_back(s);
  }
  return out;
}

std::int64_t Store::telemetry_count(const std::string& run_id) {
  std::lock_guard lock(mutex_);
  SQLite::Statement q(*db_, "SELECT COUNT(*) FROM run_telemetry WHERE run_id = ?");
  q.bind(1, run_id);
  q.executeStep();
  return q.getColumn(0).getInt64();
}

std::optional<std::string> Store::stored_vehicle() {
  std::lock_guard lock(mutex_);
  SQLite::Statement q(*db_, "SELECT body FROM vehicle WHERE id = 1");
  if (!q.executeStep()) return std::nullopt;
  return q.getColumn(0).getString();
}

void Store::save_vehicle(const std::string& body, const std::string& by) {
  std::lock_guard lock(mutex_);
  SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
  const std::string at = now_iso();
  SQLite::Statement q(*db_,
                      "INSERT INTO vehicle(id, body, updated_at, updated_by) VALUES(1, ?, ?, ?) "
                      "ON CONFLICT(id) DO UPDATE SET body = excluded.body, "
                      "updated_at = excluded.updated_at, updated_by = excluded.updated_by");
  q.bind(1, body);
  q.bind(2, at);
  q.bind(3, by);
  q.exec();
  SQLite::Statement e(*db_, "INSERT INTO events(at, run_id, kind, message) VALUES(?, NULL, ?, ?)");
  e.bind(1, at);
  e.bind(2, "vehicle_changed");
  e.bind(3, "by " + by);
  e.exec();
  tx.commit();
}

void write_estop_latch(SQLite::Database& db, const EstopLatchState& s) {
  SQLite::Statement q(
      db,
      "INSERT INTO estop_latch(id, latched, source, reason, latched_at, latched_by, "
      "reset_at, reset_by) VALUES(1, 1, ?, ?, ?, ?, NULL, NULL) "
      "ON CONFLICT(id) DO UPDATE SET latched = 1, source = excluded.source, "
      "reason = excluded.reason, latched_at = excluded.latched_at, "
      "latched_by = excluded.latched_by, reset_at = NULL, reset_by = NULL");
  q.bind(1, s.source);
  q.bind(2, s.reason);
  q.bind(3, s.at);
  if (s.by.empty())
    q.bind(4);
  else
    q.bind(4, s.by);
  q.exec();
  SQLite::Statement e(db, "INSERT INTO events(at, run_id, kind, message) VALUES(?, NULL, ?, ?)");
  e.bind(1, s.at);
  e.bind(2, "emergency_stop_latched");
  e.bind(3, s.source + ": " + s.reason);
  e.exec();
}

EstopLatchState Store::estop_latch() {
  std::lock_guard lock(mutex_);
  SQLite::Statement q(*db_,
                      "SELECT latched, source, reason, latched_at, latched_by FROM estop_latch "
                      "WHERE id = 1");
  EstopLatchState s;
  if (!q.executeStep() || q.getColumn(0).getInt() == 0) return s;
  s.latched = true;
  s.source = col_text(q, 1);
  s.reason = col_text(q, 2);
  s.at = col_text(q, 3);
  s.by = col_text(q, 4);
  return s;
}

void Store::save_estop_latch(const EstopLatchState& s) {
  std::lock_guard lock(mutex_);
  SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
  write_estop_latch(*db_, s);
  tx.commit();
}

void Store::reset_estop_latch(const std::string& by, const EstopLatchState& was) {
  std::lock_guard lock(mutex_);
  SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
  const std::string at = now_iso();
  SQLite::Statement q(
      *db_, "UPDATE estop_latch SET latched = 0, reset_at = ?, reset_by = ? WHERE id = 1");
  q.bind(1, at);
  q.bind(2, by);
  q.exec();
  SQLite::Statement e(*db_, "INSERT INTO events(at, run_id, kind, message) VALUES(?, NULL, ?, ?)");
  e.bind(1, at);
  e.bind(2, "emergency_stop_reset");
  e.bind(3, "by " + by + " (latched by " + was.source + " at " + was.at + ": " + was.reason + ")");
  e.exec();
  tx.commit();
}

void Store::add_event(const std::string& run_id, const std::string& kind,
                      const std::string& message) {
  std::lock_guard lock(mutex_);
  SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
  SQLite::Statement q(*db_, "INSERT INTO events(at, run_id, kind, message) VALUES(?, ?, ?, ?)");
  q.bind(1, now_iso());
  bind_text_or_null(q, 2, run_id);
  q.bind(3, kind);
  q.bind(4, message);
  q.exec();
  tx.commit();
}

std::vector<EventRow> Store::list_events(int limit) {
  std::lock_guard lock(mutex_);
  SQLite::Statement q(*db_,
                      "SELECT id, at, run_id, kind, message FROM events ORDER BY id DESC LIMIT ?");
  q.bind(1, limit);
  std::vector<EventRow> out;
  while (q.executeStep())
    out.push_back(EventRow{q.getColumn(0).getInt64(), col_text(q, 1), col_text(q, 2),
                           col_text(q, 3), col_text(q, 4)});
  return out;
}

static std::string cut_utf8(std::string s, std::size_t max) {
  if (s.size() <= max) return s;
  std::size_t n = max;
  // Back to the first byte of a character (continuation bytes are 10xxxxxx).
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  s.resize(n);
  return s;
}

std::int64_t Store::add_audit(AuditRow row) {
  if (row.at.empty()) row.at = now_iso();
  row.detail = cut_utf8(std::move(row.detail), kAuditDetailMax);
  std::lock_guard lock(mutex_);
  SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
  SQLite::Statement q(*db_,
                      "INSERT INTO audit(at, actor, role, action, target, detail, remote) "
                      "VALUES(?, ?, ?, ?, ?, ?, ?)");
  q.bind(1, row.at);
  q.bind(2, row.actor);
  q.bind(3, row.role);
  q.bind(4, row.action);
  bind_text_or_null(q, 5, row.target);
  q.bind(6, row.detail);
  bind_text_or_null(q, 7, row.remote);
  q.exec();
  const std::int64_t id = db_->getLastInsertRowid();
  tx.commit();
  return id;
}

std::vector<AuditRow> Store::list_audit(int limit, const std::string& since) {
  std::lock_guard lock(mutex_);
  SQLite::Statement q(*db_,
                      "SELECT id, at, actor, role, action, target, detail, remote FROM audit "
                      "WHERE at >= ? ORDER BY id DESC LIMIT ?");
  q.bind(1, since);
  q.bind(2, limit);
  std::vector<AuditRow> out;
  while (q.executeStep())
    out.push_back(AuditRow{q.getColumn(0).getInt64(), col_text(q, 1), col_text(q, 2),
                           col_text(q, 3), col_text(q, 4), col_text(q, 5), col_text(q, 6),
                           col_text(q, 7)});
  return out;
}

}  // namespace dockpilot::server
