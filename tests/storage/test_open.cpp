// open_or_create: what it refuses, and what it does instead when told to.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "storage/reader.hpp"
#include "storage/row_io.hpp"
#include "storage/schema.hpp"
#include "tests/storage/fixtures.hpp"

namespace plans::storage {
namespace {

namespace fs = std::filesystem;
using test::read_file;
using test::TempDir;

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename());
  std::sort(out.begin(), out.end());
  return out;
}

// A database from a newer PLANS: our tables, and a version we do not know.
void make_newer(const fs::path& path) {
  OpenResult r = open_or_create(path);
  RowInserter(r.db).insert(test::track_row(1, test::utc_s(1)));
  r.db.exec("PRAGMA user_version = " + std::to_string(kSchemaVersion + 1));
  r.db.exec("PRAGMA journal_mode = DELETE");  // a single file to hash
}

TEST(Open, NewerSchemaIsRefusedAndTheFileIsUnchanged) {
  TempDir dir;
  const auto path = dir / "plans.db";
  make_newer(path);
  const std::string before = read_file(path);
  const auto listing = files_in(dir.path());
  try {
    open_or_create(path);
    FAIL() << "accepted a newer schema";
  } catch (const UnusableDatabase& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("schema version " + std::to_string(kSchemaVersion + 1) + " is newer than this program's (" +
                        std::to_string(kSchemaVersion) + ")"), std::string::npos) << what;
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find("create_fresh_if_unusable"), std::string::npos) << what;
  }
  EXPECT_EQ(read_file(path), before);
  EXPECT_EQ(files_in(dir.path()), listing);
}

