#include "outputs/fix.hpp"

#include <cmath>

#include "api/json.hpp"
#include "filter/geodesy.hpp"

namespace plans::outputs {

namespace {
constexpr double kRadToDeg = 180.0 / geodesy::pi;
constexpr double kMovingMps = 0.5;  // slower, the velocity's direction is noise

bool finite(double v) { return std::isfinite(v); }
}  // namespace

OutputFix output_fix(const bus::Snapshot* s) {
  OutputFix f;
  if (s == nullptr) return f;
  f.time = s->time;
  f.last_fix_age_s = s->last_fix_age_s;
  if (!s->initialised) return f;
  const nav::Solution& sol = s->solution;
  // The same numbers as /api/v1/position (api/json.cpp position_json): one snapshot, one conversion.
  const api::Json p = api::position_json(*s);
  const auto number = [&](const char* key) {
    return p[key].is_number() ? p[key].get<double>() : std::nan("");
  };
  f.lat_deg = number("lat_deg");
  f.lon_deg = number("lon_deg");
  f.height_msl_m = sol.position.height_m;
  f.heading_deg = number("heading_deg");
  f.speed_mps = std::abs(sol.speed_mps);
  f.sigma_north_m = sol.sigma_north_m;
  f.sigma_east_m = sol.sigma_east_m;
  f.sigma_height_m = sol.sigma_height_m;
  f.sigma_heading_deg = sol.sigma_heading_rad * kRadToDeg;
  f.valid = finite(f.lat_deg) && finite(f.lon_deg) && std::abs(f.lat_deg) <= 90.0 + 1e-9 && finite(f.heading_deg);
  f.track_deg = f.heading_deg;
  if (finite(sol.vn_mps) && finite(sol.ve_mps) && std::hypot(sol.vn_mps, sol.ve_mps) >= kMovingMps) {
    f.track_deg = api::heading_deg_0_360(std::atan2(sol.ve_mps, sol.vn_mps));
  }
  f.gnss_aided = s->last_gnss_fix_age_s && *s->last_gnss_fix_age_s <= kGnssAidedWithin_s;
  return f;
}

bool EpochClock::due(const bus::Snapshot* s, std::chrono::steady_clock::time_point now) {
  bool is_due = false;
  if (s != nullptr && s->time) {
    const long long second =
        std::chrono::floor<std::chrono::seconds>(*s->time).time_since_epoch().count();
    if (!last_second_ || second != *last_second_) {
      is_due = true;
      last_second_ = second;
    }
  }
  // Standing still: the filter's clock has not moved since the last epoch sent.
  const double bus_time_s = s ? s->bus_time_s : -1;
  const bool standing = last_emit_ && bus_time_s == emitted_bus_time_s_;
  if (!is_due && (!last_emit_ || (standing && now - *last_emit_ >= std::chrono::seconds(1)))) is_due = true;
  if (is_due) {
    last_emit_ = now;
    emitted_bus_time_s_ = bus_time_s;
  }
  return is_due;
}

}  // namespace plans::outputs
