// The one reading of a snapshot that every output to other vehicle software shares (gpsd's TPV and
// ATT, the NMEA sentences), so that they all say what GET /api/v1/position says: the same latitude,
// longitude, height, heading and speed, from the same snapshot, converted the same way.
#pragma once

#include <chrono>
#include <optional>

#include "bus/snapshot.hpp"

namespace plans::outputs {

// How recent a GNSS fix must be for the solution to count as GNSS-aided rather than dead reckoning
// (the contract's 60 s: gpsd status 6 instead of 5, GGA quality 1 instead of 6, RMC mode A not E).
inline constexpr double kGnssAidedWithin_s = 60.0;

// 95 % factors for a normal error: one axis 1.96σ; a circular 2-D error sqrt(−2 ln 0.05)·σ.
inline constexpr double k95OneAxis = 1.959964;
inline constexpr double k95Circular = 2.447747;

struct OutputFix {
  std::optional<bus::UtcTime> time;  // UTC of the solution; none before the receiver (or clock) gave it
  bool valid = false;                // the filter navigates and the position is finite
  bool gnss_aided = false;           // a GNSS position fix was fused within kGnssAidedWithin_s
  double lat_deg = 0, lon_deg = 0;   // geodetic WGS84; lon in [-180, 180) as /position
  double height_msl_m = 0;           // above mean sea level
  double heading_deg = 0;            // true, [0, 360) as /position
  double speed_mps = 0;              // over ground, ≥ 0
  // Course over ground, true, [0, 360): from the velocity while moving (≥ 0.5 m/s, so that
  // reversing shows), else the heading.
  double track_deg = 0;
  double sigma_north_m = 0, sigma_east_m = 0, sigma_height_m = 0, sigma_heading_deg = 0;  // 1σ
  std::optional<double> last_fix_age_s;  // since the last accepted position fix of any kind
};

// Null (no snapshot yet) gives an invalid fix without a time.
OutputFix output_fix(const bus::Snapshot* s);

// When an output sends its next epoch: once for every new whole second of the solution's UTC (one
// a second live, X a second in a replay paced at X), and once a wall second while the filter's
// clock stands still (before it starts, a held replay) so a client still hears from it.
class EpochClock {
 public:
  // True when an epoch is due now for this snapshot (null: none yet).
  bool due(const bus::Snapshot* s, std::chrono::steady_clock::time_point now);

 private:
  std::optional<long long> last_second_;
  double emitted_bus_time_s_ = -1;  // the filter's clock at the last epoch sent
  std::optional<std::chrono::steady_clock::time_point> last_emit_;
};

}  // namespace plans::outputs
