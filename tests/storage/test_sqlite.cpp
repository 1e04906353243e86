#include "storage/sqlite.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <limits>

#include "tests/storage/fixtures.hpp"

namespace plans::storage {
namespace {

using test::TempDir;

TEST(Database, ExecPrepareBindStepAndColumns) {
  TempDir dir;
  Database db = Database::open(dir / "a.db", OpenMode::read_write_create);
  db.exec("CREATE TABLE t (r REAL, i INTEGER, s TEXT, b BLOB)");
  Statement insert(db, "INSERT INTO t VALUES (?1, ?2, ?3, ?4)");
  const std::vector<std::byte> blob{std::byte{0}, std::byte{0xff}, std::byte{7}};
  insert.bind_real(1, 0.1).bind_int(2, -(1LL << 60)).bind_text(3, "Ny-Ålesund").bind_blob(4, blob).run();
  // A NaN and an empty blob: NaN becomes NULL (and reads as NaN), the empty blob stays a blob.
  insert.bind_real(1, std::numeric_limits<double>::quiet_NaN()).bind_int(2, 0).bind_text(3, "").bind_blob(4, {}).run();
  EXPECT_EQ(db.last_insert_rowid(), 2);
  EXPECT_EQ(db.query_int("SELECT count(*) FROM t WHERE r IS NULL"), 1);
  EXPECT_EQ(db.query_int("SELECT count(*) FROM t WHERE b IS NULL"), 0);

  Statement select(db, "SELECT r, i, s, b FROM t ORDER BY rowid");
  ASSERT_TRUE(select.step());
  EXPECT_EQ(select.column_real(0), 0.1);
  EXPECT_EQ(select.column_int(1), -(1LL << 60));
  EXPECT_EQ(select.column_text(2), "Ny-Ålesund");
  EXPECT_EQ(select.column_blob(3), blob);
  ASSERT_TRUE(select.step());
  EXPECT_TRUE(std::isnan(select.column_real(0)));
  EXPECT_TRUE(select.column_is_null(0));
  EXPECT_TRUE(select.column_blob(3).empty());
  EXPECT_FALSE(select.step());
}

TEST(Database, ErrorsNameTheFileTheStatementAndSqlitesMessage) {
  TempDir dir;
  const auto path = dir / "a.db";
  Database db = Database::open(path, OpenMode::read_write_create);
  try {
    db.exec("SELECT * FROM no_such_table");
    FAIL() << "no error";
  } catch (const StorageError& e) {
    EXPECT_EQ(e.primary_code(), SQLITE_ERROR);
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(e.statement(), "SELECT * FROM no_such_table");
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find("no such table: no_such_table"), std::string::npos) << what;
    EXPECT_NE(what.find("SELECT * FROM no_such_table"), std::string::npos) << what;
  }
  // A constraint failure reports the extended code and the statement it happened in.
  db.exec("CREATE TABLE u (k INTEGER PRIMARY KEY, v TEXT NOT NULL)");
  Statement s(db, "INSERT INTO u (k, v) VALUES (?1, ?2)");
  s.bind_int(1, 1).bind_text(2, "a").run();
  s.bind_int(1, 1).bind_text(2, "b");
  try {
    s.step();
    FAIL() << "no error";
  } catch (const StorageError& e) {
    EXPECT_EQ(e.code(), SQLITE_CONSTRAINT_PRIMARYKEY);
    EXPECT_EQ(e.statement(), "INSERT INTO u (k, v) VALUES (?1, ?2)");
  }
}

TEST(Database, OpeningAMissingFileWithoutCreateFails) {
  TempDir dir;
  const auto path = dir / "missing.db";
  EXPECT_THROW(Database::open(path, OpenMode::read_write), StorageError);
  EXPECT_FALSE(std::filesystem::exists(path));
  try {
    Database::open(dir / "no-dir" / "x.db", OpenMode::read_write_create);
    FAIL() << "no error";
  } catch (const StorageError& e) {
    EXPECT_EQ(e.primary_code(), SQLITE_CANTOPEN);
    EXPECT_NE(std::string(e.what()).find("no-dir"), std::string::npos);
  }
}

TEST(Database, WalWithSynchronousNormal) {
  TempDir dir;
  Database db = Database::open(dir / "a.db", OpenMode::read_write_create);
  db.use_wal();
  EXPECT_EQ(db.query_text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(db.query_int("PRAGMA synchronous"), 1);  // NORMAL
  EXPECT_FALSE(db.read_only());
}

TEST(Database, ReadOnlyConnectionCannotWrite) {
  TempDir dir;
  {
    Database db = Database::open(dir / "a.db", OpenMode::read_write_create);
    db.exec("CREATE TABLE t (x)");
  }
  Database ro = Database::open(dir / "a.db", OpenMode::read_only);
  EXPECT_TRUE(ro.read_only());
  try {
    ro.exec("INSERT INTO t VALUES (1)");
    FAIL() << "no error";
  } catch (const StorageError& e) {
    EXPECT_EQ(e.primary_code(), SQLITE_READONLY);
  }
}

TEST(Transaction, RollsBackUnlessCommitted) {
  TempDir dir;
  Database db = Database::open(dir / "a.db", OpenMode::read_write_create);
  db.exec("CREATE TABLE t (x)");
  {
    Transaction tx(db);
    db.exec("INSERT INTO t VALUES (1)");
  }
  EXPECT_EQ(db.query_int("SELECT count(*) FROM t"), 0);
  {
    Transaction tx(db);
    db.exec("INSERT INTO t VALUES (2)");
    tx.commit();
  }
  EXPECT_EQ(db.query_int("SELECT count(*) FROM t"), 1);
  // An exception inside the transaction leaves nothing behind and the connection usable.
  try {
    Transaction tx(db);
    db.exec("INSERT INTO t VALUES (3)");
    db.exec("INSERT INTO nowhere VALUES (4)");
    tx.commit();
  } catch (const StorageError&) {
  }
  EXPECT_EQ(db.query_int("SELECT count(*) FROM t"), 1);
  EXPECT_NE(sqlite3_get_autocommit(db.handle()), 0);
}

TEST(Statement, MovedStatementsKeepWorkingAndResetClearsBindings) {
  TempDir dir;
  Database db = Database::open(dir / "a.db", OpenMode::read_write_create);
  db.exec("CREATE TABLE t (x)");
  Statement a(db, "INSERT INTO t VALUES (?1)");
  Statement b = std::move(a);
  b.bind_int(1, 5).run();
  b.run();  // bindings were cleared: NULL
  EXPECT_EQ(db.query_int("SELECT count(*) FROM t WHERE x = 5"), 1);
  EXPECT_EQ(db.query_int("SELECT count(*) FROM t WHERE x IS NULL"), 1);
  Database moved = std::move(db);
  EXPECT_EQ(moved.query_int("SELECT count(*) FROM t"), 2);
}

}  // namespace
}  // namespace plans::storage
