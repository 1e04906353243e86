// Where GET /api/v1/track reads the stored track from. The API defines the interface; storage/
// implements it over SQLite, the tests over memory.
#pragma once

#include <optional>
#include <vector>

#include "bus/snapshot.hpp"

namespace plans::api {

// One point of the fused track (the contract's /track point and the --track-csv row).
struct TrackPoint {
  bus::UtcTime time;
  double lat_deg = 0;        // geodetic WGS84, +north
  double lon_deg = 0;        // [-180, 180), +east
  double height_m = 0;       // above mean sea level
  double heading_deg = 0;    // [0, 360), +clockwise from true north
  double speed_mps = 0;      // over ground, >= 0
  double sigma_north_m = 0;  // 1σ position error north
  double sigma_east_m = 0;   // 1σ position error east
};

struct TrackPage {
  std::vector<TrackPoint> points;  // oldest first
  // Set when the query stopped at its limit and more points lie before `until`: the time of the
  // first point not returned, to pass back as `since` for the next page.
  std::optional<bus::UtcTime> next_since;
};

class TrackSource {
 public:
  virtual ~TrackSource() = default;
  // The points with since <= time <= until (an absent bound is open), oldest first, at most `limit`
  // (1..10000, already validated by the caller). Called from several HTTP worker threads at once:
  // implementations must be safe for concurrent calls. May throw std::exception on a storage
  // failure, which the API reports as 500 with the exception's message. smoothed: the track
  // `plansctl smooth` wrote (the fixed-interval smoother's) instead of the filter's.
  virtual TrackPage query(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until, int limit,
                          bool smoothed) const = 0;
};

}  // namespace plans::api
