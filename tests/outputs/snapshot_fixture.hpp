// A navigating snapshot for the outputs' tests: where, when, how well.
#pragma once

#include <chrono>
#include <memory>

#include "bus/snapshot.hpp"
#include "filter/geodesy.hpp"

namespace plans::outputs::test {

inline bus::UtcTime utc(int y, unsigned mo, unsigned d, int h, int mi, double s) {
  using namespace std::chrono;
  return bus::UtcTime(sys_days{year{y} / month{mo} / day{d}}) + hours(h) + minutes(mi) +
         duration_cast<microseconds>(duration<double>(s));
}

inline bus::Snapshot navigating(double lat_deg, double lon_deg, double heading_deg = 90, double speed_mps = 10) {
  bus::Snapshot s;
  s.initialised = true;
  s.time = utc(2026, 12, 18, 10, 11, 12.345);
  s.bus_time_s = 1000;
  s.solution.position = {lat_deg * geodesy::deg, lon_deg * geodesy::deg, 123.4};
  s.solution.heading_rad = heading_deg * geodesy::deg;
  s.solution.speed_mps = speed_mps;
  s.solution.vn_mps = speed_mps * std::cos(heading_deg * geodesy::deg);
  s.solution.ve_mps = speed_mps * std::sin(heading_deg * geodesy::deg);
  s.solution.sigma_north_m = 3;
  s.solution.sigma_east_m = 4;
  s.solution.sigma_height_m = 5;
  s.solution.sigma_heading_rad = 0.5 * geodesy::deg;
  s.health = bus::Health::ok;
  s.last_gnss_fix_age_s = 10;
  s.last_fix_age_s = 10;
  return s;
}

}  // namespace plans::outputs::test
