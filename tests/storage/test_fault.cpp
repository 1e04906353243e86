// The writer when the disk will not take its rows: disk full, read-only, the file removed or
// replaced. Writing stops, status says why, pushing goes on, and the writer recovers by itself.
#include "storage/fault.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <set>
#include <thread>

#include "storage/reader.hpp"
#include "storage/row_io.hpp"
#include "storage/writer.hpp"
#include "tests/storage/fixtures.hpp"

namespace plans::storage {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using test::TempDir;
using test::utc_s;

template <typename Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout = 20s) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return pred();
}

WriterOptions quick(const fs::path& db) {
  WriterOptions o;
  o.database = db;
  o.sync_interval = 20ms;
  o.retry_initial = 20ms;
  o.retry_max = 100ms;
  return o;
}

// Which track rows (by their second) the file holds.
std::vector<int> seconds_in(const fs::path& db) {
  std::vector<int> out;
  Reader reader(db);
  for (const TrackRow& r : reader.query_track(std::nullopt, std::nullopt, 1000000).rows) {
    out.push_back(static_cast<int>(std::llround(std::chrono::duration<double>(r.time - utc_s(0)).count())));
  }
  return out;
}

std::vector<int> range(int from, int to) {
  std::vector<int> v;
  for (int i = from; i < to; ++i) v.push_back(i);
  return v;
}

TEST(Classify, TheFaultsTheHealthApiNames) {
  const fs::path p = "/var/lib/plans/plans.db";
  EXPECT_EQ(classify(StorageError("database or disk is full", SQLITE_FULL, 0, p, "COMMIT")).reason, "disk full");
  EXPECT_EQ(classify(StorageError("disk I/O error", SQLITE_IOERR_WRITE, ENOSPC, p, "")).kind, FaultKind::disk_full);
  const Fault ro = classify(StorageError("attempt to write a readonly database", SQLITE_READONLY, 0, p, "INSERT"));
  EXPECT_EQ(ro.kind, FaultKind::read_only);
  EXPECT_EQ(ro.reason, "read-only");
  EXPECT_NE(ro.detail.find("/var/lib/plans/plans.db"), std::string::npos);
  EXPECT_EQ(classify(StorageError("unable to open", SQLITE_CANTOPEN, EACCES, p, "open")).kind, FaultKind::read_only);
  EXPECT_EQ(classify(StorageError("moved", SQLITE_READONLY_DBMOVED, 0, p, "")).reason, "database file removed");
  EXPECT_EQ(classify(StorageError("database is locked", SQLITE_BUSY, 0, p, "BEGIN")).kind, FaultKind::locked);
  EXPECT_EQ(classify(UnusableDatabase(p, "corrupt")).kind, FaultKind::unusable);
  // A write past RLIMIT_FSIZE: SQLite says "disk I/O error", the errno says why.
  const Fault big = classify(StorageError("disk I/O error", SQLITE_IOERR_WRITE, EFBIG, p, "COMMIT"));
  EXPECT_EQ(big.kind, FaultKind::disk_full);
  EXPECT_EQ(big.reason, "disk full: file size limit reached");
  EXPECT_FALSE(needs_reopen(big.kind));
  const Fault io = classify(StorageError("disk I/O error", SQLITE_IOERR_FSYNC, EIO, p, ""));
  EXPECT_EQ(io.kind, FaultKind::other);
  EXPECT_EQ(io.reason, "disk I/O error");  // SQLite's text
  EXPECT_FALSE(needs_reopen(FaultKind::disk_full));
  EXPECT_TRUE(needs_reopen(FaultKind::read_only));
  EXPECT_TRUE(needs_reopen(FaultKind::file_removed));
}

