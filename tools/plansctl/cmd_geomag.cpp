// plansctl geomag: the magnetic field at a point and date.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <string_view>

#include <nlohmann/json.hpp>

#include "filter/geomag.hpp"
#include "geodata/geodata.hpp"
#include "tools/cli/args.hpp"
#include "tools/plansctl/commands.hpp"

namespace plans::plansctl {

using cli::Options;
using cli::UsageError;
using cli::parse_number;

const char* const geomag_help = R"(usage: plansctl geomag --lat DEG --lon DEG [--height-km KM] [--date DATE] [--model NAME] [--json]

The geomagnetic main field at a geodetic position (WGS84) and date.
  --lat DEG        geodetic latitude, -90..90 (+north)
  --lon DEG        longitude, -360..360 (+east)
  --height-km KM   height above the WGS84 ellipsoid, -10..1000 km (default 0)
  --date DATE      decimal year (2026.5) or calendar date (2026-07-02); default today (UTC)
  --model NAME     wmm2025 (default; 2025.0-2030.0), wmm2020 (2020.0-2025.0) or igrf14 (1900.0-2030.0)
  --json           print one JSON object (keys: model, model_name, date, lat_deg, lon_deg, height_km,
                   declination_deg, inclination_deg, h_nt, x_nt, y_nt, z_nt, f_nt, and the rates
                   declination_rate_deg_per_yr, inclination_rate_deg_per_yr, h_rate_nt_per_yr,
                   x_rate_nt_per_yr, y_rate_nt_per_yr, z_rate_nt_per_yr, f_rate_nt_per_yr)
Declination is +east of true north, inclination +down, X north, Y east, Z down (nT).
At a geographic pole, north is that of the meridian --lon.
)";

namespace {

double today_decimal_year() {
  const auto today = std::chrono::floor<std::chrono::days>(std::chrono::system_clock::now());
  const std::chrono::year_month_day ymd{today};
  return geomag::decimal_year(int(ymd.year()), int(unsigned(ymd.month())), int(unsigned(ymd.day())));
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// "YYYY" or "YYYY.Y..." (a decimal year) or "YYYY-MM-DD".
double parse_date(const std::string& text) {
  const std::string_view t = text;
  const bool decimal = t.size() >= 4 && all_digits(t.substr(0, 4)) &&
                       (t.size() == 4 || (t[4] == '.' && all_digits(t.substr(5))));
  if (decimal) return *parse_number(text);
  const bool calendar = t.size() == 10 && all_digits(t.substr(0, 4)) && t[4] == '-' &&
                        all_digits(t.substr(5, 2)) && t[7] == '-' && all_digits(t.substr(8, 2));
  if (calendar) {
    try {
      return geomag::decimal_year(std::stoi(text.substr(0, 4)), std::stoi(text.substr(5, 2)),
                                  std::stoi(text.substr(8, 2)));
    } catch (const std::invalid_argument&) {
      throw UsageError("--date: '" + text + "' is not a calendar date");
    }
  }
  throw UsageError("--date: '" + text + "' is neither a decimal year (2026.5) nor YYYY-MM-DD");
}

std::string hemi(double v, char pos, char neg) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f°%c", std::abs(v), v < 0 ? neg : pos);
  return buf;
}

}  // namespace

int run_geomag(std::span<const std::string> args, std::ostream& out) {
  const Options opt(args, {"lat", "lon", "height-km", "date", "model"}, {"json"});
  opt.max_positional(0);
  const double lat = opt.number("lat", -90, 90);
  const double lon = opt.number("lon", -360, 360);
  const double height_km = opt.optional_number("height-km", -10, 1000).value_or(0.0);
  const double year = opt.has("date") ? parse_date(*opt.value("date")) : today_decimal_year();
  const std::string model_key = opt.value("model").value_or("wmm2025");

  bool known = false;
  for (auto n : geodata::magnetic_model_names()) known = known || n == model_key;
  if (!known) {
    std::string names;
    for (auto n : geodata::magnetic_model_names()) names += (names.empty() ? "" : ", ") + std::string(n);
    throw UsageError("--model: '" + model_key + "' is not one of " + names);
  }
  const auto model = geodata::load_magnetic_model(model_key);

  geomag::MagneticElements e;
  try {
    e = model.evaluate(lat, lon, height_km, year);
  } catch (const geomag::OutOfRange& ex) {
    std::string hint;
    if (model_key != "igrf14" && year >= 1900 && year <= 2030) hint = " (try --model igrf14)";
    throw UsageError(std::string(ex.what()) + hint);
  }

  if (opt.flag("json")) {
    nlohmann::ordered_json j;
    j["model"] = model_key;
    j["model_name"] = model.name();
    j["date"] = year;
    j["lat_deg"] = lat;
    j["lon_deg"] = lon;
    j["height_km"] = height_km;
    j["declination_deg"] = e.declination_deg;
    j["inclination_deg"] = e.inclination_deg;
    j["h_nt"] = e.h_nt;
    j["x_nt"] = e.x_nt;
    j["y_nt"] = e.y_nt;
    j["z_nt"] = e.z_nt;
    j["f_nt"] = e.f_nt;
    j["declination_rate_deg_per_yr"] = e.declination_rate_deg_per_yr;
    j["inclination_rate_deg_per_yr"] = e.inclination_rate_deg_per_yr;
    j["h_rate_nt_per_yr"] = e.h_rate_nt_per_yr;
    j["x_rate_nt_per_yr"] = e.x_rate_nt_per_yr;
    j["y_rate_nt_per_yr"] = e.y_rate_nt_per_yr;
    j["z_rate_nt_per_yr"] = e.z_rate_nt_per_yr;
    j["f_rate_nt_per_yr"] = e.f_rate_nt_per_yr;
    out << j.dump() << "\n";
    return 0;
  }
  out << std::fixed;
  out << "model        " << model.name() << " (" << model_key << ")\n"
      << "date         " << std::setprecision(4) << year << "\n"
      << "position     " << hemi(lat, 'N', 'S') << " " << hemi(lon, 'E', 'W') << ", "
      << std::setprecision(3) << height_km << " km above WGS84\n"
      << std::setprecision(2) << "declination  " << std::setw(10) << e.declination_deg << " °   "
      << std::setw(8) << e.declination_rate_deg_per_yr << " °/yr\n"
      << "inclination  " << std::setw(10) << e.inclination_deg << " °   " << std::setw(8)
      << e.inclination_rate_deg_per_yr << " °/yr\n"
      << std::setprecision(1);
  const std::pair<const char*, std::pair<double, double>> rows[] = {
      {"H", {e.h_nt, e.h_rate_nt_per_yr}}, {"X (north)", {e.x_nt, e.x_rate_nt_per_yr}},
      {"Y (east)", {e.y_nt, e.y_rate_nt_per_yr}}, {"Z (down)", {e.z_nt, e.z_rate_nt_per_yr}},
      {"F", {e.f_nt, e.f_rate_nt_per_yr}}};
  for (const auto& [name, v] : rows) {
    out << std::left << std::setw(13) << name << std::right << std::setw(10) << v.first << " nT  "
        << std::setw(8) << v.second << " nT/yr\n";
  }
  return 0;
}

}  // namespace plans::plansctl
