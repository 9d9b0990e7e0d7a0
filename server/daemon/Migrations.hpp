#pragma once

#include <string>
#include <vector>

namespace SQLite {
class Database;
}

namespace dockpilot::server {

/// One file migrations/NNNN_name.sql.
struct Migration {
  int number = 0;
  std::string name;  ///< file name
  std::string sql;
};

/// Reads every *.sql file of `dir`. Throws std::runtime_error naming the file when a name is
/// not NNNN_name.sql, a number repeats, or the numbers do not run 1, 2, ... without a gap.
std::vector<Migration> load_migrations(const std::string& dir);

/// Applies the migrations numbered above the database's PRAGMA user_version, up to `up_to`,
/// each in one BEGIN IMMEDIATE transaction that also sets user_version. Throws when the
/// database is newer than the newest migration. Returns the resulting user_version.
int apply_migrations(SQLite::Database& db, const std::vector<Migration>& migrations,
                     int up_to = 1 << 30);

int schema_version(SQLite::Database& db);

}  // namespace dockpilot::server
