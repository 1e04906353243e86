#include "bridges/nmea/encoder.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include "bridges/nmea/checksum.hpp"

namespace plans::nmea {

namespace {

constexpr double kKnotToMps = 1852.0 / 3600.0;
constexpr double kKmhToMps = 1000.0 / 3600.0;

// Builds "TYPE,field,field,..." and checks each value on the way in.
class Writer {
 public:
  Writer(std::string_view type, std::string address) : type_(type), body_(std::move(address)) {}

  [[noreturn]] void fail(std::string_view field, const std::string& problem) const {
    throw std::invalid_argument("encode " + type_ + ": " + std::string(field) + " " + problem);
  }
  double check(double v, std::string_view field, double lo, double hi) const {
    if (!std::isfinite(v)) fail(field, "is not finite");
    if (v < lo || v > hi) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "= %g is outside [%g, %g]", v, lo, hi);
      fail(field, buf);
    }
    return v;
  }

  void raw(std::string_view text) {
    body_ += ',';
    body_ += text;
  }
  void empty() { raw(""); }
  void fixed(std::optional<double> v, int decimals, std::string_view field, double lo, double hi) {
    if (!v) return empty();
    check(*v, field, lo, hi);
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, *v);
    std::string_view s = buf;
    // "-0.00" parses fine but reads as if the sign meant something.
    if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string_view::npos) {
      s.remove_prefix(1);
    }
    raw(s);
  }
  void integer(std::optional<int> v, int width, std::string_view field, int lo, int hi) {
    if (!v) return empty();
    check(*v, field, lo, hi);
    char buf[96];
    std::snprintf(buf, sizeof buf, "%0*d", width, *v);
    raw(buf);
  }
  void letter(std::optional<char> c, std::string_view field, std::string_view allowed) {
    if (!c) return empty();
    if (allowed.find(*c) == std::string_view::npos) {
      fail(field, "= '" + std::string(1, *c) + "' is not one of " + std::string(allowed));
    }
    raw(std::string_view(&*c, 1));
  }
  // Latitude or longitude: (d)ddmm.mmmm… and the hemisphere letter.
  void angle(std::optional<double> deg, int decimals, std::string_view field, int max_deg,
             const char* hemispheres) {
    if (!deg) {
      empty();
      return empty();
    }
    check(*deg, field, -max_deg, max_deg);
    std::int64_t scale = 1;
    for (int i = 0; i < decimals; ++i) scale *= 10;
    // Integer units of the last minute digit: rounding carries into minutes and degrees exactly.
    const auto units = static_cast<std::int64_t>(std::llround(std::abs(*deg) * 60.0 * static_cast<double>(scale)));
    const std::int64_t per_degree = 60 * scale;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%0*lld%02lld.%0*lld", max_deg == 90 ? 2 : 3,
                  static_cast<long long>(units / per_degree),
                  static_cast<long long>(units % per_degree / scale), decimals,
                  static_cast<long long>(units % scale));
    raw(buf);
    raw(std::string_view(&hemispheres[*deg < 0 && units != 0 ? 1 : 0], 1));
  }
  // hhmmss.ss; returns 1 if the time rounded up to the next day (written as 000000.00).
  int time(std::optional<double> tod, std::string_view field) {
    if (!tod) {
      empty();
      return 0;
    }
    check(*tod, field, 0, 86401);
    auto cs = static_cast<std::int64_t>(std::llround(*tod * 100.0));
    int carry = 0;
    std::int64_t hh = 0, mm = 0, ss_cs = 0;
    if (*tod < 86400.0 && cs >= 8640000) {
      carry = 1;
      cs -= 8640000;
    }
    if (cs >= 8640000) {  // inside a leap second, 23:59:60.xx
      hh = 23;
      mm = 59;
      ss_cs = std::min<std::int64_t>(cs - 8634000, 6099);
    } else {
      hh = cs / 360000;
      mm = cs / 6000 % 60;
      ss_cs = cs % 6000;
    }
    char buf[96];
    std::snprintf(buf, sizeof buf, "%02lld%02lld%02lld.%02lld", static_cast<long long>(hh),
                  static_cast<long long>(mm), static_cast<long long>(ss_cs / 100),
                  static_cast<long long>(ss_cs % 100));
    raw(buf);
    return carry;
  }

  std::string finish() const { return with_checksum(body_); }

 private:
  std::string type_;
  std::string body_;
};

