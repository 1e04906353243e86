#include "storage/writer_session.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>

namespace plans::storage {
namespace {

using Clock = std::chrono::steady_clock;

// A connection that opens the database read-only creates its -wal and -shm with the database
// file's mode of that moment, so they stay read-only after the file is made writable again, and
// SQLite then maps the -shm read-only and refuses to write. When the file itself is writable, give
// them its mode back (they are ours: only this daemon writes the database).
void repair_sidecar_modes(const std::filesystem::path& db) {
  struct stat st {};
  if (::stat(db.c_str(), &st) != 0 || ::access(db.c_str(), W_OK) != 0) return;
  for (const char* suffix : {"-wal", "-shm"}) {
    const std::string side = db.string() + suffix;
    if (::access(side.c_str(), F_OK) == 0 && ::access(side.c_str(), W_OK) != 0) {
      ::chmod(side.c_str(), st.st_mode & 07777);  // failing is fine: the open then reports read-only
    }
  }
}

}  // namespace

void WriterSession::close() {
  inserter_.reset();
  db_.reset();
  id_.reset();
  applied_max_size_.reset();
}

void WriterSession::ensure_open(CommitResult& result, std::vector<EventRow>& events, std::uint64_t max_size_bytes,
                                UtcTime now) {
  const std::filesystem::path& path = options_.database;
  if (db_) {
    const auto at_path = file_id(path);
    if (!at_path || !id_ || *at_path != *id_) {
      // The connection writes to a file that is no longer at the path. SQLite does not checkpoint
      // on closing a moved file, and leaves its -wal and -shm at the path, where the next file
      // opened there would take their pages for its own. So: checkpoint into the old file (it may
      // live on under another name), close, and take the sidecars away.
      result.recreated = at_path ? "database file replaced" : "database file removed";
      try {
        db_->exec("PRAGMA wal_checkpoint(TRUNCATE)");
      } catch (const StorageError&) {
        // the old file cannot take it (its disk is gone, say): its last commits go with it
      }
      close();
      std::string detail = *result.recreated + ": " + path.string() + " changed while open; opened it anew";
      std::error_code ec;
      std::filesystem::remove(path.string() + "-shm", ec);
      if (std::filesystem::file_size(path.string() + "-wal", ec) == 0 && !ec) {
        std::filesystem::remove(path.string() + "-wal", ec);
      } else if (const auto moved = move_sidecars_aside(path, "orphaned")) {
        detail += "; the old file's uncheckpointed WAL is kept as " + moved->string() + "-wal";
      }
      events.push_back({now, EventKind::storage_fault, detail});
      lost_file_ = Fault{at_path ? FaultKind::file_replaced : FaultKind::file_removed, *result.recreated, detail};
    }
  }
  if (!db_) {
    repair_sidecar_modes(path);
    OpenOptions open = options_.open;
    if (verified_ && file_id(path) == verified_) open.quick_check = false;  // a retry: checked already
    OpenResult opened = open_or_create(path, open);
    result.notice = opened.notice;
    if (opened.moved_aside) events.push_back({now, EventKind::storage_fault, opened.notice});
    db_.emplace(std::move(opened.db));
    id_ = file_id(path);
    verified_ = id_;
    inserter_.emplace(*db_);
    lost_file_.reset();
  }
  if (applied_max_size_ != max_size_bytes) {
    const std::int64_t page = db_->query_int("PRAGMA page_size");
    // 0: no cap of ours, SQLite's own maximum (it clamps larger values to its compile-time limit).
    const std::int64_t pages = max_size_bytes == 0 ? 4294967294
                                                   : std::max<std::int64_t>(1, static_cast<std::int64_t>(max_size_bytes) / page);
    db_->query_int("PRAGMA max_page_count = " + std::to_string(pages));
    applied_max_size_ = max_size_bytes;
  }
}

CommitResult WriterSession::commit(const RowBatch& batch, std::uint64_t max_size_bytes, UtcTime now) {
  CommitResult result;
  std::vector<EventRow> events;
  try {
    ensure_open(result, events, max_size_bytes, now);
    if (!batch.empty() || !events.empty()) {
      Transaction tx(*db_);
      for (const EventRow& e : events) inserter_->insert(e);
      for (const CalibrationRow& c : batch.calibration) inserter_->insert(c);
      for (const EventRow& e : batch.events) inserter_->insert(e);
      for (const FixRow& f : batch.fixes) inserter_->insert(f);
      if (batch.snapshot) inserter_->insert(*batch.snapshot);
      for (const TrackRow& t : batch.track) inserter_->insert(t);
      for (const SmootherStepRow& s : batch.steps) inserter_->insert(s);
      tx.commit();
      result.extra_rows = events.size();
    }
    result.committed = true;
  } catch (const StorageError& e) {
    result.fault = classify(e);
  } catch (const std::exception& e) {  // not expected (allocation, filesystem): reported, retried
    result.fault = Fault{FaultKind::other, e.what(), e.what()};
  }
  if (result.fault) {
    if (needs_reopen(result.fault->kind)) close();
    // A file that is unusable says so itself; for anything else, that the file went is the news.
    if (lost_file_ && !db_ && result.fault->kind != FaultKind::unusable) {
      const char* what = lost_file_->kind == FaultKind::file_removed ? "; cannot recreate it: " : "; cannot open it: ";
      result.fault = Fault{lost_file_->kind, lost_file_->reason + what + result.fault->reason, result.fault->detail};
    }
    return result;
  }
  upkeep(result, batch.snapshot.has_value(), now);
  return result;
}

void WriterSession::upkeep(CommitResult& result, bool had_snapshot, UtcTime now) {
  try {
    const auto t = Clock::now();
    if (had_snapshot || t - last_checkpoint_ >= options_.checkpoint_interval) {
      db_->exec("PRAGMA wal_checkpoint(PASSIVE)");  // fsyncs the WAL: the commits so far survive power loss
      last_checkpoint_ = t;
    }
    if (options_.retention && (retention_more_ || t >= next_retention_)) {
      next_retention_ = t + options_.retention_interval;
      const auto deadline = t + options_.retention_budget;
      do {
        const PruneStep step = prune_step(*db_, *options_.retention, now);
        result.pruned_rows += step.deleted_rows;
        result.pruned.insert(result.pruned.end(), step.deletions.begin(), step.deletions.end());
        retention_more_ = step.more;
      } while (retention_more_ && Clock::now() < deadline);
    }
  } catch (const StorageError& e) {
    result.fault = classify(e);
    if (needs_reopen(result.fault->kind)) close();
  }
}

}  // namespace plans::storage
