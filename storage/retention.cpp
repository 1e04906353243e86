#include "storage/retention.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "storage/row_io.hpp"

namespace plans::storage {
namespace {

// What a delete is about to remove: how many rows and their time range.
struct Range {
  std::int64_t rows = 0, first_us = 0, last_us = 0;
};

Range range_of(Database& db, const std::string& selection) {
  Statement s(db, "SELECT count(*), min(time_us), max(time_us) FROM (" + selection + ")");
  Range r;
  if (s.step()) {
    r.rows = s.column_int(0);
    if (r.rows > 0) r.first_us = s.column_int(1), r.last_us = s.column_int(2);
  }
  return r;
}

std::string describe(std::string_view table, const Range& r, const std::string& why) {
  return "retention: deleted " + std::to_string(r.rows) + " " + std::string(table) + " row" +
         (r.rows == 1 ? "" : "s") + " from " + iso8601(from_us(r.first_us)) + " to " + iso8601(from_us(r.last_us)) +
         ": " + why;
}

std::string days_text(std::chrono::microseconds age) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g d", std::chrono::duration<double>(age).count() / 86400.0);
  return buf;
}

// Deletes up to `budget` rows of `table` older than cutoff_us, oldest first; the time index makes
// finding them cheap however large the table is.
Range delete_older(Database& db, std::string_view table, std::int64_t cutoff_us, std::int64_t budget) {
  const std::string selection = "SELECT id, time_us FROM " + std::string(table) + " WHERE time_us < " +
                                std::to_string(cutoff_us) + " ORDER BY time_us LIMIT " + std::to_string(budget);
  const Range r = range_of(db, selection);
  if (r.rows == 0) return r;
  db.exec("DELETE FROM " + std::string(table) + " WHERE id IN (SELECT id FROM (" + selection + "))");
  return r;
}

// Snapshots older than the cutoff, never the newest, with their calibrations in use.
Range delete_old_snapshots(Database& db, std::int64_t cutoff_us, std::int64_t budget) {
  Statement select(db, "SELECT id, time_us FROM snapshots WHERE time_us < ?1 AND id <> "
                       "(SELECT id FROM snapshots ORDER BY time_us DESC, id DESC LIMIT 1) "
                       "ORDER BY time_us LIMIT ?2");
  select.bind_int(1, cutoff_us).bind_int(2, budget);
  std::vector<std::int64_t> ids;
  Range r;
  while (select.step()) {
    ids.push_back(select.column_int(0));
    const std::int64_t t = select.column_int(1);
    if (r.rows++ == 0) r.first_us = t;
    r.last_us = t;
  }
  Statement calibration(db, "DELETE FROM snapshot_calibration WHERE snapshot_id = ?1");
  Statement snapshot(db, "DELETE FROM snapshots WHERE id = ?1");
  for (std::int64_t id : ids) {
    calibration.bind_int(1, id).run();
    snapshot.bind_int(1, id).run();
  }
  return r;
}

Range delete_oldest(Database& db, std::string_view table, std::int64_t budget) {
  const std::string selection =
      "SELECT id, time_us FROM " + std::string(table) + " ORDER BY time_us LIMIT " + std::to_string(budget);
  const Range r = range_of(db, selection);
  if (r.rows > 0) db.exec("DELETE FROM " + std::string(table) + " WHERE id IN (SELECT id FROM (" + selection + "))");
  return r;
}

}  // namespace

std::uint64_t used_bytes(Database& db) {
  const std::int64_t pages = db.query_int("PRAGMA page_count") - db.query_int("PRAGMA freelist_count");
  return static_cast<std::uint64_t>(std::max<std::int64_t>(pages, 0) * db.query_int("PRAGMA page_size"));
}

PruneStep prune_step(Database& db, const RetentionPolicy& policy, UtcTime now) {
  const std::int64_t batch = std::max(policy.batch_rows, 1);
  std::int64_t budget = batch;
  PruneStep step;
  Transaction tx(db);
  std::vector<EventRow> events;
  auto deleted = [&](std::string_view table, const Range& r, const std::string& why) {
    if (r.rows == 0) return;
    budget -= r.rows;
    events.push_back(EventRow{now, EventKind::retention, describe(table, r, why)});
  };
  if (policy.max_age) {
    // Old means older than the newest track row by max_age (or than now, if that is earlier): see
    // RetentionPolicy. No track rows: nothing is old.
    Statement newest(db, "SELECT max(time_us) FROM track");
    if (newest.step() && !newest.column_is_null(0)) {
      const std::int64_t reference = std::min(newest.column_int(0), to_us(now));
      const std::int64_t cutoff = reference - policy.max_age->count();
      const std::string why = "older than " + days_text(*policy.max_age) + " before " +
                              (reference == to_us(now) ? "now" : "the newest track row") + " (" +
                              iso8601(from_us(reference)) + "; [storage] retention_days)";
      for (std::string_view table : {"track", "fixes", "events", "smoother_steps", "smoothed_track"}) {
        if (budget > 0) deleted(table, delete_older(db, table, cutoff, budget), why);
      }
      if (budget > 0) deleted("snapshots", delete_old_snapshots(db, cutoff, budget), why);
    }
  }
  bool over_size = false;
  if (policy.max_bytes && budget > 0 && used_bytes(db) > *policy.max_bytes) {
    // The smoother's record first: most of the file, and worth less than the track itself.
    const std::string why = "the database is larger than " + std::to_string(*policy.max_bytes / (1024 * 1024)) +
                            " MiB ([storage] retention_max_mb)";
    Range r = delete_oldest(db, "smoother_steps", budget);
    if (r.rows > 0) {
      deleted("smoother_steps", r, why);
    } else {
      r = delete_oldest(db, "track", budget);
      deleted("track", r, why);
    }
    // An empty track with the file still too big: nothing more retention may delete.
    over_size = r.rows > 0 && used_bytes(db) > *policy.max_bytes;
  }
  if (!events.empty()) {
    RowInserter in(db);
    for (const auto& e : events) {
      in.insert(e);
      step.deletions.push_back(e.detail);
    }
  }
  if (policy.vacuum_pages > 0) db.exec("PRAGMA incremental_vacuum(" + std::to_string(policy.vacuum_pages) + ")");
  tx.commit();
  step.deleted_rows = batch - budget;
  // The batch was used up: there may be more old rows. And freed pages remain to be given back.
  step.more = budget <= 0 || over_size;
  return step;
}

}  // namespace plans::storage
