// Test helpers shared by the API tests and the plansctl client test: a snapshot with distinct,
// recognisable values in every field, and an in-memory TrackSource (the real one is storage/'s).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "api/track.hpp"
#include "bus/snapshot.hpp"
#include "filter/geodesy.hpp"

namespace plans::api::test {

using namespace std::chrono_literals;

// 2026-01-02T03:04:05.678901Z
inline bus::UtcTime sample_time() {
  return bus::UtcTime{std::chrono::sys_days{std::chrono::year{2026} / 1 / 2}} + 3h + 4min + 5s +
         678901us;
}

inline bus::Snapshot sample_snapshot(double lat_deg, double lon_deg) {
  bus::Snapshot s;
  s.initialised = true;
  s.time = sample_time();
  s.bus_time_s = 4321.25;
  s.solution.time_s = 4321.25;
  s.solution.position = {lat_deg * geodesy::deg, lon_deg * geodesy::deg, 123.5};
  s.solution.heading_rad = 90.0 * geodesy::deg;
  s.solution.speed_mps = 10.0;
  s.solution.vn_mps = 0.25;
  s.solution.ve_mps = 9.75;
  s.solution.sigma_north_m = 12.0;
  s.solution.sigma_east_m = 13.0;
  s.solution.sigma_height_m = 14.0;
  s.solution.sigma_heading_rad = 0.5 * geodesy::deg;
  s.gyro_mode = nav::GyroMode::gyrocompass;
  s.health = bus::Health::degraded;
  s.problems = {"mag3 silent for 12.0 s"};
  s.last_fix_age_s = 42.5;
  for (int i = 0; i < 8; ++i) {
    s.x(i) = i + 0.5;
    for (int j = 0; j < 8; ++j) s.P(i, j) = 10.0 * i + j;
  }
  for (int i = 0; i < bus::kSensorIds; ++i) {
    auto& h = s.sensors[static_cast<std::size_t>(i)];
    h.rate_hz = 10.0 + i;
    h.frames = 1000u + static_cast<unsigned>(i);
    h.errors = static_cast<unsigned>(i);
    if (i != 3) h.last_age_s = 0.125 * i;  // mag3 never heard
  }
  s.bus = {5000, 1, 2, 3};
  s.navigator.mode = nav::GyroMode::gyrocompass;
  s.navigator.gyro_settled = false;
  s.navigator.dg_fallback = true;
  s.navigator.magnetic_deweighted = true;
  s.navigator.odometer_invalid = true;
  s.navigator.dg_resets = 7;
  for (int i = 0; i < nav::kFusionTypes; ++i) {
    auto& f = s.navigator.fusion[static_cast<std::size_t>(i)];
    f.accepted = 100 + i;
    f.rejected = i;
    f.last_innovation = 0.5 * i;
    f.last_test_ratio = 0.25 * i;
  }
  s.navigator.sensors[0].last_s = 4321.0;
  s.navigator.sensors[4].stale = true;
  return s;
}

// Points one second apart from `start`, with values that encode their index i.
inline std::vector<TrackPoint> sample_track(int n, bus::UtcTime start = sample_time()) {
  std::vector<TrackPoint> points;
  for (int i = 0; i < n; ++i) {
    TrackPoint p;
    p.time = start + std::chrono::seconds{i};
    p.lat_deg = 65.0 + 1e-4 * i;
    p.lon_deg = 25.0 + 2e-4 * i;
    p.height_m = 100.0 + i;
    p.heading_deg = std::fmod(10.0 * i, 360.0);
    p.speed_mps = 0.5 * i;
    p.sigma_north_m = 10.0 + i;
    p.sigma_east_m = 20.0 + i;
    points.push_back(p);
  }
  return points;
}

// The track in memory, sorted by time (the filter's and, if given, a smoothed one). Read-only after
// construction: concurrent queries are safe.
class MemoryTrack : public TrackSource {
 public:
  explicit MemoryTrack(std::vector<TrackPoint> points, std::vector<TrackPoint> smoothed = {})
      : points_(std::move(points)), smoothed_(std::move(smoothed)) {
    for (auto* v : {&points_, &smoothed_}) {
      std::sort(v->begin(), v->end(), [](const TrackPoint& a, const TrackPoint& b) { return a.time < b.time; });
    }
  }

  TrackPage query(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until, int limit,
                  bool smoothed) const override {
    const auto& points = smoothed ? smoothed_ : points_;
    auto it = points.begin();
    if (since) {
      it = std::lower_bound(points.begin(), points.end(), *since,
                            [](const TrackPoint& p, bus::UtcTime t) { return p.time < t; });
    }
    TrackPage page;
    for (; it != points.end() && (!until || it->time <= *until); ++it) {
      if (static_cast<int>(page.points.size()) == limit) {
        page.next_since = it->time;
        break;
      }
      page.points.push_back(*it);
    }
    return page;
  }

 private:
  std::vector<TrackPoint> points_, smoothed_;
};

}  // namespace plans::api::test