std::string address(std::string_view talker, std::string_view type) {
  const bool ok = talker.size() == 2 && talker[0] >= 'A' && talker[0] <= 'Z' && talker[1] >= 'A' &&
                  talker[1] <= 'Z' && talker[0] != 'P';
  if (!ok) {
    throw std::invalid_argument("encode " + std::string(type) + ": talker '" + std::string(talker) +
                                "' is not two upper-case letters (GP, GN, ...; P is proprietary)");
  }
  return std::string(talker) + std::string(type);
}

Date next_day(const Date& d) {
  using namespace std::chrono;
  const sys_days days{year{d.year} / month{static_cast<unsigned>(d.month)} / day{static_cast<unsigned>(d.day)}};
  const year_month_day n{days + std::chrono::days{1}};
  return Date{static_cast<int>(n.year()), static_cast<int>(static_cast<unsigned>(n.month())),
              static_cast<int>(static_cast<unsigned>(n.day()))};
}

void check_date(const Writer& w, const Date& d, int min_year, int max_year) {
  const std::chrono::year_month_day ymd{std::chrono::year{d.year},
                                        std::chrono::month{static_cast<unsigned>(d.month)},
                                        std::chrono::day{static_cast<unsigned>(d.day)}};
  if (!ymd.ok() || d.year < min_year || d.year > max_year) {
    w.fail("date", "= " + std::to_string(d.year) + "-" + std::to_string(d.month) + "-" +
                       std::to_string(d.day) + " is not a date in " + std::to_string(min_year) +
                       "–" + std::to_string(max_year));
  }
}

std::optional<double> to_knots(std::optional<double> mps) {
  if (!mps) return std::nullopt;
  return *mps / kKnotToMps;
}

}  // namespace

std::string encode(const Gga& g, std::string_view talker) {
  Writer w("GGA", address(talker, "GGA"));
  w.time(g.time_of_day_s, "time_of_day_s");
  w.angle(g.lat_deg, 5, "lat_deg", 90, "NS");
  w.angle(g.lon_deg, 5, "lon_deg", 180, "EW");
  w.integer(g.fix_quality, 1, "fix_quality", 0, 8);
  w.integer(g.satellites, 2, "satellites", 0, 999);
  w.fixed(g.hdop, 2, "hdop", 0, 1000);
  w.fixed(g.alt_msl_m, 2, "alt_msl_m", -1.0e7, 1.0e7);
  w.raw(g.alt_msl_m ? "M" : "");
  w.fixed(g.geoid_sep_m, 2, "geoid_sep_m", -1000, 1000);
  w.raw(g.geoid_sep_m ? "M" : "");
  w.fixed(g.dgps_age_s, 1, "dgps_age_s", 0, 1.0e6);
  w.integer(g.dgps_station, 4, "dgps_station", 0, 1023);
  return w.finish();
}

std::string encode(const Rmc& r, std::string_view talker) {
  Writer w("RMC", address(talker, "RMC"));
  const int carry = w.time(r.time_of_day_s, "time_of_day_s");
  w.letter(r.valid ? std::optional<char>(*r.valid ? 'A' : 'V') : std::nullopt, "valid", "AV");
  w.angle(r.lat_deg, 5, "lat_deg", 90, "NS");
  w.angle(r.lon_deg, 5, "lon_deg", 180, "EW");
  w.fixed(to_knots(r.speed_mps), 3, "speed_mps", 0, 100000);
  w.fixed(r.track_deg, 2, "track_deg", 0, 360);
  if (r.date) {
    check_date(w, *r.date, 1980, 2079);
    const Date d = carry ? next_day(*r.date) : *r.date;
    char buf[48];
    std::snprintf(buf, sizeof buf, "%02d%02d%02d", d.day, d.month, d.year % 100);
    w.raw(buf);
  } else {
    w.empty();
  }
  if (r.magvar_deg) {
    w.fixed(std::abs(w.check(*r.magvar_deg, "magvar_deg", -180, 180)), 1, "magvar_deg", 0, 180);
    w.raw(*r.magvar_deg < 0 ? "W" : "E");
  } else {
    w.empty();
    w.empty();
  }
  if (r.mode || r.nav_status) w.letter(r.mode, "mode", "ADEFMNPRS");
  if (r.nav_status) w.letter(r.nav_status, "nav_status", "SCUV");
  return w.finish();
}

std::string encode(const Vtg& v, std::string_view talker) {
  Writer w("VTG", address(talker, "VTG"));
  w.fixed(v.track_deg, 2, "track_deg", 0, 360);
  w.raw("T");
  w.fixed(v.track_mag_deg, 2, "track_mag_deg", 0, 360);
  w.raw("M");
  w.fixed(to_knots(v.speed_mps), 3, "speed_mps", 0, 100000);
  w.raw("N");
  w.fixed(v.speed_mps ? std::optional<double>(*v.speed_mps / kKmhToMps) : std::nullopt, 3,
          "speed_mps", 0, 200000);
  w.raw("K");
  w.letter(v.mode, "mode", "ADEFMNPRS");
  return w.finish();
}

