// Retention: the track is pruned by age and by size, a small batch at a time, so no single
// transaction holds the write lock for long and the file never needs a long VACUUM. The writer
// thread runs the steps between its commits (WriterOptions::retention); the filter never waits.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>

#include "storage/rows.hpp"
#include "storage/sqlite.hpp"

namespace plans::storage {

struct RetentionPolicy {
  // Track rows, fixes and events older than now − max_age are deleted, and snapshots older than that
  // except the newest one (a restart after a long lay-up still finds it, and says it is too old).
  std::optional<std::chrono::microseconds> max_age = std::nullopt;
  // When the database's used size ((page_count − freelist_count) × page_size, the -wal not counted)
  // exceeds this, the oldest track rows go until it does not. Calibrations are never pruned.
  std::optional<std::uint64_t> max_bytes = std::nullopt;
  int batch_rows = 1000;   // rows deleted per step (one transaction)
  int vacuum_pages = 64;   // free pages given back to the filesystem per step (auto_vacuum = INCREMENTAL)
};

struct PruneStep {
  std::int64_t deleted_rows = 0;
  bool more = false;  // there may be more to prune: call again
};

// One step: at most batch_rows rows in one transaction, then PRAGMA incremental_vacuum(vacuum_pages)
// in the same transaction. now is UTC (the clock the rows' times are on).
PruneStep prune_step(Database& db, const RetentionPolicy& policy, UtcTime now);

// (page_count − freelist_count) × page_size, bytes.
std::uint64_t used_bytes(Database& db);

}  // namespace plans::storage
