#include "storage/schema.hpp"

#include <gtest/gtest.h>

#include "storage/reader.hpp"
#include "storage/row_io.hpp"
#include "tests/storage/fixtures.hpp"

namespace plans::storage {
namespace {

using test::TempDir;

std::string schema_text(Database& db) {
  Statement s(db, "SELECT type || ' ' || name || ': ' || ifnull(sql, '') FROM sqlite_master ORDER BY name");
  std::string out;
  while (s.step()) out += s.column_text(0) + "\n";
  return out;
}

// A version-1 file as the first release wrote it: its schema, and rows in its columns only.
void make_version1(const std::filesystem::path& path, const SnapshotRow& snap, const TrackRow& track) {
  Database db = Database::open(path, OpenMode::read_write_create);
  db.use_wal();
  migrate(db, 1);
  ASSERT_EQ(schema_version(db), 1);
  Statement t(db, "INSERT INTO track (" + std::string(kTrackColumns) +
                      ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14)");
  t.bind_int(1, to_us(track.time)).bind_real(2, track.lat_deg).bind_real(3, track.lon_deg);
  t.bind_real(4, track.height_m).bind_real(5, track.heading_deg).bind_real(6, track.speed_mps);
  t.bind_real(7, track.vn_mps).bind_real(8, track.ve_mps).bind_real(9, track.sigma_north_m);
  t.bind_real(10, track.sigma_east_m).bind_real(11, track.sigma_height_m).bind_real(12, track.sigma_heading_deg);
  t.bind_text(13, track.gyro_mode).bind_text(14, track.status).run();
  const auto& st = snap.state;
  std::vector<double> p;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) p.push_back(st.P(i, j));
  }
  Statement s(db, "INSERT INTO snapshots (" + std::string(kSnapshotColumns.substr(4)) +
                      ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14)");
  s.bind_int(1, to_us(snap.time)).bind_text(2, snap.vehicle_id).bind_text(3, snap.config_fingerprint);
  s.bind_real(4, st.time_s).bind_real(5, st.position.lat_rad).bind_real(6, st.position.lon_rad);
  s.bind_real(7, st.position.height_m).bind_real(8, st.heading_adjustment_rad).bind_real(9, st.metres_per_pulse);
  s.bind_text(10, gyro_mode_name(st.mode)).bind_real(11, st.height_msl_m).bind_int(12, st.heading_initialised);
  s.bind_blob(13, encode_doubles(std::span<const double>(st.x.data(), 8))).bind_blob(14, encode_doubles(p)).run();
  db.exec("INSERT INTO events (time_us, kind, detail) VALUES (5, 'restart', 'first release')");
  db.exec("INSERT INTO meta (key, value) VALUES ('vehicle_id', 'BV206-7')");
}

TEST(Migrations, OneStepPerVersionInOrder) {
  const auto steps = migrations();
  ASSERT_EQ(static_cast<int>(steps.size()), kSchemaVersion);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    EXPECT_EQ(steps[i].to_version, static_cast<int>(i) + 1);
    EXPECT_FALSE(steps[i].sql.empty());
    EXPECT_FALSE(steps[i].description.empty());
  }
  // Version 1 had no fixes or calibrations; version 2 adds them.
  EXPECT_EQ(steps[0].sql.find("CREATE TABLE fixes"), std::string_view::npos);
  EXPECT_NE(steps[1].sql.find("CREATE TABLE fixes"), std::string_view::npos);
  EXPECT_NE(steps[1].sql.find("CREATE TABLE calibration"), std::string_view::npos);
}

TEST(Schema, FreshFileHasTheCurrentVersionWalAndIncrementalVacuum) {
  TempDir dir;
  OpenResult r = open_or_create(dir / "plans.db", {.vehicle_id = "BV206-7", .config_fingerprint = "abc"});
  EXPECT_TRUE(r.created);
  EXPECT_EQ(r.found_version, 0);
  EXPECT_EQ(schema_version(r.db), kSchemaVersion);
  EXPECT_EQ(r.db.query_text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(r.db.query_int("PRAGMA synchronous"), 1);
  EXPECT_EQ(r.db.query_int("PRAGMA auto_vacuum"), 2);  // INCREMENTAL
  for (const char* table : {"meta", "track", "snapshots", "events", "fixes", "calibration", "snapshot_calibration"}) {
    EXPECT_EQ(r.db.query_int("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = '" +
                             std::string(table) + "'"),
              1)
        << table;
  }
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM sqlite_master WHERE name = 'track_time'"), 1);
  EXPECT_EQ(read_meta(r.db, "vehicle_id"), "BV206-7");
  EXPECT_EQ(read_meta(r.db, "config_fingerprint"), "abc");
  EXPECT_TRUE(read_meta(r.db, "created_utc"));
}

TEST(Schema, Version1MigratesToCurrentAndKeepsItsRows) {
  TempDir dir;
  const auto path = dir / "plans.db";
  const SnapshotRow snap = [] {
    SnapshotRow s = test::snapshot_row(test::utc_s(100), 0.5);
    s.calibration.clear();  // version 1 did not store the calibrations in use
    return s;
  }();
  const TrackRow track = test::track_row(7, test::utc_s(101));
  make_version1(path, snap, track);

  {
    OpenResult r = open_or_create(path);
    EXPECT_FALSE(r.created);
    EXPECT_EQ(r.found_version, 1);
    EXPECT_EQ(schema_version(r.db), kSchemaVersion);
    EXPECT_NE(r.notice.find("migrated from schema version 1 to " + std::to_string(kSchemaVersion)), std::string::npos) << r.notice;
    EXPECT_EQ(read_meta(r.db, "vehicle_id"), "BV206-7");
    EXPECT_EQ(r.db.query_text("PRAGMA integrity_check"), "ok");
    // Version 1 files were made without auto_vacuum, and cannot change it without a VACUUM.
    EXPECT_EQ(r.db.query_int("PRAGMA auto_vacuum"), 0);
  }
  Reader reader(path);
  const auto page = reader.query_track(std::nullopt, std::nullopt, 10);
  ASSERT_EQ(page.rows.size(), 1u);
  EXPECT_EQ(page.rows[0], track);
  const auto latest = reader.latest_snapshot();
  ASSERT_TRUE(latest);
  EXPECT_EQ(*latest, snap);
  const auto events = reader.query_events(std::nullopt, std::nullopt, 10);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].detail, "first release");
  EXPECT_TRUE(reader.query_fixes(std::nullopt, std::nullopt, 10).empty());

  // Migrated and fresh files have the same schema.
  TempDir other;
  OpenResult fresh = open_or_create(other / "plans.db");
  Database migrated = Database::open(path, OpenMode::read_only);
  EXPECT_EQ(schema_text(migrated), schema_text(fresh.db));
}

TEST(Schema, MigrationOfAnUpToDateFileDoesNothingAndUnknownTargetsAreRefused) {
  TempDir dir;
  OpenResult r = open_or_create(dir / "plans.db");
  const std::string before = schema_text(r.db);
  migrate(r.db);
  EXPECT_EQ(schema_text(r.db), before);
  EXPECT_THROW(migrate(r.db, kSchemaVersion + 1), StorageError);
}

}  // namespace
}  // namespace plans::storage
