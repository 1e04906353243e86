#include "storage/writer.hpp"

#include <gtest/gtest.h>

#include <mutex>

#include <thread>

#include "storage/reader.hpp"
#include "storage/row_io.hpp"
#include "tests/storage/fixtures.hpp"

namespace plans::storage {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using test::TempDir;
using test::utc_s;

WriterOptions options_for(const fs::path& db) {
  WriterOptions o;
  o.database = db;
  return o;
}

template <typename Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout = 10s) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return pred();
}

TEST(Writer, HundredThousandRowsPushedFastAreAllWrittenInOrderInFewTransactions) {
  TempDir dir;
  const auto path = dir / "plans.db";
  constexpr int kRows = 100000;
  {
    Writer writer(options_for(path));  // defaults: buffer 100 000, batch 10 000, sync 1 s
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < kRows; ++i) writer.push(test::track_row(i, utc_s(i)));
    const auto push_time = std::chrono::steady_clock::now() - start;
    ASSERT_TRUE(writer.flush(60s));
    const WriterStatus s = writer.status();
    EXPECT_TRUE(s.ok) << s.fault_detail;
    EXPECT_EQ(s.rows_written, static_cast<std::uint64_t>(kRows));
    EXPECT_EQ(s.dropped_rows, 0u);
    EXPECT_EQ(s.pending_rows, 0u);
    // Batches of at most 10 000 rows: at least 10 commits, and not many more.
    EXPECT_GE(s.transactions, 10u);
    EXPECT_LE(s.transactions, 25u);
    ASSERT_TRUE(s.last_commit);
    EXPECT_NE(s.notice.find("created"), std::string::npos) << s.notice;
    std::cout << "pushed " << kRows << " rows in "
              << std::chrono::duration<double, std::milli>(push_time).count() << " ms, " << s.transactions
              << " transactions\n";
  }
  Database db = Database::open(path, OpenMode::read_only);
  Statement rows(db, "SELECT " + std::string(kTrackColumns) + " FROM track ORDER BY id");
  int i = 0;
  while (rows.step()) {
    ASSERT_EQ(read_track(rows), test::track_row(i, utc_s(i))) << "row " << i;
    ++i;
  }
  EXPECT_EQ(i, kRows);
}

TEST(Writer, RowsPushedOneAtATimeAreBatchedBySyncInterval) {
  TempDir dir;
  WriterOptions o = options_for(dir / "plans.db");
  o.sync_interval = 250ms;
  Writer writer(o);
  ASSERT_TRUE(eventually([&] { return writer.status().notice.find("created") != std::string::npos; }));
  const auto before = writer.status().transactions;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 100; ++i) {  // 100 Hz for a second
    writer.push(test::track_row(i, utc_s(i)));
    std::this_thread::sleep_for(10ms);
  }
  // Committed without a flush, within the sync interval.
  ASSERT_TRUE(eventually([&] { return writer.status().rows_written == 100; }, 2s));
  const auto elapsed = std::chrono::steady_clock::now() - start;
  const auto commits = writer.status().transactions - before;
  EXPECT_GE(commits, 3u);
  // One commit per sync interval (plus the partial ones at both ends), not one per row.
  EXPECT_LE(commits, static_cast<std::uint64_t>(elapsed / 250ms) + 2) << commits << " commits";
}

