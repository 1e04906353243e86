// The rows PLANS stores: plain values, one struct per table. Times are UTC as the receiver gives it,
// microseconds since 1970-01-01T00:00:00Z without leap seconds (Unix time), the same type as
// bus::UtcTime. Angles in degrees where the name says _deg, radians where it says _rad.
//
// Reals are stored as SQLite REAL (IEEE double): they read back exactly, except that SQLite has no
// NaN (stored as NULL, read back as NaN) and no negative zero in REAL columns (-0.0 reads as 0.0).
// The filter's x and P are stored as blobs of little-endian doubles and read back bit for bit.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "filter/navigator.hpp"

namespace plans::storage {

using UtcTime = std::chrono::sys_time<std::chrono::microseconds>;

// One point of the fused track, once a second (daemon::TrackPoint with its time in UTC).
struct TrackRow {
  UtcTime time;
  double lat_deg = 0;            // geodetic WGS84, +north
  double lon_deg = 0;            // [-180, 180), +east
  double height_m = 0;           // above mean sea level
  double heading_deg = 0;        // [0, 360), +clockwise from true north
  double speed_mps = 0;          // over ground, ≥ 0
  double vn_mps = 0, ve_mps = 0; // velocity north and east
  double sigma_north_m = 0, sigma_east_m = 0, sigma_height_m = 0;  // 1σ position errors
  double sigma_heading_deg = 0;  // 1σ heading error
  std::string gyro_mode;         // "off", "settling", "gyrocompass", "directional" (gyro_mode_name)
  std::string status;            // the health: "ok", "degraded", "fault"
  bool operator==(const TrackRow&) const = default;
};

// The calibrations the filter applies, each with when and how it was obtained.
enum class CalibrationKind {
  magnetic,           // flux-valve deviation: c0, a1, b1, a2, b2, site declination (rad), 6 values
  odometer_scale,     // metres per odometer pulse (m), 1 value
  gyro_misalignment,  // true − gyro heading (rad, +cw), 1 value
};
std::string_view name(CalibrationKind kind);
std::optional<CalibrationKind> parse_calibration_kind(std::string_view text);
// How many values a calibration of this kind has (the layouts above).
std::size_t value_count(CalibrationKind kind);

struct CalibrationRow {
  CalibrationKind kind = CalibrationKind::magnetic;
  std::vector<double> values;  // value_count(kind) of them, in the order listed at CalibrationKind
  UtcTime obtained;            // when the calibration was made
  std::string method;          // how: "calibration circle", "survey drive", "configured", …
  bool operator==(const CalibrationRow&) const = default;
};
// Throws std::invalid_argument naming the kind and the expected count if values do not fit the kind.
void check(const CalibrationRow& row);

// The filter's full state every snapshot_interval and at shutdown: what a restart resumes from.
struct SnapshotRow {
  UtcTime time;                        // UTC when taken (state.time_s on the filter's clock)
  std::string vehicle_id;              // which vehicle: a snapshot of another is not resumed
  std::string config_fingerprint;      // which configuration (see resume.hpp)
  nav::NavigatorState state;           // DR solution, x, P, heading adjustment, scale, gyro mode
  std::vector<CalibrationRow> calibration;  // the calibrations in use, at most one of each kind
  bool operator==(const SnapshotRow& o) const;
};
// Throws std::invalid_argument if two calibrations in use have the same kind or one is malformed.
void check(const SnapshotRow& row);

enum class FixSource { transit, gnss, manual };  // manual: an operator's fix at a known point
std::string_view name(FixSource source);
std::optional<FixSource> parse_fix_source(std::string_view text);

// A position fix received (Transit-type or GNSS) and what the filter made of it.
struct FixRow {
  UtcTime time;                  // of the fix: a Transit-type fix's time of closest approach
  FixSource source = FixSource::gnss;
  double lat_deg = 0, lon_deg = 0;  // as received, WGS84
  double sigma_m = 0;               // the 1σ horizontal error the filter assumed, m (NaN: unknown)
  // Fix − the filter's prediction, m, +north/+east.
  double innovation_north_m = 0, innovation_east_m = 0;
  double test_ratio = 0;  // the gate's test ratio (innovation² / gate²): ≤ 1 passes the gate
  bool accepted = false;
  std::string reason;  // why it was rejected; empty when accepted
  bool operator==(const FixRow&) const = default;
};

// One interval of the filter's record for the smoother (nav::SmootherStep), with the UTC of its end
// (none before the receiver gave UTC) and the health then.
struct SmootherStepRow {
  std::optional<UtcTime> time;
  nav::SmootherStep step;
  std::string status = "ok";  // "ok", "degraded", "fault"
  bool operator==(const SmootherStepRow&) const = default;
};

enum class EventKind {
  mode_change,       // gyro mode changed
  dg_reset,          // directional-gyro heading reset
  sensor_fault,      // a sensor reported a fault or fell silent
  sensor_recovery,   // … and came back
  calibration,       // a calibration was made or applied
  restart,           // the daemon started or stopped
  resume,            // started from a stored snapshot
  cold_start,        // started without one (detail: why)
  storage_fault,     // storage could not write, or found its file removed (detail: what)
  storage_recovery,  // … and writes again
  retention,         // retention deleted rows (detail: which table, how many, which time range, why)
  waypoint_arrival,  // the route's active leg reached its waypoint (detail: which, how, the next leg)
  odometer_invalid,  // the operator turned odometer-invalid mode on or off
  start_position,    // the operator gave the start position
};
std::string_view name(EventKind kind);
std::optional<EventKind> parse_event_kind(std::string_view text);

struct EventRow {
  UtcTime time;
  EventKind kind = EventKind::restart;
  std::string detail;  // free text for a person: which sensor, which modes, why
  bool operator==(const EventRow&) const = default;
};

// The gyro mode's text in the track and snapshot tables (the API's names).
std::string_view gyro_mode_name(nav::GyroMode mode);
std::optional<nav::GyroMode> parse_gyro_mode(std::string_view text);

// Doubles as a blob of little-endian IEEE 754 binary64, exact to the bit on any host.
std::vector<std::byte> encode_doubles(std::span<const double> values);
// Throws std::invalid_argument if the size is not a multiple of 8.
std::vector<double> decode_doubles(std::span<const std::byte> blob);

// Microseconds since the Unix epoch, and back.
inline std::int64_t to_us(UtcTime t) { return t.time_since_epoch().count(); }
inline UtcTime from_us(std::int64_t us) { return UtcTime(std::chrono::microseconds(us)); }
// "2026-01-02T03:04:05.678901Z", for messages.
std::string iso8601(UtcTime t);

}  // namespace plans::storage