std::string encode(const Gst& g, std::string_view talker) {
  Writer w("GST", address(talker, "GST"));
  w.time(g.time_of_day_s, "time_of_day_s");
  w.fixed(g.rms_m, 3, "rms_m", 0, 1.0e7);
  w.fixed(g.sigma_major_m, 3, "sigma_major_m", 0, 1.0e7);
  w.fixed(g.sigma_minor_m, 3, "sigma_minor_m", 0, 1.0e7);
  w.fixed(g.orientation_deg, 1, "orientation_deg", 0, 360);
  w.fixed(g.sigma_lat_m, 3, "sigma_lat_m", 0, 1.0e7);
  w.fixed(g.sigma_lon_m, 3, "sigma_lon_m", 0, 1.0e7);
  w.fixed(g.sigma_alt_m, 3, "sigma_alt_m", 0, 1.0e7);
  return w.finish();
}

std::string encode(const Gsa& g, std::string_view talker) {
  Writer w("GSA", address(talker, "GSA"));
  if (g.satellite_ids.size() > 12) {
    w.fail("satellite_ids", "has " + std::to_string(g.satellite_ids.size()) +
                                " ids, a GSA holds at most 12");
  }
  w.letter(g.selection, "selection", "MA");
  w.integer(g.fix_type, 1, "fix_type", 1, 3);
  for (std::size_t i = 0; i < 12; ++i) {
    w.integer(i < g.satellite_ids.size() ? std::optional<int>(g.satellite_ids[i]) : std::nullopt,
              2, "satellite_ids", 0, 999);
  }
  w.fixed(g.pdop, 2, "pdop", 0, 1000);
  w.fixed(g.hdop, 2, "hdop", 0, 1000);
  w.fixed(g.vdop, 2, "vdop", 0, 1000);
  if (g.system_id) w.integer(g.system_id, 1, "system_id", 0, 15);
  return w.finish();
}

std::string encode(const Zda& z, std::string_view talker) {
  Writer w("ZDA", address(talker, "ZDA"));
  const int carry = w.time(z.time_of_day_s, "time_of_day_s");
  if (z.date) {
    check_date(w, *z.date, 1900, 9999);
    const Date d = carry ? next_day(*z.date) : *z.date;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%02d,%02d,%04d", d.day, d.month, d.year);
    w.raw(buf);
  } else {
    w.raw(",,");
  }
  const auto zone = [&w](std::optional<int> v, std::string_view field, int lim) {
    if (!v) return w.empty();
    w.check(*v, field, -lim, lim);
    char buf[48];
    std::snprintf(buf, sizeof buf, *v < 0 ? "-%02d" : "%02d", std::abs(*v));
    w.raw(buf);
  };
  zone(z.zone_hours, "zone_hours", 13);
  zone(z.zone_minutes, "zone_minutes", 59);
  return w.finish();
}

std::string encode(const Pltf& p) {
  Writer w("PLTF", "PPLTF");
  w.time(p.time_of_day_s, "time_of_day_s");
  w.angle(p.lat_deg, 4, "lat_deg", 90, "NS");
  w.angle(p.lon_deg, 4, "lon_deg", 180, "EW");
  w.fixed(p.max_elevation_deg, 1, "max_elevation_deg", 0, 90);
  w.raw(p.direction == PassDirection::northbound ? "N" : "S");
  w.raw(p.side == SubpointSide::east ? "E" : "W");
  w.fixed(p.sigma_m, 1, "sigma_m", 0, 1.0e6);
  return w.finish();
}

std::string encode(const Plvh& p) {
  Writer w("PLVH", "PPLVH");
  w.time(p.time_of_day_s, "time_of_day_s");
  w.fixed(p.vn_mps, 3, "vn_mps", -1.0e4, 1.0e4);
  w.fixed(p.ve_mps, 3, "ve_mps", -1.0e4, 1.0e4);
  w.fixed(p.alt_msl_m, 2, "alt_msl_m", -1.0e5, 1.0e5);
  return w.finish();
}

std::string encode(const Sentence& s) {
  return std::visit(
      [&s](const auto& payload) {
        using T = std::decay_t<decltype(payload)>;
        if constexpr (std::is_same_v<T, Pltf> || std::is_same_v<T, Plvh>) {
          return encode(payload);
        } else {
          return encode(payload, s.talker);
        }
      },
      s.payload);
}

}  // namespace plans::nmea
