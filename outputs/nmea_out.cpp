#include "outputs/nmea_out.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "bridges/nmea/checksum.hpp"
#include "bridges/nmea/encoder.hpp"

namespace plans::outputs {

namespace {

struct DayTime {
  nmea::Date date;
  double time_of_day_s = 0;
};

DayTime split(bus::UtcTime t) {
  const auto day = std::chrono::floor<std::chrono::days>(t);
  const std::chrono::year_month_day ymd{day};
  return DayTime{nmea::Date{static_cast<int>(ymd.year()), static_cast<int>(static_cast<unsigned>(ymd.month())),
                            static_cast<int>(static_cast<unsigned>(ymd.day()))},
                 std::chrono::duration<double>(t - day).count()};
}

std::optional<double> finite(double v) { return std::isfinite(v) ? std::optional(v) : std::nullopt; }

// A value the encoder refuses (the wrong range after a diverged filter) costs only that sentence.
template <class Sentence>
void add(std::vector<std::string>& out, const Sentence& s) {
  try {
    out.push_back(nmea::encode(s, kNmeaTalker));
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace

double direction_for_nmea(double deg) {
  if (!std::isfinite(deg)) return deg;
  double d = std::fmod(deg, 360.0);
  if (d < 0) d += 360.0;
  if (std::llround(d * 100.0) >= 36000) d = 0.0;
  return d;
}

std::string encode_hdt(double heading_deg, const char* talker) {
  char body[64];
  std::snprintf(body, sizeof body, "%sHDT,%.2f,T", talker, direction_for_nmea(heading_deg));
  return nmea::with_checksum(body);
}

std::vector<std::string> nmea_sentences(const OutputFix& f) {
  std::vector<std::string> out;
  if (!f.time) return out;
  const DayTime when = split(*f.time);
  const char mode = !f.valid ? 'N' : f.gnss_aided ? 'A' : 'E';

  nmea::Gga gga;
  gga.time_of_day_s = when.time_of_day_s;
  gga.fix_quality = !f.valid ? 0 : f.gnss_aided ? 1 : 6;
  nmea::Rmc rmc;
  rmc.time_of_day_s = when.time_of_day_s;
  rmc.valid = f.valid;
  rmc.date = when.date;
  rmc.mode = mode;
  if (f.valid) {
    // π/2 in degrees can come out a hair above 90: the pole is the pole.
    gga.lat_deg = rmc.lat_deg = std::clamp(f.lat_deg, -90.0, 90.0);
    gga.lon_deg = rmc.lon_deg = f.lon_deg;
    gga.alt_msl_m = finite(f.height_msl_m);
    rmc.speed_mps = finite(f.speed_mps);
    rmc.track_deg = finite(direction_for_nmea(f.track_deg));
  }
  add(out, gga);
  add(out, rmc);
  if (f.valid) {
    if (std::isfinite(f.heading_deg)) out.push_back(encode_hdt(f.heading_deg));
    nmea::Vtg vtg;
    vtg.track_deg = rmc.track_deg;
    vtg.speed_mps = rmc.speed_mps;
    vtg.mode = mode;
    add(out, vtg);
    nmea::Gst gst;
    gst.time_of_day_s = when.time_of_day_s;
    gst.sigma_lat_m = finite(f.sigma_north_m);
    gst.sigma_lon_m = finite(f.sigma_east_m);
    gst.sigma_alt_m = finite(f.sigma_height_m);
    add(out, gst);
  }
  nmea::Zda zda;
  zda.time_of_day_s = when.time_of_day_s;
  zda.date = when.date;
  zda.zone_hours = 0;
  zda.zone_minutes = 0;
  add(out, zda);
  return out;
}

}  // namespace plans::outputs