TEST(Writer, OnlyTheNewestPendingSnapshotIsWrittenAndItIsCheckpointedAtOnce) {
  TempDir dir;
  const auto path = dir / "plans.db";
  WriterOptions o = options_for(path);
  o.sync_interval = 1h;  // nothing is committed until the flush
  o.checkpoint_interval = 1h;
  Writer writer(o);
  ASSERT_TRUE(eventually([&] { return !writer.status().notice.empty(); }));
  for (int i = 0; i < 3; ++i) writer.push(test::snapshot_row(utc_s(60.0 * i), i));
  for (int i = 0; i < 10; ++i) writer.push(test::track_row(i, utc_s(i)));
  EXPECT_EQ(writer.status().pending_rows, 11u);  // 10 track rows and the one snapshot kept
  ASSERT_TRUE(writer.flush());
  Reader reader(path);
  const auto snap = reader.latest_snapshot();
  ASSERT_TRUE(snap);
  EXPECT_EQ(*snap, test::snapshot_row(utc_s(120), 2));
  EXPECT_EQ(Database::open(path, OpenMode::read_only).query_int("SELECT count(*) FROM snapshots"), 1);
  // A commit with a snapshot is checkpointed: the main file alone (as after a power loss that took
  // the page cache with it) already holds the snapshot.
  const auto copy = dir / "main-file-only.db";
  fs::copy_file(path, copy);
  EXPECT_EQ(Database::open(copy, OpenMode::read_only).query_int("SELECT count(*) FROM snapshots"), 1);
}

TEST(Writer, WithoutASnapshotTheRowsWaitInTheWalUntilTheCheckpointInterval) {
  TempDir dir;
  const auto path = dir / "plans.db";
  { open_or_create(path); }  // closed: the schema is checkpointed into the main file
  WriterOptions o = options_for(path);
  o.checkpoint_interval = 1h;
  Writer writer(o);
  for (int i = 0; i < 10; ++i) writer.push(test::track_row(i, utc_s(i)));
  ASSERT_TRUE(writer.flush());
  EXPECT_EQ(Reader(path).track_count(), 10);
  const auto copy = dir / "main-file-only.db";
  fs::copy_file(path, copy);
  EXPECT_EQ(Database::open(copy, OpenMode::read_only).query_int("SELECT count(*) FROM track"), 0);
}

TEST(Writer, EveryRowTypeComesBackAsPushed) {
  TempDir dir;
  const auto path = dir / "plans.db";
  const TrackRow track = test::track_row(3, utc_s(3));
  const SnapshotRow snapshot = test::snapshot_row(utc_s(4), 0.125);
  const FixRow fix{utc_s(5), FixSource::transit, 78.5, 16.25, 55, -30.5, 12.25, 1.75, false, "gate: 1.75 > 1"};
  const EventRow event{utc_s(6), EventKind::dg_reset, "x5 = 0.31 deg folded"};
  const CalibrationRow calibration{CalibrationKind::gyro_misalignment, {-0.0021}, utc_s(-7), "survey drive"};
  const SmootherStepRow step = test::smoother_step_row(utc_s(8), 1, true, 0.25);
  {
    Writer writer(options_for(path));
    writer.push(track);
    writer.push(snapshot);
    writer.push(fix);
    writer.push(event);
    writer.push(calibration);
    writer.push(step);
    ASSERT_TRUE(writer.flush());
    EXPECT_EQ(writer.status().rows_written, 6u);
  }
  Reader reader(path);
  EXPECT_EQ(reader.query_track(std::nullopt, std::nullopt, 10).rows, std::vector<TrackRow>{track});
  EXPECT_EQ(reader.latest_snapshot(), snapshot);
  EXPECT_EQ(reader.query_fixes(std::nullopt, std::nullopt, 10), std::vector<FixRow>{fix});
  EXPECT_EQ(reader.query_events(std::nullopt, std::nullopt, 10), std::vector<EventRow>{event});
  EXPECT_EQ(reader.latest_calibration(CalibrationKind::gyro_misalignment), calibration);
  EXPECT_EQ(reader.query_smoother_steps(std::nullopt, std::nullopt), std::vector<SmootherStepRow>{step});
}

