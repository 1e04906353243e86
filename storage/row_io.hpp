// The rows' SQL, shared by the writer and the reader: prepared inserts, the column lists selected
// and the conversion of a result row back into a value. Every reader of a table goes through here,
// so a column added by a migration is added in one place.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>
#include <string_view>

#include "storage/rows.hpp"
#include "storage/sqlite.hpp"

namespace plans::storage {

// Prepared once per connection; insert() runs inside the caller's transaction.
class RowInserter {
 public:
  explicit RowInserter(Database& db);
  void insert(const TrackRow& row);
  void insert(const SnapshotRow& row);
  void insert(const FixRow& row);
  void insert(const EventRow& row);
  void insert(const CalibrationRow& row);
  void insert(const SmootherStepRow& row);
  void insert_smoothed(const TrackRow& row);

 private:
  static void bind_track(Statement& s, const TrackRow& row);
  Database& db_;
  Statement track_, snapshot_, snapshot_calibration_, fix_, event_, calibration_, step_, smoothed_;
};

// Column lists for SELECT, in the order the read_* functions expect them from column 0.
inline constexpr std::string_view kTrackColumns =
    "time_us, lat_deg, lon_deg, height_m, heading_deg, speed_mps, vn_mps, ve_mps, sigma_north_m, "
    "sigma_east_m, sigma_height_m, sigma_heading_deg, gyro_mode, status";
inline constexpr std::string_view kSnapshotColumns =
    "id, time_us, vehicle_id, config_fingerprint, nav_time_s, lat_rad, lon_rad, height_m, "
    "heading_adjustment_rad, metres_per_pulse, gyro_mode, height_msl_m, heading_initialised, x, p";
inline constexpr std::string_view kFixColumns =
    "time_us, source, lat_deg, lon_deg, sigma_m, innovation_north_m, innovation_east_m, test_ratio, "
    "accepted, reason";
inline constexpr std::string_view kEventColumns = "time_us, kind, detail";
inline constexpr std::string_view kCalibrationColumns = "kind, coefficients, obtained_us, method";
inline constexpr std::string_view kSmootherStepColumns =
    "time_us, sequence, start, updated, nav_start_s, nav_time_s, lat_rad, lon_rad, height_m, heading_rad, "
    "speed_mps, gyro_mode, status, data";

// Throw StorageError (naming the table and the bad value) for text the enums do not know or a blob
// of the wrong size: a file edited by hand or written by a newer program.
TrackRow read_track(const Statement& s);
// The snapshot's own columns; its calibrations in use are read with `db` (snapshot_calibration).
SnapshotRow read_snapshot(Database& db, const Statement& s);
FixRow read_fix(const Statement& s);
EventRow read_event(const Statement& s);
CalibrationRow read_calibration(const Statement& s, int first_column = 0);
SmootherStepRow read_smoother_step(const Statement& s);

// The interval's matrices as stored in smoother_steps.data: for each of Φ (64), x_pred (8), the upper
// triangle of p_pred (36) and, when updated, x_post, p_post's upper triangle and x, a 64-bit
// little-endian mask of the non-zero entries followed by those entries (exact: zeros are zeros).
std::vector<std::byte> encode_step(const nav::SmootherStep& step);
// Fills the matrices of step (whose `updated` says what the blob holds); throws std::invalid_argument
// for a blob of the wrong length.
void decode_step(std::span<const std::byte> blob, nav::SmootherStep& step);

}  // namespace plans::storage
