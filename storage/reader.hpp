// Reading the database: the latest snapshot (resume), the latest calibration of each kind, the track
// for GET /api/v1/track (paginated), fixes and events. Readers run beside the Writer without
// blocking it (WAL) and never write.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "storage/operator_modes.hpp"
#include "storage/rows.hpp"
#include "storage/sqlite.hpp"

namespace plans::storage {

struct TrackPage {
  std::vector<TrackRow> rows;  // oldest first
  // Set when the query stopped at its limit and more rows lie before `until`: the time of the first
  // row not returned, to pass back as `since` for the next page. Rows sharing that time with rows
  // already returned come again on the next page (the cursor is a time, as the API's is).
  std::optional<UtcTime> next_since;
};

// A calibration as stored, with its row id in the calibration table.
struct StoredCalibration {
  std::int64_t id = 0;
  CalibrationRow row;
};

// Every call opens its own read-only connection, so calls from several threads run side by side and
// always read the file that is at the path now (the Writer recreates a removed file; a connection
// kept open would go on reading the old one). Opening costs well under a millisecond; the API's
// requests are far rarer than that. A missing file throws.
class Reader {
 public:
  // The database must exist at kSchemaVersion (open_or_create makes it so). Throws StorageError
  // naming the file if it is missing, unreadable, or at another schema version.
  explicit Reader(std::filesystem::path path, std::chrono::milliseconds busy_timeout = std::chrono::seconds(5));

  std::optional<SnapshotRow> latest_snapshot() const;
  std::optional<CalibrationRow> latest_calibration(CalibrationKind kind) const;
  // Every calibration, newest obtained first (ties: the later entered first): the order in which
  // latest_calibration picks, so the first of a kind here is the one plansd loads.
  std::vector<StoredCalibration> calibration_history() const;
  // Rows with since <= time <= until (an absent bound is open), oldest first, at most `limit`
  // (≥ 1, else std::invalid_argument).
  // smoothed: plansctl smooth's track (smoothed_track) instead of the filter's.
  TrackPage query_track(std::optional<UtcTime> since, std::optional<UtcTime> until, int limit,
                        bool smoothed = false) const;
  // The smoother's record, in the order it was stored (nav::chains resolves replays), with
  // since <= time <= until; rows without UTC only when neither bound is given.
  std::vector<SmootherStepRow> query_smoother_steps(std::optional<UtcTime> since, std::optional<UtcTime> until) const;
  // The same, one row at a time (a day's record is a few hundred MB in memory).
  void each_smoother_step(std::optional<UtcTime> since, std::optional<UtcTime> until,
                          const std::function<void(SmootherStepRow&&)>& take) const;
  std::vector<FixRow> query_fixes(std::optional<UtcTime> since, std::optional<UtcTime> until, int limit) const;
  std::vector<EventRow> query_events(std::optional<UtcTime> since, std::optional<UtcTime> until,
                                     int limit) const;
  std::int64_t track_count() const;
  // The operator's modes as plansd last stored them (storage/operator_modes.hpp); none if never.
  std::optional<OperatorModes> operator_modes() const;

  const std::filesystem::path& path() const { return path_; }

 private:
  Database connect() const;

  std::filesystem::path path_;
  std::chrono::milliseconds busy_timeout_;
};

}  // namespace plans::storage