TEST(Open, GarbageIsRefusedAndTheFileIsUnchanged) {
  TempDir dir;
  const auto path = dir / "plans.db";
  std::string garbage(8192, '\0');
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<char>((i * 7919u) % 251u);
  test::write_file(path, garbage);
  try {
    open_or_create(path);
    FAIL() << "accepted garbage";
  } catch (const UnusableDatabase& e) {
    EXPECT_NE(std::string(e.what()).find("not an SQLite database"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(path), garbage);
  EXPECT_EQ(files_in(dir.path()), std::vector<fs::path>{"plans.db"});
}

TEST(Open, CorruptDatabaseFailsQuickCheckAndIsRefused) {
  TempDir dir;
  const auto path = dir / "plans.db";
  {
    OpenResult r = open_or_create(path);
    RowInserter in(r.db);
    Transaction tx(r.db);
    for (int i = 0; i < 3000; ++i) in.insert(test::track_row(i, test::utc_s(i)));
    tx.commit();
    r.db.exec("PRAGMA journal_mode = DELETE");
  }
  // Overwrite a page in the middle of the track table's b-tree with garbage.
  std::string bytes = read_file(path);
  ASSERT_GT(bytes.size(), 40000u);
  for (std::size_t i = 20 * 4096; i < 21 * 4096; ++i) bytes[i] = static_cast<char>(i * 31 % 256);
  test::write_file(path, bytes);
  try {
    open_or_create(path);
    FAIL() << "accepted a corrupt file";
  } catch (const UnusableDatabase& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(path), bytes);
}

TEST(Open, ADatabaseThatIsNotPlansIsRefused) {
  TempDir dir;
  const auto path = dir / "other.db";
  {
    Database db = Database::open(path, OpenMode::read_write_create);
    db.exec("CREATE TABLE recipes (name TEXT)");
  }
  const std::string before = read_file(path);
  try {
    open_or_create(path);
    FAIL();
  } catch (const UnusableDatabase& e) {
    EXPECT_NE(std::string(e.what()).find("not a PLANS database"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(path), before);
}

TEST(Open, CreateFreshIfUnusableMovesTheBadFileAsideAndStartsANewOne) {
  TempDir dir;
  const auto path = dir / "plans.db";
  make_newer(path);
  const std::string before = read_file(path);
  OpenResult r = open_or_create(path, {.create_fresh_if_unusable = true});
  EXPECT_TRUE(r.created);
  ASSERT_TRUE(r.moved_aside);
  EXPECT_EQ(r.moved_aside->parent_path(), dir.path());
  EXPECT_EQ(r.moved_aside->filename().string().rfind("plans.db.unusable-", 0), 0u) << *r.moved_aside;
  EXPECT_EQ(read_file(*r.moved_aside), before);  // kept as it was, for the operator
  EXPECT_NE(r.notice.find("moved it to " + r.moved_aside->string()), std::string::npos) << r.notice;
  EXPECT_NE(r.notice.find("newer"), std::string::npos) << r.notice;
  // The new file works.
  EXPECT_EQ(schema_version(r.db), kSchemaVersion);
  RowInserter(r.db).insert(test::track_row(2, test::utc_s(2)));
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM track"), 1);
  // A second unusable file the same second does not overwrite the first one moved aside.
  {
    OpenResult again = open_or_create(path);
    again.db.exec("PRAGMA user_version = 99");
  }
  OpenResult third = open_or_create(path, {.create_fresh_if_unusable = true});
  ASSERT_TRUE(third.moved_aside);
  EXPECT_NE(*third.moved_aside, *r.moved_aside);
  EXPECT_EQ(read_file(*r.moved_aside), before);
}

TEST(Open, AnEmptyFileGetsTheSchema) {
  TempDir dir;
  const auto path = dir / "plans.db";
  test::write_file(path, "");
  OpenResult r = open_or_create(path);
  EXPECT_TRUE(r.created);
  EXPECT_EQ(schema_version(r.db), kSchemaVersion);
  EXPECT_EQ(r.db.query_int("PRAGMA auto_vacuum"), 2);
}

TEST(Open, TheWalOfARemovedDatabaseIsNotReplayedIntoTheNewOne) {
  TempDir dir;
  const auto path = dir / "plans.db";
  // Keep a connection open so the -wal holds the rows, then take the -wal away from under it.
  OpenResult old = open_or_create(path);
  old.db.exec("PRAGMA wal_autocheckpoint = 0");
  RowInserter in(old.db);
  for (int i = 0; i < 50; ++i) in.insert(test::track_row(i, test::utc_s(i)));
  ASSERT_TRUE(fs::exists(dir / "plans.db-wal"));
  fs::copy_file(dir / "plans.db-wal", dir / "saved-wal");
  fs::copy_file(dir / "plans.db-shm", dir / "saved-shm");
  { OpenResult drop = std::move(old); }
  fs::remove(path);
  fs::rename(dir / "saved-wal", dir / "plans.db-wal");
  fs::rename(dir / "saved-shm", dir / "plans.db-shm");

  OpenResult fresh = open_or_create(path);
  EXPECT_TRUE(fresh.created);
  EXPECT_EQ(fresh.db.query_int("SELECT count(*) FROM track"), 0);
  EXPECT_EQ(fresh.db.query_text("PRAGMA integrity_check"), "ok");
  EXPECT_NE(fresh.notice.find("orphaned"), std::string::npos) << fresh.notice;
  bool moved = false;
  for (const auto& f : files_in(dir.path())) moved |= f.string().find(".orphaned-") != std::string::npos;
  EXPECT_TRUE(moved);
}

TEST(Open, AMissingDirectoryIsAStorageErrorNotUnusable) {
  TempDir dir;
  try {
    open_or_create(dir / "missing" / "plans.db", {.create_fresh_if_unusable = true});
    FAIL();
  } catch (const UnusableDatabase&) {
    FAIL() << "a missing directory is not the file's fault";
  } catch (const StorageError& e) {
    EXPECT_EQ(e.primary_code(), SQLITE_CANTOPEN);
  }
  EXPECT_FALSE(fs::exists(dir / "missing"));
}

TEST(Open, RecordsTheVehicleAndConfiguration) {
  TempDir dir;
  const auto path = dir / "plans.db";
  { open_or_create(path, {.vehicle_id = "A", .config_fingerprint = "1"}); }
  OpenResult r = open_or_create(path, {.config_fingerprint = "2"});
  EXPECT_EQ(read_meta(r.db, "vehicle_id"), "A");
  EXPECT_EQ(read_meta(r.db, "config_fingerprint"), "2");
}

}  // namespace
}  // namespace plans::storage
