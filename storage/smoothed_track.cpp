#include "storage/smoothed_track.hpp"

#include "storage/row_io.hpp"
#include "storage/schema.hpp"

namespace plans::storage {

std::int64_t replace_smoothed_track(const std::filesystem::path& path, std::span<const TrackRow> rows) {
  if (rows.empty()) return 0;
  OpenOptions options;
  options.quick_check = false;  // a running daemon's file: the writer checked it
  OpenResult opened = open_or_create(path, options);
  Database& db = opened.db;
  Transaction tx(db);
  Statement gone(db, "DELETE FROM smoothed_track WHERE time_us >= ?1 AND time_us <= ?2");
  gone.bind_int(1, to_us(rows.front().time)).bind_int(2, to_us(rows.back().time)).run();
  const std::int64_t replaced = db.query_int("SELECT changes()");
  RowInserter insert(db);
  for (const TrackRow& r : rows) insert.insert_smoothed(r);
  tx.commit();
  return replaced;
}

}  // namespace plans::storage