TEST(Writer, TheDestructorFlushes) {
  TempDir dir;
  const auto path = dir / "plans.db";
  {
    WriterOptions o = options_for(path);
    o.sync_interval = 1h;
    Writer writer(o);
    for (int i = 0; i < 1234; ++i) writer.push(test::track_row(i, utc_s(i)));
    writer.push(EventRow{utc_s(5), EventKind::restart, "shutdown"});
    writer.push(FixRow{utc_s(6), FixSource::transit, 78, 15, 50, 1, 2, 0.5, true, ""});
    writer.push(CalibrationRow{CalibrationKind::odometer_scale, {0.84}, utc_s(7), "survey drive"});
  }
  Reader reader(path);
  EXPECT_EQ(reader.track_count(), 1234);
  EXPECT_EQ(reader.query_events(std::nullopt, std::nullopt, 10).size(), 1u);
  EXPECT_EQ(reader.query_fixes(std::nullopt, std::nullopt, 10).size(), 1u);
  EXPECT_TRUE(reader.latest_calibration(CalibrationKind::odometer_scale));
}

TEST(Writer, MalformedRowsAndOptionsAreRefusedAtOnce) {
  TempDir dir;
  WriterOptions bad = options_for(dir / "plans.db");
  bad.buffer_rows = 0;
  EXPECT_THROW(Writer{bad}, std::invalid_argument);
  bad = options_for("");
  EXPECT_THROW(Writer{bad}, std::invalid_argument);
  Writer writer(options_for(dir / "plans.db"));
  EXPECT_THROW(writer.push(CalibrationRow{CalibrationKind::magnetic, {1.0}, utc_s(0), "x"}), std::invalid_argument);
  SnapshotRow twice = test::snapshot_row(utc_s(0));
  twice.calibration.push_back(twice.calibration.front());
  EXPECT_THROW(writer.push(twice), std::invalid_argument);
  EXPECT_EQ(writer.status().pending_rows, 0u);
}

TEST(Writer, RetentionRunsBetweenCommits) {
  TempDir dir;
  const auto path = dir / "plans.db";
  WriterOptions o = options_for(path);
  o.sync_interval = 20ms;
  o.retention = RetentionPolicy{.max_age = std::chrono::microseconds(100s), .batch_rows = 500};
  o.retention_interval = 10ms;
  o.clock = [] { return utc_s(10000); };  // age counts from the newest row, t = 9999 s: keeps t ≥ 9899 s
  std::mutex lines_mutex;
  std::vector<std::string> lines;
  o.on_retention = [&](const std::string& line) {
    const std::lock_guard lock(lines_mutex);
    lines.push_back(line);
  };
  Writer writer(o);
  for (int i = 0; i < 5000; ++i) writer.push(test::track_row(i, utc_s(5000 + i)));
  ASSERT_TRUE(writer.flush(30s));
  ASSERT_TRUE(eventually([&] { return Reader(path).track_count() == 101; }));
  const WriterStatus s = writer.status();
  EXPECT_EQ(s.pruned_rows, 4899);
  EXPECT_TRUE(s.ok);
  EXPECT_EQ(Reader(path).query_track(std::nullopt, std::nullopt, 1).rows.front().time, utc_s(9899));
  // Every step's deletion was told to the log and stored as an event.
  // A step deletes what is old when it runs, at most a batch (500): it may run while rows are still
  // being written, so the steps' counts vary, but they add up to every row deleted.
  const auto told = [&] {
    const std::lock_guard lock(lines_mutex);
    long long deleted = 0;
    for (const auto& line : lines) {
      if (line.rfind("retention: deleted ", 0) != 0 || line.find(" track row") == std::string::npos) return -1LL;
      const auto rows = std::stoll(line.substr(19));
      if (rows <= 0 || rows > 500) return -1LL;
      deleted += rows;
    }
    return deleted;
  };
  EXPECT_TRUE(eventually([&] { return told() == 4899; })) << told();
  const std::lock_guard lock(lines_mutex);
  ASSERT_FALSE(lines.empty());
  const auto events = Reader(path).query_events(std::nullopt, std::nullopt, 100);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().kind, EventKind::retention);
  EXPECT_EQ(events.front().detail, lines.front());
}

}  // namespace
}  // namespace plans::storage
