// Crash safety: a child process writes track rows and snapshots at a high rate through the Writer
// and is SIGKILLed at random moments, 20 times (seeded). After each kill the file must pass
// PRAGMA integrity_check, hold every row of that run up to within the sync interval of the kill with
// no gap, keep every earlier run's rows, and offer the last snapshot to resume from; the next child
// (a fresh Writer) continues on the same file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <random>
#include <thread>

#include "storage/reader.hpp"
#include "storage/resume.hpp"
#include "storage/writer.hpp"
#include "tests/storage/fixtures.hpp"

namespace plans::storage {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr auto kSync = 100ms;
constexpr auto kSnapshotEvery = 200ms;
// Scheduling slack on a loaded machine under the sanitizers: the time a commit itself takes and the
// child being descheduled. The bound asserted is sync interval + this.
constexpr auto kMargin = 400ms;

UtcTime utc_now() { return std::chrono::floor<std::chrono::microseconds>(std::chrono::system_clock::now()); }

std::string run_tag(int run) { return "run" + std::to_string(run); }

// The child: rows as fast as it can (a row every ~200 µs), a snapshot every kSnapshotEvery. Tells
// the parent once its first rows are committed; runs until killed.
[[noreturn]] void child(const fs::path& path, int run, int ready_fd) {
  WriterOptions o;
  o.database = path;
  o.sync_interval = kSync;
  Writer writer(o);
  auto next_snapshot = std::chrono::steady_clock::now();
  bool told = false;
  const auto give_up = std::chrono::steady_clock::now() + 60s;
  for (int i = 0; std::chrono::steady_clock::now() < give_up; ++i) {
    TrackRow row = test::track_row(i, utc_now());
    row.lat_deg = i;  // the sequence number: a gap shows as a missing number
    row.status = run_tag(run);
    writer.push(std::move(row));
    if (std::chrono::steady_clock::now() >= next_snapshot) {
      SnapshotRow s = test::snapshot_row(utc_now(), run);
      s.state.time_s = i;
      s.config_fingerprint = run_tag(run);
      writer.push(std::move(s));
      next_snapshot += kSnapshotEvery;
    }
    if (!told && i == 500) {
      writer.flush(10s);
      const char c = 'r';
      told = ::write(ready_fd, &c, 1) == 1;
    }
    std::this_thread::sleep_for(200us);
  }
  ::_exit(3);
}

TEST(CrashSafety, SigkillAtRandomMomentsTwentyTimes) {
  test::TempDir dir;
  const auto path = dir / "plans.db";
  std::mt19937 rng(20260101);
  std::uniform_int_distribution<int> delay_ms(100, 900);
  std::vector<std::int64_t> rows_of_run;
  std::chrono::microseconds worst_loss{0};

  for (int run = 0; run < 20; ++run) {
    int ready[2];
    ASSERT_EQ(::pipe(ready), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(ready[0]);
      child(path, run, ready[1]);
    }
    ::close(ready[1]);
    char c = 0;
    const bool started = ::read(ready[0], &c, 1) == 1;
    ::close(ready[0]);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    const UtcTime killed_at = utc_now();
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(started) << "run " << run << ": the child never committed its first rows";
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "run " << run << " status " << status;

    Database db = Database::open(path, OpenMode::read_write);  // recovers the WAL as the daemon would
    ASSERT_EQ(db.query_text("PRAGMA integrity_check"), "ok") << "run " << run;
    Statement s(db, "SELECT lat_deg, time_us FROM track WHERE status = ?1 ORDER BY id");
    s.bind_text(1, run_tag(run));
    std::int64_t n = 0, last_us = 0, max_gap_us = 0;
    while (s.step()) {
      ASSERT_EQ(s.column_real(0), static_cast<double>(n)) << "run " << run << ": a row is missing";
      const std::int64_t t = s.column_int(1);
      if (n > 0) max_gap_us = std::max(max_gap_us, t - last_us);
      last_us = t;
      ++n;
    }
    ASSERT_GT(n, 500) << "run " << run;
    const auto lost = killed_at - from_us(last_us);
    worst_loss = std::max(worst_loss, std::chrono::duration_cast<std::chrono::microseconds>(lost));
    EXPECT_LE(lost, kSync + kMargin) << "run " << run << ": the last row is "
                                     << std::chrono::duration<double, std::milli>(lost).count()
                                     << " ms older than the kill";
    EXPECT_LE(std::chrono::microseconds(max_gap_us), kSync + kMargin) << "run " << run;
    // Earlier runs are untouched.
    for (int earlier = 0; earlier < run; ++earlier) {
      Statement count(db, "SELECT count(*) FROM track WHERE status = ?1");
      count.bind_text(1, run_tag(earlier));
      ASSERT_TRUE(count.step());
      EXPECT_EQ(count.column_int(0), rows_of_run[static_cast<std::size_t>(earlier)]) << "run " << earlier;
    }
    rows_of_run.push_back(n);

    // The restart resumes from this run's last snapshot.
    const auto snap = Reader(path).latest_snapshot();
    ASSERT_TRUE(snap) << "run " << run;
    EXPECT_EQ(snap->config_fingerprint, run_tag(run));
    EXPECT_LE(killed_at - snap->time, kSnapshotEvery + kSync + kMargin) << "run " << run;
    EXPECT_LE(snap->state.time_s, static_cast<double>(n));  // not newer than the rows committed with it
    const ResumeDecision d = decide(snap, utc_now(), std::chrono::microseconds(1h), "BV206-7", run_tag(run));
    EXPECT_TRUE(d.resume) << d.message;
  }

  std::cout << "20 kills: at most " << std::chrono::duration<double, std::milli>(worst_loss).count()
            << " ms of track lost (sync interval " << kSync.count() << " ms)\n";

  // And a writer in this process continues on the file.
  {
    WriterOptions o;
    o.database = path;
    Writer writer(o);
    writer.push(test::track_row(0, utc_now()));
    ASSERT_TRUE(writer.flush());
    EXPECT_TRUE(writer.status().ok);
  }
  std::int64_t total = 1;
  for (std::int64_t n : rows_of_run) total += n;
  EXPECT_EQ(Reader(path).track_count(), total);
}

}  // namespace
}  // namespace plans::storage
