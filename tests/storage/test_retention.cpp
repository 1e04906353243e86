#include "storage/retention.hpp"

#include <gtest/gtest.h>

#include <numeric>

#include "storage/row_io.hpp"
#include "storage/schema.hpp"
#include "tests/storage/fixtures.hpp"

namespace plans::storage {
namespace {

using namespace std::chrono_literals;
using test::TempDir;
using test::utc_s;

void fill(Database& db, int n, double start_s, double step_s = 1.0) {
  RowInserter in(db);
  Transaction tx(db);
  for (int i = 0; i < n; ++i) in.insert(test::track_row(i, utc_s(start_s + i * step_s)));
  tx.commit();
}

TEST(Retention, ByAgeDeletesOldRowsOfEveryTableButKeepsTheNewestSnapshot) {
  TempDir dir;
  OpenResult r = open_or_create(dir / "plans.db");
  fill(r.db, 101, 0);  // t = 0 … 100 s
  RowInserter in(r.db);
  for (int i = 0; i < 3; ++i) in.insert(test::snapshot_row(utc_s(10.0 * i), i));  // all older than the cutoff
  in.insert(FixRow{utc_s(5), FixSource::gnss, 1, 2, 3, 4, 5, 6, true, ""});
  in.insert(FixRow{utc_s(95), FixSource::gnss, 1, 2, 3, 4, 5, 6, true, ""});
  in.insert(EventRow{utc_s(1), EventKind::restart, "old"});
  in.insert(CalibrationRow{CalibrationKind::gyro_misalignment, {0.001}, utc_s(-1e6), "survey"});

  const RetentionPolicy policy{.max_age = std::chrono::microseconds(40s)};
  PruneStep step;
  int steps = 0;
  do {
    step = prune_step(r.db, policy, utc_s(100));  // cutoff t = 60 s
    ++steps;
  } while (step.more && steps < 10);
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM track"), 41);
  EXPECT_EQ(r.db.query_int("SELECT min(time_us) FROM track"), to_us(utc_s(60)));
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM fixes"), 1);
  // The old event went; what is left are retention's own events, one per table deleted from.
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM events WHERE kind <> 'retention'"), 0);
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM events WHERE kind = 'retention'"), 4);
  // The newest snapshot stays however old (a restart must still find it to say it is too old),
  // and takes its calibrations with it; calibrations themselves are never pruned.
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM snapshots"), 1);
  EXPECT_EQ(r.db.query_int("SELECT time_us FROM snapshots"), to_us(utc_s(20)));
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM snapshot_calibration"), 2);
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM calibration"), 1);
  EXPECT_EQ(r.db.query_text("PRAGMA integrity_check"), "ok");
}

TEST(Retention, EveryDeletionIsAnEventNamingTheTableTheRowsAndTheTimeRange) {
  TempDir dir;
  OpenResult r = open_or_create(dir / "plans.db");
  fill(r.db, 101, 0);
  const RetentionPolicy policy{.max_age = std::chrono::microseconds(40s)};
  const PruneStep step = prune_step(r.db, policy, utc_s(100));
  ASSERT_EQ(step.deletions.size(), 1u);
  EXPECT_EQ(step.deletions[0],
            "retention: deleted 60 track rows from " + iso8601(utc_s(0)) + " to " + iso8601(utc_s(59)) +
                ": older than 0.000462963 d before now (" + iso8601(utc_s(100)) + "; [storage] retention_days)");
  EXPECT_EQ(r.db.query_text("SELECT detail FROM events WHERE kind = 'retention'"), step.deletions[0]);
  EXPECT_EQ(r.db.query_int("SELECT time_us FROM events WHERE kind = 'retention'"), to_us(utc_s(100)));
}

TEST(Retention, AgeCountsFromTheNewestTrackRowSoAnOldSessionIsKeptWhateverTheClockSays) {
  // A session replayed from months ago, then a daemon with no track of its own: now is far later.
  TempDir dir;
  OpenResult r = open_or_create(dir / "plans.db");
  fill(r.db, 3600, 0);
  RowInserter in(r.db);
  in.insert(FixRow{utc_s(5), FixSource::gnss, 1, 2, 3, 4, 5, 6, true, ""});
  in.insert(EventRow{utc_s(1), EventKind::cold_start, "replayed"});
  const RetentionPolicy policy{.max_age = std::chrono::microseconds(30 * 86400s)};
  const PruneStep step = prune_step(r.db, policy, utc_s(169 * 86400.0));
  EXPECT_EQ(step.deleted_rows, 0);
  EXPECT_TRUE(step.deletions.empty());
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM track"), 3600);
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM fixes"), 1);
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM events"), 1);
  // Newer data 31 days later makes the session old: then it goes, with its event.
  in.insert(test::track_row(0, utc_s(31 * 86400.0)));
  while (prune_step(r.db, policy, utc_s(169 * 86400.0)).more) {
  }
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM track"), 1);
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM fixes"), 0);
  EXPECT_GE(r.db.query_int("SELECT count(*) FROM events WHERE kind = 'retention'"), 3);
}

TEST(Retention, AnEmptyTrackMeansNothingIsOld) {
  TempDir dir;
  OpenResult r = open_or_create(dir / "plans.db");
  RowInserter in(r.db);
  in.insert(EventRow{utc_s(1), EventKind::restart, "long ago"});
  const RetentionPolicy policy{.max_age = std::chrono::microseconds(1s)};
  EXPECT_EQ(prune_step(r.db, policy, utc_s(1e6)).deleted_rows, 0);
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM events"), 1);
}

TEST(Retention, ALargePruneIsManySmallSteps) {
  TempDir dir;
  OpenResult r = open_or_create(dir / "plans.db");
  fill(r.db, 25000, 0);
  const RetentionPolicy policy{.max_age = std::chrono::microseconds(1000s), .batch_rows = 1000};
  std::vector<std::int64_t> deleted;
  for (;;) {
    // Age counts from the newest row, t = 24999: keeps t ≥ 23999, 1001 rows.
    const PruneStep step = prune_step(r.db, policy, utc_s(25000));
    deleted.push_back(step.deleted_rows);
    EXPECT_LE(step.deleted_rows, 1000);
    if (!step.more) break;
    ASSERT_LT(deleted.size(), 100u);
  }
  // 23 999 rows in steps of at most 1 000: 23 full steps and one of 999.
  EXPECT_EQ(deleted.size(), 24u);
  EXPECT_EQ(std::accumulate(deleted.begin(), deleted.end(), std::int64_t{0}), 23999);
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM track"), 1001);
}

TEST(Retention, BySizeDeletesTheOldestTrackRowsUntilUnderTheLimitAndTheFileShrinks) {
  TempDir dir;
  const auto path = dir / "plans.db";
  OpenResult r = open_or_create(path);
  fill(r.db, 20000, 0);
  r.db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  const std::uint64_t before = used_bytes(r.db);
  const auto file_before = std::filesystem::file_size(path);
  const std::uint64_t limit = before / 2;
  const RetentionPolicy policy{.max_bytes = limit, .batch_rows = 1000, .vacuum_pages = 200};
  int steps = 0;
  while (prune_step(r.db, policy, utc_s(0)).more) ASSERT_LT(++steps, 100);
  EXPECT_LE(used_bytes(r.db), limit);
  const std::int64_t left = r.db.query_int("SELECT count(*) FROM track");
  EXPECT_GT(left, 8000);  // about half the rows, the newest
  EXPECT_LT(left, 11000);
  EXPECT_EQ(r.db.query_int("SELECT max(time_us)"
                           " FROM track"),
            to_us(utc_s(19999)));
  EXPECT_EQ(r.db.query_int("SELECT min(time_us) FROM track"), to_us(utc_s(20000 - left)));
  r.db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  // auto_vacuum = INCREMENTAL: the freed pages went back to the filesystem, no VACUUM needed.
  EXPECT_LT(std::filesystem::file_size(path), file_before * 6 / 10);
  EXPECT_EQ(r.db.query_int("PRAGMA freelist_count"), 0);
}

TEST(Retention, BySizeTheSmoothersRecordGoesBeforeTheTrack) {
  TempDir dir;
  OpenResult r = open_or_create(dir / "plans.db");
  fill(r.db, 2000, 0);
  {
    RowInserter in(r.db);
    Transaction tx(r.db);
    for (int i = 0; i < 2000; ++i) in.insert(test::smoother_step_row(utc_s(i), i, i % 3 == 0, 1e-3 * i));
    tx.commit();
  }
  const std::uint64_t limit = used_bytes(r.db) * 7 / 10;
  const RetentionPolicy policy{.max_bytes = limit, .batch_rows = 500, .vacuum_pages = 200};
  int steps = 0;
  while (prune_step(r.db, policy, utc_s(0)).more) ASSERT_LT(++steps, 100);
  EXPECT_LE(used_bytes(r.db), limit);
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM track"), 2000);
  const std::int64_t left = r.db.query_int("SELECT count(*) FROM smoother_steps");
  EXPECT_LT(left, 2000);
  EXPECT_EQ(r.db.query_int("SELECT min(time_us) FROM smoother_steps"), to_us(utc_s(2000 - left)));
}

TEST(Retention, NothingToDoIsOneCheapStep) {
  TempDir dir;
  OpenResult r = open_or_create(dir / "plans.db");
  fill(r.db, 10, 0);
  const RetentionPolicy policy{.max_age = std::chrono::microseconds(3600s), .max_bytes = 1ull << 30};
  const PruneStep step = prune_step(r.db, policy, utc_s(20));
  EXPECT_EQ(step.deleted_rows, 0);
  EXPECT_FALSE(step.more);
  EXPECT_EQ(r.db.query_int("SELECT count(*) FROM track"), 10);
}

}  // namespace
}  // namespace plans::storage
