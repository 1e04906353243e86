#include "storage/retention.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace plans::storage {
namespace {

// Deletes up to `budget` rows of `table` older than cutoff_us, oldest first; the time index makes
// finding them cheap however large the table is.
std::int64_t delete_older(Database& db, std::string_view table, std::int64_t cutoff_us, std::int64_t budget) {
  Statement s(db, "DELETE FROM " + std::string(table) + " WHERE id IN (SELECT id FROM " + std::string(table) +
                      " WHERE time_us < ?1 ORDER BY time_us LIMIT ?2)");
  s.bind_int(1, cutoff_us).bind_int(2, budget).run();
  return db.changes();
}

// Snapshots older than the cutoff, never the newest, with their calibrations in use.
std::int64_t delete_old_snapshots(Database& db, std::int64_t cutoff_us, std::int64_t budget) {
  Statement select(db, "SELECT id FROM snapshots WHERE time_us < ?1 AND id <> "
                       "(SELECT id FROM snapshots ORDER BY time_us DESC, id DESC LIMIT 1) "
                       "ORDER BY time_us LIMIT ?2");
  select.bind_int(1, cutoff_us).bind_int(2, budget);
  std::vector<std::int64_t> ids;
  while (select.step()) ids.push_back(select.column_int(0));
  Statement calibration(db, "DELETE FROM snapshot_calibration WHERE snapshot_id = ?1");
  Statement snapshot(db, "DELETE FROM snapshots WHERE id = ?1");
  for (std::int64_t id : ids) {
    calibration.bind_int(1, id).run();
    snapshot.bind_int(1, id).run();
  }
  return static_cast<std::int64_t>(ids.size());
}

std::int64_t delete_oldest(Database& db, std::string_view table, std::int64_t budget) {
  Statement s(db, "DELETE FROM " + std::string(table) + " WHERE id IN (SELECT id FROM " + std::string(table) +
                      " ORDER BY time_us LIMIT ?1)");
  s.bind_int(1, budget).run();
  return db.changes();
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
  if (policy.max_age) {
    const std::int64_t cutoff = to_us(now - *policy.max_age);
    for (std::string_view table : {"track", "fixes", "events", "smoother_steps", "smoothed_track"}) {
      if (budget > 0) budget -= delete_older(db, table, cutoff, budget);
    }
    if (budget > 0) budget -= delete_old_snapshots(db, cutoff, budget);
  }
  bool over_size = false;
  if (policy.max_bytes && budget > 0 && used_bytes(db) > *policy.max_bytes) {
    // The smoother's record first: most of the file, and worth less than the track itself.
    std::int64_t deleted = delete_oldest(db, "smoother_steps", budget);
    if (deleted == 0) deleted = delete_oldest(db, "track", budget);
    budget -= deleted;
    // An empty track with the file still too big: nothing more retention may delete.
    over_size = deleted > 0 && used_bytes(db) > *policy.max_bytes;
  }
  if (policy.vacuum_pages > 0) db.exec("PRAGMA incremental_vacuum(" + std::to_string(policy.vacuum_pages) + ")");
  tx.commit();
  step.deleted_rows = batch - budget;
  // The batch was used up: there may be more old rows. And freed pages remain to be given back.
  step.more = budget == 0 || over_size;
  return step;
}

}  // namespace plans::storage
