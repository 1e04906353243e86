#include "storage/reader.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "storage/row_io.hpp"
#include "storage/schema.hpp"
#include "tests/storage/fixtures.hpp"

namespace plans::storage {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using test::utc_s;

void fill_track(const fs::path& path, int n, double start_s = 0) {
  OpenResult r = open_or_create(path);
  RowInserter in(r.db);
  Transaction tx(r.db);
  for (int i = 0; i < n; ++i) in.insert(test::track_row(i, utc_s(start_s + i)));
  tx.commit();
}

TEST(Reader, QueryTrackPagesThroughEveryRowOnceInOrder) {
  TempDir dir;
  const auto path = dir / "plans.db";
  fill_track(path, 250);
  Reader reader(path);
  std::vector<TrackRow> all;
  std::optional<UtcTime> since = utc_s(10);
  const auto until = utc_s(229);
  int pages = 0;
  for (;;) {
    const TrackPage page = reader.query_track(since, until, 64);
    ++pages;
    all.insert(all.end(), page.rows.begin(), page.rows.end());
    if (!page.next_since) break;
    ASSERT_EQ(page.rows.size(), 64u);
    EXPECT_GT(*page.next_since, page.rows.back().time);
    since = page.next_since;
  }
  EXPECT_EQ(pages, 4);  // 220 rows: 64 + 64 + 64 + 28
  ASSERT_EQ(all.size(), 220u);
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i], test::track_row(static_cast<int>(i) + 10, utc_s(10.0 + i)));
}

TEST(Reader, BoundsAreInclusiveOpenWhenAbsentAndTheLastPageHasNoCursor) {
  TempDir dir;
  const auto path = dir / "plans.db";
  fill_track(path, 10);
  Reader reader(path);
  EXPECT_EQ(reader.query_track(utc_s(3), utc_s(5), 100).rows.size(), 3u);
  EXPECT_EQ(reader.query_track(std::nullopt, utc_s(5), 100).rows.size(), 6u);
  EXPECT_EQ(reader.query_track(utc_s(5), std::nullopt, 100).rows.size(), 5u);
  const TrackPage exact = reader.query_track(std::nullopt, std::nullopt, 10);
  EXPECT_EQ(exact.rows.size(), 10u);
  EXPECT_FALSE(exact.next_since);  // exactly the limit, nothing after
  const TrackPage cut = reader.query_track(std::nullopt, std::nullopt, 9);
  ASSERT_TRUE(cut.next_since);
  EXPECT_EQ(*cut.next_since, utc_s(9));
  EXPECT_TRUE(reader.query_track(utc_s(100), std::nullopt, 5).rows.empty());
  EXPECT_THROW(reader.query_track(std::nullopt, std::nullopt, 0), std::invalid_argument);
  EXPECT_EQ(reader.track_count(), 10);
}

TEST(Reader, RowsOutOfTimeOrderComeBackInTimeOrder) {
  TempDir dir;
  const auto path = dir / "plans.db";
  {
    OpenResult r = open_or_create(path);
    RowInserter in(r.db);
    for (int i : {3, 1, 2, 0}) in.insert(test::track_row(i, utc_s(i)));
  }
  const auto rows = Reader(path).query_track(std::nullopt, std::nullopt, 10).rows;
  ASSERT_EQ(rows.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(rows[static_cast<std::size_t>(i)].time, utc_s(i));
}

TEST(Reader, LatestSnapshotAndCalibrationAndFixesAndEvents) {
  TempDir dir;
  const auto path = dir / "plans.db";
  {
    OpenResult r = open_or_create(path);
    RowInserter in(r.db);
    in.insert(test::snapshot_row(utc_s(60), 1));
    in.insert(test::snapshot_row(utc_s(180), 3));
    in.insert(test::snapshot_row(utc_s(120), 2));  // inserted last, but older
    in.insert(CalibrationRow{CalibrationKind::odometer_scale, {0.84}, utc_s(-100), "survey drive"});
    in.insert(CalibrationRow{CalibrationKind::odometer_scale, {0.85}, utc_s(-10), "survey drive"});
    in.insert(CalibrationRow{CalibrationKind::odometer_scale, {0.83}, utc_s(-50), "configured"});
    for (int i = 0; i < 5; ++i) {
      in.insert(FixRow{utc_s(i * 100), i % 2 ? FixSource::gnss : FixSource::transit, 78, 15, 50, static_cast<double>(i), -static_cast<double>(i), 0.1, i != 3,
                       i != 3 ? "" : "gate"});
      in.insert(EventRow{utc_s(i * 100 + 1), EventKind::sensor_fault, "baro " + std::to_string(i)});
    }
  }
  Reader reader(path);
  const auto snap = reader.latest_snapshot();
  ASSERT_TRUE(snap);
  EXPECT_EQ(*snap, test::snapshot_row(utc_s(180), 3));
  const auto cal = reader.latest_calibration(CalibrationKind::odometer_scale);
  ASSERT_TRUE(cal);
  EXPECT_EQ(cal->values, std::vector<double>{0.85});
  EXPECT_FALSE(reader.latest_calibration(CalibrationKind::magnetic));
  const auto fixes = reader.query_fixes(utc_s(100), utc_s(300), 10);
  ASSERT_EQ(fixes.size(), 3u);
  EXPECT_FALSE(fixes[2].accepted);
  EXPECT_EQ(fixes[2].reason, "gate");
  const auto events = reader.query_events(std::nullopt, std::nullopt, 2);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].detail, "baro 1");
}

