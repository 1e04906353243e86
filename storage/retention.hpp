// Retention: the track is pruned by age and by size, a small batch at a time, so no single
// transaction holds the write lock for long and the file never needs a long VACUUM. The writer
// thread runs the steps between its commits (WriterOptions::retention); the filter never waits.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage/rows.hpp"
#include "storage/sqlite.hpp"

namespace plans::storage {

// Ages are measured from the database's own newest track row, or from `now` when that is earlier:
// data is "old" only when newer data was stored after it. So a session imported or replayed from
// months ago is kept however wrong it looks beside the system clock, a daemon that runs without a
// receiver (no track rows of its own) prunes nothing by age, and a wrong system clock cannot wipe
// the record. Every deletion is written as a `retention` event in the same transaction (what, how
// many rows, which time range, why), so nothing leaves the database without a trace.
struct RetentionPolicy {
  // Track rows, fixes and events older than reference − max_age are deleted, and snapshots older
  // than that except the newest one (a restart after a long lay-up still finds it, and says it is too
  // old). None: nothing is deleted by age ([storage] retention_days = 0).
  std::optional<std::chrono::microseconds> max_age = std::nullopt;
  // When the database's used size ((page_count − freelist_count) × page_size, the -wal not counted)
  // exceeds this, the oldest track rows go until it does not. Fixes, events, snapshots and
  // calibrations are never pruned by size (they are small; the track is 1 Hz).
  std::optional<std::uint64_t> max_bytes = std::nullopt;
  int batch_rows = 1000;   // rows deleted per step (one transaction)
  int vacuum_pages = 64;   // free pages given back to the filesystem per step (auto_vacuum = INCREMENTAL)
};

struct PruneStep {
  std::int64_t deleted_rows = 0;
  bool more = false;  // there may be more to prune: call again
  // One line per table deleted from, as written in the retention event: "retention: deleted 3600
  // track rows from 2026-07-02T00:00:01.000000Z to …: older than 30 d before the newest track row (…)".
  std::vector<std::string> deletions;
};

// One step: at most batch_rows rows in one transaction, with an event for each table deleted from,
// then PRAGMA incremental_vacuum(vacuum_pages) in the same transaction. now is UTC (the clock the
// rows' times are on; the events are stamped with it).
PruneStep prune_step(Database& db, const RetentionPolicy& policy, UtcTime now);

// (page_count − freelist_count) × page_size, bytes.
std::uint64_t used_bytes(Database& db);

}  // namespace plans::storage