TEST(DiskFull, WritingStopsStatusSaysSoPushingGoesOnAndRaisingTheLimitRecovers) {
  TempDir dir;
  const auto path = dir / "plans.db";
  std::uint64_t page_size = 0, pages = 0;
  {
    OpenResult r = open_or_create(path);
    page_size = static_cast<std::uint64_t>(r.db.query_int("PRAGMA page_size"));
    pages = static_cast<std::uint64_t>(r.db.query_int("PRAGMA page_count"));
  }
  WriterOptions o = quick(path);
  o.buffer_rows = 1000;
  o.batch_rows = 100;
  o.max_size_bytes = (pages + 12) * page_size;  // a size-limited file: room for a few hundred rows
  Writer writer(o);

  // Push until the file is full: rows are committed in batches of 100 until a batch does not fit.
  int pushed = 0;
  for (; pushed < 3000 && writer.status().ok; ++pushed) {
    writer.push(test::track_row(pushed, utc_s(pushed)));
    if (pushed % 100 == 99) std::this_thread::sleep_for(30ms);
  }
  ASSERT_TRUE(eventually([&] { return !writer.status().ok; }));
  WriterStatus s = writer.status();
  EXPECT_EQ(s.fault, "disk full");
  EXPECT_EQ(s.fault_kind, FaultKind::disk_full);
  EXPECT_NE(s.fault_detail.find(path.string()), std::string::npos) << s.fault_detail;
  ASSERT_TRUE(s.fault_since);
  const std::uint64_t written_before = s.rows_written;
  EXPECT_GT(written_before, 0u);
  EXPECT_LT(written_before, 3000u);

  // Pushing goes on and never waits for the disk: the buffer keeps the newest 1 000, counts the rest.
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 2000; ++i, ++pushed) writer.push(test::track_row(pushed, utc_s(pushed)));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
  // Fixes and events are dropped only after every track row: these survive the overflow.
  writer.push(FixRow{utc_s(1e5), FixSource::transit, 78, 15, 50, 1, 2, 0.5, true, ""});
  writer.push(EventRow{utc_s(1e5), EventKind::sensor_fault, "baro silent"});
  writer.push(test::snapshot_row(utc_s(1e5)));
  for (int i = 0; i < 100; ++i, ++pushed) writer.push(test::track_row(pushed, utc_s(pushed)));
  s = writer.status();
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.pending_rows, 1001u);  // the bound, plus the one snapshot
  EXPECT_EQ(s.rows_written + s.pending_rows - 1 - 2 + s.dropped_rows, static_cast<std::uint64_t>(pushed));
  const std::uint64_t dropped = s.dropped_rows;
  EXPECT_GT(dropped, 0u);
  // Still full after a few retries.
  std::this_thread::sleep_for(300ms);
  EXPECT_FALSE(writer.status().ok);
  EXPECT_EQ(writer.status().rows_written, written_before);

  // The disk has room again: the writer notices by itself and writes what it buffered.
  writer.set_max_size_bytes(0);
  ASSERT_TRUE(eventually([&] { return writer.status().ok; }));
  ASSERT_TRUE(writer.flush(20s));
  s = writer.status();
  EXPECT_TRUE(s.ok);
  EXPECT_EQ(s.recoveries, 1u);
  EXPECT_EQ(s.last_fault, "disk full");
  EXPECT_EQ(s.dropped_rows, dropped);
  EXPECT_TRUE(s.fault.empty());

  // The file holds the rows written before the fault, then the newest rows, with the dropped
  // (oldest buffered) ones missing in between and nothing else lost.
  const int before = static_cast<int>(written_before);
  std::vector<int> expect = range(0, before);
  const std::vector<int> tail = range(before + static_cast<int>(dropped), pushed);
  expect.insert(expect.end(), tail.begin(), tail.end());
  EXPECT_EQ(seconds_in(path), expect);
  Reader reader(path);
  EXPECT_EQ(reader.query_fixes(std::nullopt, std::nullopt, 10).size(), 1u);
  EXPECT_TRUE(reader.latest_snapshot());
  // The outage is recorded in the events table once it can be written.
  const auto events = reader.query_events(std::nullopt, std::nullopt, 100);
  std::set<std::string> kinds;
  bool said_full = false;
  for (const EventRow& e : events) {
    kinds.insert(std::string(name(e.kind)));
    if (e.kind == EventKind::storage_recovery) {
      said_full = e.detail.find("'disk full'; " + std::to_string(dropped) + " rows dropped") != std::string::npos;
    }
  }
  EXPECT_TRUE(kinds.count("storage_fault") && kinds.count("storage_recovery") && kinds.count("sensor_fault"));
  EXPECT_TRUE(said_full);
  EXPECT_EQ(Database::open(path, OpenMode::read_only).query_text("PRAGMA integrity_check"), "ok");
}

// ---------------------------------------------------------------------------------------------------
// Read-only. File modes do not stop root, and the suite runs as root in CI. So the scenario runs in
// a child process that, when it is root, drops to the unprivileged user nobody (the daemon itself
// runs as an unprivileged system user): the kernel then refuses the writes for real, SQLite opens
// the file read-only, and the writer sees exactly what it would see in the field.

struct Failures {
  std::string text;
  void check(bool ok, const std::string& what) {
    if (!ok) text += what + "\n";
  }
};

