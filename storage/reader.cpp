#include "storage/reader.hpp"

#include <cerrno>
#include <limits>
#include <stdexcept>

#include "storage/file_id.hpp"
#include "storage/row_io.hpp"
#include "storage/schema.hpp"

namespace plans::storage {
namespace {

std::int64_t lower(std::optional<UtcTime> t) {
  return t ? to_us(*t) : std::numeric_limits<std::int64_t>::min();
}
std::int64_t upper(std::optional<UtcTime> t) {
  return t ? to_us(*t) : std::numeric_limits<std::int64_t>::max();
}

void check_limit(int limit) {
  if (limit < 1) throw std::invalid_argument("limit must be at least 1, got " + std::to_string(limit));
}

template <typename Row, typename Read>
std::vector<Row> query_between(Database& db, std::string_view columns, std::string_view table,
                               std::optional<UtcTime> since, std::optional<UtcTime> until, int limit,
                               Read read) {
  check_limit(limit);
  Statement s(db, "SELECT " + std::string(columns) + " FROM " + std::string(table) +
                      " WHERE time_us >= ?1 AND time_us <= ?2 ORDER BY time_us, id LIMIT ?3");
  s.bind_int(1, lower(since)).bind_int(2, upper(until)).bind_int(3, limit);
  std::vector<Row> out;
  while (s.step()) out.push_back(read(s));
  return out;
}

}  // namespace

Reader::Reader(std::filesystem::path path, std::chrono::milliseconds busy_timeout)
    : path_(std::move(path)), busy_timeout_(busy_timeout) {
  connect();  // fail now, with the reason, rather than at the first query
}

Database Reader::connect() const {
  if (!file_id(path_)) {
    const int err = errno;
    throw StorageError("cannot read the database: the file is missing or unreachable", 0, err, path_, "");
  }
  Database db = Database::open(path_, OpenMode::read_only, busy_timeout_);
  const int version = schema_version(db);
  if (version != kSchemaVersion) {
    throw StorageError("schema version " + std::to_string(version) + ", this program reads version " +
                           std::to_string(kSchemaVersion) + " (the writer migrates the file when it opens it)",
                       0, 0, path_, "PRAGMA user_version");
  }
  return db;
}

std::optional<SnapshotRow> Reader::latest_snapshot() const {
  Database db = connect();
  Transaction view(db, Transaction::Kind::deferred);  // the snapshot and its calibrations, one view
  Statement s(db, "SELECT " + std::string(kSnapshotColumns) +
                      " FROM snapshots ORDER BY time_us DESC, id DESC LIMIT 1");
  std::optional<SnapshotRow> row;
  if (s.step()) row = read_snapshot(db, s);
  return row;
}

std::optional<CalibrationRow> Reader::latest_calibration(CalibrationKind kind) const {
  Database db = connect();
  Statement s(db, "SELECT " + std::string(kCalibrationColumns) +
                      " FROM calibration WHERE kind = ?1 ORDER BY obtained_us DESC, id DESC LIMIT 1");
  s.bind_text(1, name(kind));
  if (!s.step()) return std::nullopt;
  return read_calibration(s);
}

std::vector<StoredCalibration> Reader::calibration_history() const {
  Database db = connect();
  Statement s(db, "SELECT id, " + std::string(kCalibrationColumns) + " FROM calibration ORDER BY obtained_us DESC, id DESC");
  std::vector<StoredCalibration> history;
  while (s.step()) history.push_back({s.column_int(0), read_calibration(s, 1)});
  return history;
}

TrackPage Reader::query_track(std::optional<UtcTime> since, std::optional<UtcTime> until, int limit,
                              bool smoothed) const {
  check_limit(limit);
  Database db = connect();
  // One row more than asked tells whether there is a next page, and where it starts.
  const int ask = limit == std::numeric_limits<int>::max() ? limit : limit + 1;
  TrackPage page;
  page.rows = query_between<TrackRow>(db, kTrackColumns, smoothed ? "smoothed_track" : "track", since, until, ask,
                                      read_track);
  if (page.rows.size() > static_cast<std::size_t>(limit)) {
    page.next_since = page.rows.back().time;
    page.rows.pop_back();
  }
  return page;
}

std::vector<FixRow> Reader::query_fixes(std::optional<UtcTime> since, std::optional<UtcTime> until,
                                        int limit) const {
  Database db = connect();
  return query_between<FixRow>(db, kFixColumns, "fixes", since, until, limit, read_fix);
}

std::vector<EventRow> Reader::query_events(std::optional<UtcTime> since, std::optional<UtcTime> until,
                                           int limit) const {
  Database db = connect();
  return query_between<EventRow>(db, kEventColumns, "events", since, until, limit, read_event);
}

std::vector<SmootherStepRow> Reader::query_smoother_steps(std::optional<UtcTime> since,
                                                          std::optional<UtcTime> until) const {
  std::vector<SmootherStepRow> out;
  each_smoother_step(since, until, [&](SmootherStepRow&& r) { out.push_back(std::move(r)); });
  return out;
}

void Reader::each_smoother_step(std::optional<UtcTime> since, std::optional<UtcTime> until,
                                const std::function<void(SmootherStepRow&&)>& take) const {
  Database db = connect();
  const bool all = !since && !until;
  Statement s(db, "SELECT " + std::string(kSmootherStepColumns) + " FROM smoother_steps" +
                      (all ? "" : " WHERE time_us >= ?1 AND time_us <= ?2") + " ORDER BY id");
  if (!all) s.bind_int(1, lower(since)).bind_int(2, upper(until));
  while (s.step()) take(read_smoother_step(s));
}

std::int64_t Reader::track_count() const {
  return connect().query_int("SELECT count(*) FROM track");
}

std::optional<OperatorModes> Reader::operator_modes() const {
  Database db = connect();
  return read_operator_modes(db);
}

}  // namespace plans::storage