TEST(Reader, SmootherStepsComeInStorageOrderWithinTheBoundsAndWithoutUtcOnlyUnbounded) {
  TempDir dir;
  const auto path = dir / "plans.db";
  {
    OpenResult r = open_or_create(path);
    RowInserter in(r.db);
    // Stored order is not time order after a replay: the replayed sequence 2 comes after 3.
    in.insert(test::smoother_step_row(std::nullopt, 0, false));
    in.insert(test::smoother_step_row(utc_s(10), 1, false));
    in.insert(test::smoother_step_row(utc_s(12), 2, true));
    in.insert(test::smoother_step_row(utc_s(13), 3, false));
    in.insert(test::smoother_step_row(utc_s(11.5), 2, true, 0.5));
  }
  Reader reader(path);
  auto all = reader.query_smoother_steps(std::nullopt, std::nullopt);
  ASSERT_EQ(all.size(), 5u);
  EXPECT_EQ(all[0].time, std::nullopt);
  EXPECT_EQ(all[4].step.sequence, 2);
  EXPECT_EQ(all[4].time, utc_s(11.5));
  const auto some = reader.query_smoother_steps(utc_s(11), utc_s(12));
  ASSERT_EQ(some.size(), 2u);
  EXPECT_EQ(some[0].time, utc_s(12));
  EXPECT_EQ(some[1].time, utc_s(11.5));
}

TEST(Reader, TheSmoothedTrackIsItsOwnTable) {
  TempDir dir;
  const auto path = dir / "plans.db";
  fill_track(path, 5);
  Reader reader(path);
  EXPECT_EQ(reader.query_track(std::nullopt, std::nullopt, 10).rows.size(), 5u);
  EXPECT_TRUE(reader.query_track(std::nullopt, std::nullopt, 10, true).rows.empty());
}

TEST(Reader, EmptyDatabaseHasNoSnapshot) {
  TempDir dir;
  { open_or_create(dir / "plans.db"); }
  EXPECT_FALSE(Reader(dir / "plans.db").latest_snapshot());
}

TEST(Reader, MissingFileOrOtherSchemaVersionIsRefused) {
  TempDir dir;
  EXPECT_THROW(Reader(dir / "none.db"), StorageError);
  EXPECT_FALSE(fs::exists(dir / "none.db"));  // a reader never creates
  {
    Database db = Database::open(dir / "v1.db", OpenMode::read_write_create);
    migrate(db, 1);
  }
  try {
    Reader r(dir / "v1.db");
    FAIL();
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 1, this program reads version " + std::to_string(kSchemaVersion)), std::string::npos)
        << e.what();
  }
}

TEST(Reader, FollowsTheFileWhenItIsReplacedAndReportsWhenItIsGone) {
  TempDir dir;
  const auto path = dir / "plans.db";
  fill_track(path, 5);
  Reader reader(path);
  EXPECT_EQ(reader.track_count(), 5);
  fill_track(dir / "other.db", 7);
  fs::rename(dir / "other.db", path);
  EXPECT_EQ(reader.track_count(), 7);
  fs::remove(path);
  EXPECT_THROW(reader.track_count(), StorageError);
  fill_track(path, 2);
  EXPECT_EQ(reader.track_count(), 2);
}

TEST(Reader, ConcurrentQueriesFromManyThreads) {
  TempDir dir;
  const auto path = dir / "plans.db";
  fill_track(path, 500);
  Reader reader(path);
  std::atomic<int> bad{0};
  {
    std::vector<std::jthread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&reader, &bad, t] {
        for (int k = 0; k < 50; ++k) {
          const auto page = reader.query_track(utc_s(t * 100 + k), std::nullopt, 20);
          if (page.rows.size() != 20 || page.rows.front().time != utc_s(t * 100 + k)) ++bad;
        }
      });
    }
  }
  EXPECT_EQ(bad.load(), 0);
}

}  // namespace
}  // namespace plans::storage