// Runs `scenario` in a child process, as nobody if drop_root and this process is root. Returns what
// failed.
template <typename Scenario>
std::string in_child(Scenario scenario, bool drop_root) {
  int fds[2];
  if (::pipe(fds) != 0) return "pipe failed";
  const pid_t pid = ::fork();
  if (pid < 0) return "fork failed";
  if (pid == 0) {
    ::close(fds[0]);
    Failures f;
    if (drop_root && ::geteuid() == 0 &&
        (::setresgid(65534, 65534, 65534) != 0 || ::setresuid(65534, 65534, 65534) != 0)) {
      f.text = "SKIP: cannot drop root privileges (setresuid: " + std::string(std::strerror(errno)) + ")";
    } else {
      if (::getuid() == 65534) ::setenv("TMPDIR", "/tmp", 1);  // the parent's TMPDIR may be root's
      try {
        scenario(f);
      } catch (const std::exception& e) {
        f.text += std::string("exception: ") + e.what() + "\n";
      }
    }
    const char* p = f.text.data();
    std::size_t left = f.text.size();
    while (left > 0) {
      const ssize_t n = ::write(fds[1], p, left);
      if (n <= 0) break;
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    ::_exit(f.text.empty() ? 0 : 1);
  }
  ::close(fds[1]);
  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status)) out += "child did not exit normally (status " + std::to_string(status) + ")";
  return out;
}

template <typename Scenario>
std::string in_unprivileged_child(Scenario scenario) {
  return in_child(scenario, true);
}

TEST(ReadOnly, AReadOnlyFileStopsWritingStatusSaysSoAndMakingItWritableRecovers) {
  const std::string failures = in_unprivileged_child([](Failures& f) {
    TempDir dir;  // made by the child, owned by whoever it now is
    const auto path = dir / "plans.db";
    { open_or_create(path); }
    ::chmod(path.c_str(), 0444);
    {
      Writer writer(quick(path));
      for (int i = 0; i < 50; ++i) writer.push(test::track_row(i, utc_s(i)));
      const bool faulted = eventually([&] { return writer.status().fault_kind == FaultKind::read_only; });
      f.check(faulted, "no read-only fault: '" + writer.status().fault + "' " + writer.status().fault_detail);
      WriterStatus s = writer.status();
      f.check(s.fault == "read-only", "fault is '" + s.fault + "'");
      f.check(s.rows_written == 0, "rows written to a read-only file");
      f.check(s.pending_rows == 50, "pending " + std::to_string(s.pending_rows));
      for (int i = 50; i < 60; ++i) writer.push(test::track_row(i, utc_s(i)));
      ::chmod(path.c_str(), 0644);
      const bool recovered = eventually([&] { return writer.status().ok; });
      f.check(recovered, "did not recover: " + writer.status().fault_detail);
      f.check(writer.flush(10s), "flush failed");
      s = writer.status();
      f.check(s.rows_written >= 60 && s.recoveries == 1, "written " + std::to_string(s.rows_written));
    }
    f.check(seconds_in(path) == range(0, 60), "the file lacks rows");
    bool recorded = false;
    for (const EventRow& e : Reader(path).query_events(std::nullopt, std::nullopt, 10)) {
      recorded |= e.kind == EventKind::storage_recovery && e.detail.find("'read-only'") != std::string::npos;
    }
    f.check(recorded, "no storage_recovery event naming the read-only fault");
  });
  if (failures.rfind("SKIP:", 0) == 0) GTEST_SKIP() << failures;
  EXPECT_EQ(failures, "");
}

TEST(ReadOnly, AReadOnlyDirectoryWithoutTheFileIsReadOnlyUntilItIsWritable) {
  const std::string failures = in_unprivileged_child([](Failures& f) {
    TempDir dir;
    const auto sub = dir / "lib";
    fs::create_directory(sub);
    ::chmod(sub.c_str(), 0555);
    const auto path = sub / "plans.db";
    Writer writer(quick(path));
    writer.push(test::track_row(0, utc_s(0)));
    const bool faulted = eventually([&] { return writer.status().fault_kind == FaultKind::read_only; });
    f.check(faulted, "no read-only fault: '" + writer.status().fault + "' " + writer.status().fault_detail);
    f.check(writer.status().fault_detail.find("the directory " + sub.string() + " cannot be written") !=
                std::string::npos,
            "the fault does not name the directory: " + writer.status().fault_detail);
    f.check(!fs::exists(path), "a file appeared in a read-only directory");
    ::chmod(sub.c_str(), 0755);
    const bool recovered = eventually([&] { return writer.status().ok; });
    f.check(recovered, "did not recover: " + writer.status().fault_detail);
    f.check(writer.flush(10s) && writer.status().rows_written >= 1, "row not written");
  });
  if (failures.rfind("SKIP:", 0) == 0) GTEST_SKIP() << failures;
  EXPECT_EQ(failures, "");
}

