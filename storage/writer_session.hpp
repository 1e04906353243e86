// The writer thread's side of the disk: one connection, opened (or recreated) when needed, checked
// against the file at the path before every commit, and the upkeep after a commit (WAL checkpoints,
// retention). Used by Writer only, on its thread; kept apart so the buffer logic and the disk logic
// each fit in one reading.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage/batch.hpp"
#include "storage/fault.hpp"
#include "storage/file_id.hpp"
#include "storage/row_io.hpp"
#include "storage/writer.hpp"

namespace plans::storage {

struct CommitResult {
  bool committed = false;        // the batch is in the database (an empty batch: the file is open)
  std::optional<Fault> fault;    // why not, or what failed in the upkeep after the commit
  std::optional<std::string> recreated;  // "database file removed"/"… replaced": it was opened anew
  std::string notice;            // open_or_create's notice, when the file was opened
  std::uint64_t extra_rows = 0;  // rows the session added itself (events about the file)
  std::int64_t pruned_rows = 0;
  std::vector<std::string> pruned;  // what retention deleted, one line per table and step
};

class WriterSession {
 public:
  explicit WriterSession(const WriterOptions& options) : options_(options) {}
  // Opens the file if needed, checks it is still the one at the path, and commits the batch in one
  // transaction. max_size_bytes: the size cap to apply (0 = none). now: UTC for events and retention.
  CommitResult commit(const RowBatch& batch, std::uint64_t max_size_bytes, UtcTime now);
  void close();

 private:
  void ensure_open(CommitResult& result, std::vector<EventRow>& events, std::uint64_t max_size_bytes,
                   UtcTime now);
  void upkeep(CommitResult& result, bool had_snapshot, UtcTime now);

  const WriterOptions& options_;
  std::optional<Database> db_;
  std::optional<RowInserter> inserter_;  // after db_: destroyed first
  std::optional<FileId> id_;             // the file db_ has open
  std::optional<FileId> verified_;       // the last file that passed quick_check in this process
  std::optional<std::uint64_t> applied_max_size_;
  std::chrono::steady_clock::time_point last_checkpoint_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point next_retention_ = std::chrono::steady_clock::now();
  bool retention_more_ = false;
  // Set when the file was found removed or replaced, until a file is open again: a failure to open
  // one is reported as that ("database file removed; cannot recreate it: …"), unless the file now
  // at the path is unusable, which is reported as such.
  std::optional<Fault> lost_file_;
};

}  // namespace plans::storage
