#include <gtest/gtest.h>

#include <fstream>

#include <SQLiteCpp/SQLiteCpp.h>

#include "TestConfig.hpp"
#include "daemon/Migrations.hpp"
#include "daemon/Store.hpp"

using namespace dockpilot::server;
using namespace dockpilot::server::test;

static const std::string kDir = std::string(DOCKPILOT_SOURCE_DIR) + "/migrations";

TEST(Migrations, RepositoryNumberingIsUniqueAndGapless) {
  auto ms = load_migrations(kDir);
  ASSERT_GE(ms.size(), 2u);
  for (std::size_t i = 0; i < ms.size(); ++i)
    EXPECT_EQ(ms[i].number, static_cast<int>(i) + 1) << ms[i].name;
}

TEST(Migrations, RejectsGapsDuplicatesAndBadNames) {
  TempDir d;
  std::ofstream(d.path / "0001_a.sql") << "CREATE TABLE a(x);";
  std::ofstream(d.path / "0003_c.sql") << "CREATE TABLE c(x);";
  try {
    load_migrations(d.path.string());
    FAIL() << "gap accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("0003_c.sql: gap"), std::string::npos) << e.what();
  }
  std::ofstream(d.path / "0002_b.sql") << "CREATE TABLE b(x);";
  std::ofstream(d.path / "0002_b2.sql") << "CREATE TABLE b2(x);";
  EXPECT_THROW(load_migrations(d.path.string()), std::runtime_error);
  std::filesystem::remove(d.path / "0002_b2.sql");
  EXPECT_EQ(load_migrations(d.path.string()).size(), 3u);
  std::ofstream(d.path / "4_bad.sql") << "";
  EXPECT_THROW(load_migrations(d.path.string()), std::runtime_error);
}

TEST(Migrations, DatabaseCreatedAtEachVersionOpensUnderTheNext) {
  auto ms = load_migrations(kDir);
  for (int n = 1; n < static_cast<int>(ms.size()); ++n) {
    TempDir d;
    const std::string path = (d.path / "db.sqlite").string();
    {
      auto db = open_database(path);
      EXPECT_EQ(apply_migrations(*db, ms, n), n);
      // Data written by a daemon of version n survives the upgrade.
      db->exec(
          "INSERT INTO scenarios(id, name, body, created_at, updated_at) VALUES('s1', 'n', '{}', "
          "'t', 't')");
    }
    {
      auto db = open_database(path);
      EXPECT_EQ(apply_migrations(*db, ms, n + 1), n + 1);
      EXPECT_EQ(db->execAndGet("SELECT name FROM scenarios WHERE id = 's1'").getString(), "n");
    }
    Store store(path, ms);  // and the full daemon start-up path
    EXPECT_EQ(store.schema_version(), ms.back().number);
  }
}

TEST(Migrations, FailedMigrationLeavesVersionAndSchemaUnchanged) {
  TempDir d;
  std::ofstream(d.path / "0001_a.sql") << "CREATE TABLE a(x);";
  std::ofstream(d.path / "0002_b.sql") << "CREATE TABLE b(x); THIS IS NOT SQL;";
  auto ms = load_migrations(d.path.string());
  auto db = open_database((d.path / "db.sqlite").string());
  EXPECT_THROW(apply_migrations(*db, ms), std::runtime_error);
  EXPECT_EQ(schema_version(*db), 1);
  EXPECT_FALSE(db->tableExists("b"));
}

TEST(Migrations, NewerDatabaseIsRefused) {
  TempDir d;
  auto ms = load_migrations(kDir);
  auto db = open_database((d.path / "db.sqlite").string());
  db->exec("PRAGMA user_version = 999");
  EXPECT_THROW(apply_migrations(*db, ms), std::runtime_error);
}

TEST(Store, WalModeAndAbortOfActiveRuns) {
  TempDir d;
  const std::string path = (d.path / "db.sqlite").string();
  Store store(path, load_migrations(kDir));
  store.insert_run({"r1", "p1", "active", "", "", Store::now_iso(), "", ""});
  store.insert_run({"r2", "p1", "parked", "", "", Store::now_iso(), "", ""});
  auto db = open_database(path);
  EXPECT_EQ(db->execAndGet("PRAGMA journal_mode").getString(), "wal");
  auto ids = store.abort_active_runs("died");
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_EQ(ids[0], "r1");
  EXPECT_EQ(store.get_run("r1")->status, "aborted");
  EXPECT_EQ(store.get_run("r1")->reason, "died");
  EXPECT_EQ(store.get_run("r2")->status, "parked");
  EXPECT_TRUE(store.abort_active_runs("again").empty());
}