// ---------------------------------------------------------------------------------------------------
// A file-size limit (RLIMIT_FSIZE: `ulimit -f`, systemd's LimitFSIZE=): the kernel refuses to grow
// the file with EFBIG (plansd ignores SIGXFSZ), which SQLite reports as a plain I/O error. It is the
// disk not taking the rows, as when it is full, and passes the same way. The limit is the whole
// process's, so the scenario runs in a child.

TEST(FileSizeLimit, IsADiskFullFaultAndRaisingTheLimitRecovers) {
  const std::string failures = in_child(
      [](Failures& f) {
        ::signal(SIGXFSZ, SIG_IGN);
        TempDir dir;
        const auto path = dir / "plans.db";
        Writer writer(quick(path));
        for (int i = 0; i < 20; ++i) writer.push(test::track_row(i, utc_s(i)));
        f.check(writer.flush(10s), "the first rows were not written");
        const std::uint64_t written_before = writer.status().rows_written;
        rlimit limit{};
        ::getrlimit(RLIMIT_FSIZE, &limit);
        const rlimit low{1, limit.rlim_max};  // no file may grow past its first byte
        if (::setrlimit(RLIMIT_FSIZE, &low) != 0) {
          f.text = "SKIP: setrlimit(RLIMIT_FSIZE): " + std::string(std::strerror(errno));
          return;
        }
        for (int i = 20; i < 100; ++i) writer.push(test::track_row(i, utc_s(i)));
        const bool faulted = eventually([&] { return !writer.status().ok; });
        WriterStatus s = writer.status();
        ::setrlimit(RLIMIT_FSIZE, &limit);  // before any check can return: TempDir must go
        f.check(faulted, "no fault under a 1-byte file size limit");
        f.check(s.fault_kind == FaultKind::disk_full,
                "fault kind " + std::string(name(s.fault_kind)) + ": '" + s.fault + "' " + s.fault_detail);
        f.check(s.fault == "disk full: file size limit reached", "fault is '" + s.fault + "'");
        // SQLite's own errno for it is lost by then (0): the detail carries the file's.
        f.check(s.fault_detail.find(path.string()) != std::string::npos &&
                    s.fault_detail.find(std::strerror(EFBIG)) != std::string::npos,
                "detail: " + s.fault_detail);
        f.check(s.rows_written == written_before, "rows written past the limit");
        f.check(s.pending_rows == 80, "pending " + std::to_string(s.pending_rows));
        const bool recovered = eventually([&] { return writer.status().ok; });
        f.check(recovered, "did not recover: " + writer.status().fault_detail);
        f.check(writer.flush(10s), "flush failed after the limit was raised");
        f.check(writer.status().recoveries == 1, "recoveries " + std::to_string(writer.status().recoveries));
        f.check(seconds_in(path) == range(0, 100), "the file lacks rows");
        bool recorded = false;
        for (const EventRow& e : Reader(path).query_events(std::nullopt, std::nullopt, 10)) {
          recorded |= e.kind == EventKind::storage_recovery &&
                      e.detail.find("'disk full: file size limit reached'; 0 rows dropped") != std::string::npos;
        }
        f.check(recorded, "no storage_recovery event naming the file size limit");
        f.check(Database::open(path, OpenMode::read_only).query_text("PRAGMA integrity_check") == "ok",
                "integrity_check fails");
      },
      false);
  if (failures.rfind("SKIP:", 0) == 0) GTEST_SKIP() << failures;
  EXPECT_EQ(failures, "");
}

// ---------------------------------------------------------------------------------------------------

