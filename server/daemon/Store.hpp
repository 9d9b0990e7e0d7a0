#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "daemon/EstopLatch.hpp"
#include "daemon/Migrations.hpp"
#include "daemon/TelemetrySample.hpp"

namespace SQLite {
class Database;
}

namespace dockpilot::server {

struct ScenarioRow {
  std::string id, name, body, created_at, updated_at;
};

struct PlanRow {
  std::string id, scenario_id, request, status, planner, result, stats, reason, tree, created_at,
      finished_at;
};

struct RunRow {
  std::string id, plan_id, status, reason, metrics, started_at, ended_at;
  std::string candump;  ///< the run's candump log, relative to the database's directory ("" none)
};

struct EventRow {
  std::int64_t id = 0;
  std::string at, run_id, kind, message;
};

/// One row of the audit trail (migrations/0007_audit.sql).
struct AuditRow {
  std::int64_t id = 0;
  std::string at;      ///< UTC, Store::now_iso()
  std::string actor;   ///< token name
  std::string role;    ///< viewer | operator
  std::string action;  ///< plan_submitted, run_started, ...
  std::string target;  ///< id acted on, "" when none
  std::string detail;  ///< short, at most kAuditDetailMax bytes
  std::string remote;  ///< peer address, "" when unknown
};
inline constexpr std::size_t kAuditDetailMax = 200;

/// Opens a connection the way every daemon connection is opened: WAL, busy timeout, foreign
/// keys on.
std::unique_ptr<SQLite::Database> open_database(const std::string& path);

/// Writes the latched emergency stop (table estop_latch) and its event on `db`, in the caller's
/// transaction if any: shared by the Store (API threads) and the telemetry writer's actions
/// (latches of the control thread, which never touches the disk itself).
void write_estop_latch(SQLite::Database& db, const EstopLatchState& s);

/// The daemon's SQLite store for API requests (one connection, serialised by a mutex). The
/// control loop never calls it: telemetry goes through TelemetryWriter on its own connection.
/// Every write runs in BEGIN IMMEDIATE so it takes the write lock up front instead of failing
/// half-way on a busy database.
class Store {
 public:
  /// Opens (creating if needed) and migrates the database. Throws std::runtime_error.
  Store(const std::string& path, const std::vector<Migration>& migrations);
  ~Store();

  int schema_version();
  const std::string& path() const { return path_; }

  /// Marks runs left 'active' by a daemon that died as 'aborted'; returns their ids.
  std::vector<std::string> abort_active_runs(const std::string& reason);

  void insert_scenario(const ScenarioRow& row);
  bool replace_scenario(const std::string& id, const std::string& name, const std::string& body);
  /// What delete_scenario found: the scenario, and the plans naming it and their runs.
  struct ScenarioDelete {
    bool found = false;
    bool deleted = false;
    std::int64_t plans = 0, runs = 0;
  };
  /// Deletes the scenario unless a plan names it (counted in the same transaction).
  ScenarioDelete delete_scenario(const std::string& id);
  std::optional<ScenarioRow> get_scenario(const std::string& id);
  std::vector<ScenarioRow> list_scenarios();

  void insert_plan(const PlanRow& row);
  void update_plan(const PlanRow& row);  ///< status, planner, result, stats, reason, tree
  std::optional<PlanRow> get_plan(const std::string& id);
  /// Newest first, without `result` and `tree` (empty).
  std::vector<PlanRow> list_plans(int limit);

  void insert_run(const RunRow& row);
  void end_run(const std::string& id, const std::string& status, const std::string& reason);
  std::optional<RunRow> get_run(const std::string& id);
  std::vector<RunRow> list_runs(int limit);

  std::vector<TelemetrySample> telemetry(const std::string& run_id, std::int64_t from_seq,
                                         int limit);
  std::int64_t telemetry_count(const std::string& run_id);

  /// The vehicle set through the API (JSON text), or nullopt when none was ever set.
  std::optional<std::string> stored_vehicle();
  /// Stores (replaces) the vehicle JSON together with an event, in one transaction.
  void save_vehicle(const std::string& body, const std::string& by);

  /// The latch as last stored (latched = false when never latched or reset).
  EstopLatchState estop_latch();
  /// Stores a latch (and its event) in one transaction.
  void save_estop_latch(const EstopLatchState& s);
  /// Stores the reset of the latch by `by` (and its event) in one transaction.
  void reset_estop_latch(const std::string& by, const EstopLatchState& was);

  /// Appends an audit row (at, when empty, is now; detail cut to kAuditDetailMax bytes at a
  /// UTF-8 character boundary). Returns its id.
  std::int64_t add_audit(AuditRow row);
  /// Newest first, at most `limit`; `since` (an ISO time as written, "" = none): rows at or after.
  std::vector<AuditRow> list_audit(int limit, const std::string& since);

  void add_event(const std::string& run_id, const std::string& kind, const std::string& message);
  std::vector<EventRow> list_events(int limit);

  static std::string now_iso();

 private:
  std::string path_;
  std::mutex mutex_;
  std::unique_ptr<SQLite::Database> db_;
};

}  // namespace dockpilot::server
