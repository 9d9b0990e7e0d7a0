#include "daemon/Migrations.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <SQLiteCpp/SQLiteCpp.h>

namespace dockpilot::server {

namespace fs = std::filesystem;

std::vector<Migration> load_migrations(const std::string& dir) {
  static const std::regex name_re("^([0-9]{4})_[a-z0-9_]+\\.sql$");
  std::map<int, Migration> by_number;
  if (!fs::is_directory(dir)) throw std::runtime_error("migrations: not a directory: " + dir);
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().extension() != ".sql") continue;
    std::string file = e.path().filename().string();
    std::smatch m;
    if (!std::regex_match(file, m, name_re))
      throw std::runtime_error("migrations: " + file + ": name must be NNNN_lowercase_name.sql");
    int n = std::stoi(m[1].str());
    if (n == 0) throw std::runtime_error("migrations: " + file + ": numbering starts at 0001");
    if (by_number.count(n))
      throw std::runtime_error("migrations: " + file + ": number " + m[1].str() +
                               " is also used by " + by_number[n].name);
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    by_number[n] = Migration{n, file, ss.str()};
  }
  std::vector<Migration> out;
  int expect = 1;
  for (auto& [n, m] : by_number) {
    if (n != expect)
      throw std::runtime_error("migrations: " + m.name + ": gap, expected number " +
                               std::to_string(expect));
    out.push_back(std::move(m));
    ++expect;
  }
  return out;
}

int schema_version(SQLite::Database& db) {
  return db.execAndGet("PRAGMA user_version").getInt();
}

int apply_migrations(SQLite::Database& db, const std::vector<Migration>& migrations, int up_to) {
  int version = schema_version(db);
  int newest = migrations.empty() ? 0 : migrations.back().number;
  if (version > newest)
    throw std::runtime_error("database schema version " + std::to_string(version) +
                             " is newer than this daemon's newest migration " +
                             std::to_string(newest));
  for (const auto& m : migrations) {
    if (m.number <= version || m.number > up_to) continue;
    SQLite::Transaction tx(db, SQLite::TransactionBehavior::IMMEDIATE);
    try {
      db.exec(m.sql);
      // PRAGMA takes no bound parameters; the number is ours, not user input.
      db.exec("PRAGMA user_version = " + std::to_string(m.number));
    } catch (const std::exception& e) {
      throw std::runtime_error("migration " + m.name + " failed: " + e.what());
    }
    tx.commit();
    version = m.number;
  }
  return version;
}

}  // namespace dockpilot::server