TEST(RemovedFile, IsNoticedRecreatedAndStatusSaysSo) {
  TempDir dir;
  const auto path = dir / "plans.db";
  Writer writer(quick(path));
  for (int i = 0; i < 100; ++i) writer.push(test::track_row(i, utc_s(i)));
  ASSERT_TRUE(writer.flush());
  fs::remove(path);  // as `rm /var/lib/plans/plans.db` would, leaving the -wal and -shm
  for (int i = 100; i < 150; ++i) writer.push(test::track_row(i, utc_s(i)));
  ASSERT_TRUE(writer.flush());
  const WriterStatus s = writer.status();
  EXPECT_TRUE(s.ok) << s.fault_detail;
  EXPECT_EQ(s.recreations, 1u);
  EXPECT_EQ(s.last_fault, "database file removed");
  ASSERT_TRUE(fs::exists(path));
  EXPECT_EQ(seconds_in(path), range(100, 150));  // the old rows went with the old file
  Reader reader(path);
  const auto events = reader.query_events(std::nullopt, std::nullopt, 10);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, EventKind::storage_fault);
  EXPECT_NE(events[0].detail.find("database file removed"), std::string::npos) << events[0].detail;
  EXPECT_EQ(Database::open(path, OpenMode::read_only).query_text("PRAGMA integrity_check"), "ok");
  // And again with the -wal and -shm removed too.
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path.string() + suffix);
  writer.push(test::track_row(150, utc_s(150)));
  ASSERT_TRUE(writer.flush());
  EXPECT_EQ(writer.status().recreations, 2u);
  EXPECT_EQ(seconds_in(path), range(150, 151));
}

TEST(RemovedFile, WithItsDirectoryTheFaultSaysSoUntilTheDirectoryIsBack) {
  TempDir dir;
  const auto sub = dir / "lib";
  fs::create_directory(sub);
  const auto path = sub / "plans.db";
  Writer writer(quick(path));
  writer.push(test::track_row(0, utc_s(0)));
  ASSERT_TRUE(writer.flush());
  fs::remove_all(sub);
  writer.push(test::track_row(1, utc_s(1)));
  ASSERT_TRUE(eventually([&] { return !writer.status().ok; }));
  const WriterStatus s = writer.status();
  EXPECT_EQ(s.fault_kind, FaultKind::file_removed);
  EXPECT_EQ(s.fault.rfind("database file removed; cannot recreate it: ", 0), 0u) << s.fault;
  std::this_thread::sleep_for(200ms);  // retries keep saying so
  EXPECT_EQ(writer.status().fault_kind, FaultKind::file_removed);
  fs::create_directory(sub);
  ASSERT_TRUE(eventually([&] { return writer.status().ok; }));
  ASSERT_TRUE(writer.flush());
  EXPECT_EQ(seconds_in(path), range(1, 2));
  EXPECT_EQ(writer.status().recoveries, 1u);
}

TEST(ReplacedFile, TheWriterWritesToTheFileNowAtThePath) {
  TempDir dir;
  const auto path = dir / "plans.db";
  Writer writer(quick(path));
  for (int i = 0; i < 10; ++i) writer.push(test::track_row(i, utc_s(i)));
  ASSERT_TRUE(writer.flush());
  {  // a restored backup with rows 1000..1004
    OpenResult r = open_or_create(dir / "backup.db");
    RowInserter in(r.db);
    for (int i = 1000; i < 1005; ++i) in.insert(test::track_row(i, utc_s(i)));
  }
  fs::rename(dir / "backup.db", path);
  for (int i = 2000; i < 2003; ++i) writer.push(test::track_row(i, utc_s(i)));
  ASSERT_TRUE(writer.flush());
  EXPECT_EQ(writer.status().last_fault, "database file replaced");
  std::vector<int> expect = range(1000, 1005);
  for (int i = 2000; i < 2003; ++i) expect.push_back(i);
  EXPECT_EQ(seconds_in(path), expect);
}

TEST(ReplacedFile, AnUnusableReplacementIsNeverOverwritten) {
  TempDir dir;
  const auto path = dir / "plans.db";
  Writer writer(quick(path));
  writer.push(test::track_row(0, utc_s(0)));
  ASSERT_TRUE(writer.flush());
  const std::string garbage(10000, 'x');
  test::write_file(dir / "garbage", garbage);
  fs::rename(dir / "garbage", path);
  writer.push(test::track_row(1, utc_s(1)));
  ASSERT_TRUE(eventually([&] { return writer.status().fault_kind == FaultKind::unusable; }));
  EXPECT_NE(writer.status().fault.find("not an SQLite database"), std::string::npos) << writer.status().fault;
  std::this_thread::sleep_for(200ms);  // several retries
  EXPECT_EQ(test::read_file(path), garbage);
  EXPECT_EQ(writer.status().pending_rows, 1u);
  // The operator takes it away: the writer creates a fresh file and writes the row it kept.
  fs::remove(path);
  ASSERT_TRUE(eventually([&] { return writer.status().ok; }));
  ASSERT_TRUE(writer.flush());
  EXPECT_EQ(seconds_in(path), range(1, 2));
}

}  // namespace
}  // namespace plans::storage
