// The storage writer: its own thread, a bounded in-memory buffer and batched transactions, so the
// thread that pushes rows (the filter thread) never waits for the disk.
//
// push() takes a mutex for as long as it takes to append to a deque; the disk is only touched by the
// writer thread, with the mutex released. Rows are committed every sync_interval, or as soon as
// batch_rows are waiting, in one transaction per batch.
//
// When a commit fails (disk full, read-only, the file removed, locked, I/O error) the rows go back
// to the buffer, status() says why, and the writer tries again after a backoff (retry_initial,
// doubling to retry_max) until it succeeds. While it cannot write, the buffer holds at most
// buffer_rows rows: beyond that the oldest track rows are dropped first (then fixes, events and
// calibrations), and every dropped row is counted. Snapshots are never dropped: only the newest
// pending one is kept, since it supersedes the others.
//
// Before every commit the writer compares the file at the path with the one it has open (device and
// inode): a database removed or replaced while open is noticed, the connection closed, and the file
// opened again or recreated (open_or_create), with an event saying so in the new file. Rows already
// committed to a removed file go with it.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>

#include "storage/batch.hpp"
#include "storage/fault.hpp"
#include "storage/retention.hpp"
#include "storage/rows.hpp"
#include "storage/schema.hpp"

namespace plans::storage {

struct WriterOptions {
  std::filesystem::path database;
  OpenOptions open;  // how the file is opened, created and checked (schema.hpp)
  std::chrono::milliseconds sync_interval{1000};  // rows wait at most this long before a commit
  std::size_t batch_rows = 10000;                 // … or commit as soon as this many wait; per transaction
  std::size_t buffer_rows = 100000;               // the bound on rows held while the disk cannot take them
  std::chrono::milliseconds retry_initial{200};   // first retry after a failure, doubling …
  std::chrono::milliseconds retry_max{10000};     // … up to this
  // A WAL checkpoint (which fsyncs the WAL, see sqlite.hpp) after every commit holding a snapshot and
  // at least this often: what a power loss can cost.
  std::chrono::milliseconds checkpoint_interval{60000};
  // A hard cap on the database file (PRAGMA max_page_count), bytes; 0 = none. Reaching it is a
  // "disk full" fault. Retention (below) is what keeps the file under its target; this is the fence.
  std::uint64_t max_size_bytes = 0;
  std::optional<RetentionPolicy> retention;            // none: nothing is pruned
  std::chrono::milliseconds retention_interval{60000};  // how often to look for rows to prune
  std::chrono::milliseconds retention_budget{50};       // prune steps per look, at most this long
  std::chrono::milliseconds shutdown_timeout{5000};     // the destructor's flush waits this long
  std::function<UtcTime()> clock;  // UTC for commit times and retention; empty: the system clock
  // Called on the writer's thread with each retention deletion's description (also stored as a
  // `retention` event), for the log.
  std::function<void(const std::string&)> on_retention;
};

struct WriterStatus {
  bool ok = true;             // false while the writer cannot write
  FaultKind fault_kind = FaultKind::none;
  std::string fault;          // empty when ok; "disk full", "read-only", "database file removed", …
  std::string fault_detail;   // the full error: file, SQLite code, errno, statement
  std::optional<UtcTime> fault_since;
  std::string last_fault;     // the latest fault, kept after recovery (and for a recreated file)
  std::size_t pending_rows = 0;       // pushed and not yet committed, including a batch being written
  std::uint64_t dropped_rows = 0;     // discarded because the buffer was full
  std::uint64_t rows_written = 0;     // committed, all tables
  std::uint64_t transactions = 0;     // commits of rows
  std::optional<UtcTime> last_commit;
  std::uint64_t recreations = 0;      // the file was found removed or replaced, and opened anew
  std::uint64_t recoveries = 0;       // faults that cleared by themselves
  std::int64_t pruned_rows = 0;       // deleted by retention
  std::string notice;                 // the last open's notice (created, migrated, moved aside)
};

class Writer {
 public:
  explicit Writer(WriterOptions options);
  // Flushes for at most shutdown_timeout, then stops the thread. Rows it could not write are lost.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Never block on the disk. Snapshots and calibrations are checked first (rows.hpp check()):
  // std::invalid_argument for a malformed one, which is a bug of the caller.
  void push(TrackRow row);
  void push(SnapshotRow row);
  void push(FixRow row);
  void push(EventRow row);
  void push(CalibrationRow row);
  void push(SmootherStepRow row);  // the smoother's record: dropped first when the buffer is full

  WriterStatus status() const;
  // Commits everything pushed so far, now; blocks until done or timeout. False if rows are still
  // pending at the timeout (the writer cannot write, or is slower than that).
  bool flush(std::chrono::milliseconds timeout = std::chrono::seconds(10));
  // Changes the cap on the file's size (WriterOptions::max_size_bytes) from the next attempt on.
  void set_max_size_bytes(std::uint64_t bytes);

 private:
  void run(std::stop_token stop);
  void make_room();                         // with the mutex held
  void put_back(RowBatch&& batch);          // with the mutex held
  RowBatch take();                          // with the mutex held
  void pushed();                            // with the mutex held
  UtcTime now() const;

  const WriterOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable_any wake_;   // the writer thread waits here
  std::condition_variable drained_;    // flush() waits here
  RowBatch buffer_;
  std::size_t in_flight_ = 0;
  bool flush_requested_ = false;
  std::uint64_t max_size_bytes_;
  WriterStatus status_;
  std::jthread thread_;  // last: it starts after everything above exists, and stops first
};

}  // namespace plans::storage
