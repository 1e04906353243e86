#include "bridges/nmea/decode.hpp"

#include <array>
#include <chrono>
#include <initializer_list>
#include <string>

namespace plans::nmea::detail {

namespace {

constexpr double kKnotToMps = 1852.0 / 3600.0;
constexpr double kKmhToMps = 1000.0 / 3600.0;
// Generous bounds: they reject nonsense, not unusual receivers.
constexpr double kMaxDop = 1000.0;
constexpr double kMaxSpeedKnots = 100000.0;
constexpr double kMaxLength_m = 1.0e7;

void expect_count(const Fields& f, std::string_view type, std::initializer_list<std::size_t> counts) {
  for (std::size_t n : counts) {
    if (f.count() == n) return;
  }
  std::string expected;
  std::size_t k = 0;
  for (std::size_t n : counts) {
    if (k > 0) expected += k + 1 == counts.size() ? " or " : ", ";
    expected += std::to_string(n);
    ++k;
  }
  throw FieldError(std::string(type) + ": " + std::to_string(f.count()) +
                   " fields after the address, expected " + expected);
}

std::optional<double> knots(const Fields& f, std::size_t i, std::string_view what) {
  const auto kn = f.number(i, what, 0, kMaxSpeedKnots);
  if (!kn) return std::nullopt;
  return *kn * kKnotToMps;
}

Gga decode_gga(const Fields& f) {
  expect_count(f, "GGA", {14});
  Gga g;
  g.time_of_day_s = f.time_of_day(1, "UTC time");
  g.lat_deg = f.latitude(2);
  g.lon_deg = f.longitude(4);
  g.fix_quality = f.integer(6, "fix quality", 0, 8);
  g.satellites = f.integer(7, "satellites in use", 0, 999);
  g.hdop = f.number(8, "HDOP", 0, kMaxDop);
  g.alt_msl_m = f.number(9, "altitude", -kMaxLength_m, kMaxLength_m);
  f.unit(10, "altitude unit", 'M');
  g.geoid_sep_m = f.number(11, "geoid separation", -1000, 1000);
  f.unit(12, "geoid separation unit", 'M');
  g.dgps_age_s = f.number(13, "age of differential data", 0, 1.0e6);
  g.dgps_station = f.integer(14, "differential station id", 0, 1023);
  return g;
}

Rmc decode_rmc(const Fields& f) {
  expect_count(f, "RMC", {11, 12, 13});
  Rmc r;
  r.time_of_day_s = f.time_of_day(1, "UTC time");
  if (const auto s = f.letter(2, "status", "AV")) r.valid = *s == 'A';
  r.lat_deg = f.latitude(3);
  r.lon_deg = f.longitude(5);
  r.speed_mps = knots(f, 7, "speed over ground, knots");
  r.track_deg = f.number(8, "course over ground", 0, 360);
  r.date = f.ddmmyy(9, "date");
  const auto var = f.number(10, "magnetic variation", 0, 180);
  // SiRF receivers (Motorola T805) send 11 fields whose last is the mode indicator, without the
  // variation's direction: the variation's sign is then unknown, so only a zero one is kept.
  const bool sirf_mode = f.count() == 11 && f.raw(11).size() == 1 &&
                         std::string_view("ADFMNPRS").find(f.raw(11)[0]) != std::string_view::npos;
  if (sirf_mode) {
    if (var && *var == 0.0) r.magvar_deg = 0.0;
    r.mode = f.raw(11)[0];
  } else {
    const auto var_dir = f.letter(11, "magnetic variation direction", "EW");
    if (var) {
      const char dir = f.required(var_dir, 11, "magnetic variation direction", "E or W");
      r.magvar_deg = dir == 'W' ? -*var : *var;
    }
    r.mode = f.letter(12, "mode indicator", "ADEFMNPRS");
  }
  r.nav_status = f.letter(13, "navigational status", "SCUV");
  return r;
}

Vtg decode_vtg(const Fields& f) {
  Vtg v;
  if (f.count() == 4) {  // NMEA 1.x: true, magnetic, knots, km/h without the unit letters
    v.track_deg = f.number(1, "course over ground, true", 0, 360);
    v.track_mag_deg = f.number(2, "course over ground, magnetic", 0, 360);
    v.speed_mps = knots(f, 3, "speed over ground, knots");
    if (!v.speed_mps) {
      if (const auto kmh = f.number(4, "speed over ground, km/h", 0, kMaxSpeedKnots * 2)) {
        v.speed_mps = *kmh * kKmhToMps;
      }
    }
    return v;
  }
  expect_count(f, "VTG", {4, 8, 9});
  v.track_deg = f.number(1, "course over ground, true", 0, 360);
  f.unit(2, "true course unit", 'T');
  v.track_mag_deg = f.number(3, "course over ground, magnetic", 0, 360);
  f.unit(4, "magnetic course unit", 'M');
  v.speed_mps = knots(f, 5, "speed over ground, knots");
  f.unit(6, "knots unit", 'N');
  const auto kmh = f.number(7, "speed over ground, km/h", 0, kMaxSpeedKnots * 2);
  f.unit(8, "km/h unit", 'K');
  if (!v.speed_mps && kmh) v.speed_mps = *kmh * kKmhToMps;
  v.mode = f.letter(9, "mode indicator", "ADEFMNPRS");
  return v;
}

Gst decode_gst(const Fields& f) {
  expect_count(f, "GST", {8});
  Gst g;
  g.time_of_day_s = f.time_of_day(1, "UTC time");
  g.rms_m = f.number(2, "RMS of the range residuals", 0, kMaxLength_m);
  g.sigma_major_m = f.number(3, "semi-major axis sigma", 0, kMaxLength_m);
  g.sigma_minor_m = f.number(4, "semi-minor axis sigma", 0, kMaxLength_m);
  // SkyTraq sends the orientation in (-180, 180]: the same axis, brought into [0, 360).
  g.orientation_deg = f.number(5, "semi-major axis orientation", -180, 360);
  if (g.orientation_deg && *g.orientation_deg < 0) *g.orientation_deg += 360.0;
  g.sigma_lat_m = f.number(6, "latitude sigma", 0, kMaxLength_m);
  g.sigma_lon_m = f.number(7, "longitude sigma", 0, kMaxLength_m);
  g.sigma_alt_m = f.number(8, "altitude sigma", 0, kMaxLength_m);
  return g;
}

Gsa decode_gsa(const Fields& f) {
  expect_count(f, "GSA", {17, 18});
  Gsa g;
  g.selection = f.letter(1, "selection mode", "MA");
  g.fix_type = f.integer(2, "fix type", 1, 3);
  for (std::size_t i = 3; i <= 14; ++i) {
    if (const auto id = f.integer(i, "satellite id", 0, 999)) g.satellite_ids.push_back(*id);
  }
  g.pdop = f.number(15, "PDOP", 0, kMaxDop);
  g.hdop = f.number(16, "HDOP", 0, kMaxDop);
  g.vdop = f.number(17, "VDOP", 0, kMaxDop);
  g.system_id = f.integer(18, "system id", 0, 15);
  return g;
}

Zda decode_zda(const Fields& f) {
  expect_count(f, "ZDA", {6});
  Zda z;
  z.time_of_day_s = f.time_of_day(1, "UTC time");
  const auto day = f.integer(2, "day", 1, 31);
  const auto month = f.integer(3, "month", 1, 12);
  const auto year = f.integer(4, "year", 1900, 9999);
  if (day && month && year) {
    const std::chrono::year_month_day ymd{std::chrono::year{*year},
                                          std::chrono::month{static_cast<unsigned>(*month)},
                                          std::chrono::day{static_cast<unsigned>(*day)}};
    if (!ymd.ok()) {
      f.fail(2, "day", "'" + std::string(f.raw(2)) + "' is not a day of " +
                           std::to_string(*year) + "-" + std::string(f.raw(3)));
    }
    z.date = Date{*year, *month, *day};
  } else if (day || month || year) {
    f.fail(day ? (month ? 4 : 3) : 2, "date",
           "empty, expected day, month and year all present or all empty");
  }
  z.zone_hours = f.integer(5, "local zone hours", -13, 13);
  z.zone_minutes = f.integer(6, "local zone minutes", -59, 59);
  return z;
}

Pltf decode_pltf(const Fields& f) {
  expect_count(f, "PLTF", {9});
  Pltf p;
  p.time_of_day_s = f.required(f.time_of_day(1, "time of closest approach"), 1,
                               "time of closest approach", "hhmmss.ss");
  p.lat_deg = f.required(f.latitude(2), 2, "latitude", "ddmm.mmmm");
  p.lon_deg = f.required(f.longitude(4), 4, "longitude", "dddmm.mmmm");
  p.max_elevation_deg = f.required(f.number(6, "maximum elevation", 0, 90), 6,
                                   "maximum elevation", "degrees");
  p.direction = f.required(f.letter(7, "direction of travel", "NS"), 7, "direction of travel",
                           "N or S") == 'N'
                    ? PassDirection::northbound
                    : PassDirection::southbound;
  p.side = f.required(f.letter(8, "subpoint side", "EW"), 8, "subpoint side", "E or W") == 'E'
               ? SubpointSide::east
               : SubpointSide::west;
  p.sigma_m = f.number(9, "sigma", 0, 1.0e6);
  return p;
}

Plvh decode_plvh(const Fields& f) {
  expect_count(f, "PLVH", {4});
  Plvh p;
  p.time_of_day_s = f.required(f.time_of_day(1, "UTC time"), 1, "UTC time", "hhmmss.ss");
  p.vn_mps = f.required(f.number(2, "velocity north", -1.0e4, 1.0e4), 2, "velocity north", "m/s");
  p.ve_mps = f.required(f.number(3, "velocity east", -1.0e4, 1.0e4), 3, "velocity east", "m/s");
  p.alt_msl_m = f.required(f.number(4, "height above geoid", -1.0e5, 1.0e5), 4,
                           "height above geoid", "m");
  return p;
}

bool upper_alpha(std::string_view s) {
  for (char c : s) {
    if (c < 'A' || c > 'Z') return false;
  }
  return true;
}

}  // namespace

std::optional<std::string_view> supported_type(std::string_view address) {
  static constexpr std::array<std::string_view, 6> kStandard = {"GGA", "RMC", "VTG",
                                                                 "GST", "GSA", "ZDA"};
  if (address == "PPLTF") return "PLTF";
  if (address == "PPLVH") return "PLVH";
  if (address.size() != 5 || address[0] == 'P' || !upper_alpha(address.substr(0, 2))) {
    return std::nullopt;
  }
  for (std::string_view t : kStandard) {
    if (address.substr(2) == t) return t;
  }
  return std::nullopt;
}

Payload decode(std::string_view type, const Fields& f) {
  if (type == "GGA") return decode_gga(f);
  if (type == "RMC") return decode_rmc(f);
  if (type == "VTG") return decode_vtg(f);
  if (type == "GST") return decode_gst(f);
  if (type == "GSA") return decode_gsa(f);
  if (type == "ZDA") return decode_zda(f);
  if (type == "PLTF") return decode_pltf(f);
  return decode_plvh(f);
}

}  // namespace plans::nmea::detail
