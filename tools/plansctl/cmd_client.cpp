// plansctl status / position: the API client commands (track, fixes, events: cmd_records.cpp).
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/time.hpp"
#include "tools/cli/args.hpp"
#include "tools/plansctl/client.hpp"
#include "tools/plansctl/commands.hpp"

namespace plans::plansctl {

using cli::Options;
using cli::UsageError;

const char* const status_help = R"(usage: plansctl status [--url URL] [--json]

The health of a running plansd (GET /api/v1/health): overall status, the reasons when it is not ok,
and per sensor the age of its last good input, its rate and its frame and error counts.
  --url URL   the API, http://HOST[:PORT][/PREFIX] (default http://127.0.0.1:8947)
  --json      print the server's JSON document (keys: status, sensors {odometer, gyro, fluxvalve,
              mag3, attitude, baro, receiver: {last_age_s, rate_hz, frames, errors}}, problems, bus,
              fusion, inputs, gyro_mode, ...)
Exit status, like systemctl is-active, so scripts can test it: 0 ok, 3 degraded, 4 fault (the
document is printed in every case); 1 when the daemon cannot be reached or answers with an error,
2 bad usage.
)";

const char* const position_help = R"(usage: plansctl position [--url URL] [--json]

The current fused position of a running plansd (GET /api/v1/position): time, latitude/longitude,
UTM (or UPS beyond 84°N / 80°S) and MGRS, heading, speed and their 1σ.
  --url URL   the API, http://HOST[:PORT][/PREFIX] (default http://127.0.0.1:8947)
  --json      print the server's JSON document (keys: time, lat_deg, lon_deg, height_m, heading_deg,
              speed_mps, speed_kmh, sigma {north_m, east_m, height_m, heading_deg}, utm {zone,
              hemisphere, easting_m, northing_m} or ups {hemisphere, easting_m, northing_m}, mgrs,
              gyro_mode, status, last_fix_age_s)
Exit status 1 when the daemon cannot be reached or has no solution yet.
)";

namespace {

using Json = nlohmann::ordered_json;
constexpr int kExitDegraded = 3, kExitFault = 4;  // plansctl status

ApiClient client_from(const Options& opt) {
  return ApiClient(parse_api_url(opt.value("url").value_or(kDefaultApiUrl)));
}

// A number of the document with `decimals` digits, or "-" when it is missing or null.
std::string num(const Json& j, const char* key, int decimals, const char* unit = "") {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f%s", decimals, j[key].get<double>(), unit);
  return buf;
}

std::string str(const Json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_string()) return "-";
  return j[key].get<std::string>();
}

// 65.123456°N
std::string hemi(const Json& j, const char* key, char pos, char neg) {
  if (!j.contains(key) || !j[key].is_number()) return "-";
  const double v = j[key].get<double>();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f°%c", v < 0 ? -v : v, v < 0 ? neg : pos);
  return buf;
}

void print_position(const Json& j, std::ostream& out) {
  out << "time       " << str(j, "time") << "\n"
      << "position   " << hemi(j, "lat_deg", 'N', 'S') << " " << hemi(j, "lon_deg", 'E', 'W')
      << ", height " << num(j, "height_m", 1, " m") << " above mean sea level\n";
  if (j.contains("utm")) {
    const Json& g = j["utm"];
    const bool north = str(g, "hemisphere") != "S";
    out << "UTM        zone " << num(g, "zone", 0) << (north ? " north" : " south") << "  E "
        << num(g, "easting_m", 2, " m") << "  N " << num(g, "northing_m", 2, " m") << "\n";
  } else if (j.contains("ups")) {
    const Json& g = j["ups"];
    out << "UPS        " << (str(g, "hemisphere") != "S" ? "north" : "south") << "  E "
        << num(g, "easting_m", 2, " m") << "  N " << num(g, "northing_m", 2, " m") << "\n";
  }
  if (j.contains("mgrs")) out << "MGRS       " << str(j, "mgrs") << "\n";
  const Json sigma = j.value("sigma", Json::object());
  out << "heading    " << num(j, "heading_deg", 2, "°") << " true  (1σ "
      << num(sigma, "heading_deg", 2, "°") << ")\n"
      << "speed      " << num(j, "speed_kmh", 1, " km/h") << "  (" << num(j, "speed_mps", 2, " m/s")
      << ")\n"
      << "1σ         north " << num(sigma, "north_m", 1, " m") << ", east "
      << num(sigma, "east_m", 1, " m") << ", height " << num(sigma, "height_m", 1, " m") << "\n"
      << "gyro       " << str(j, "gyro_mode") << "\n"
      << "status     " << str(j, "status") << "\n"
      << "last fix   "
      << (j.contains("last_fix_age_s") && j["last_fix_age_s"].is_number()
              ? num(j, "last_fix_age_s", 1, " s ago")
              : std::string("none"))
      << "\n";
}

void print_health(const Json& j, std::ostream& out) {
  out << "status     " << str(j, "status") << "\n";
  if (j.contains("problems") && j["problems"].is_array()) {
    for (const auto& p : j["problems"]) {
      if (p.is_string()) out << "problem    " << p.get<std::string>() << "\n";
    }
  }
  if (j.contains("gyro_mode")) out << "gyro       " << str(j, "gyro_mode") << "\n";
  out << "\n"
      << std::left << std::setw(11) << "sensor" << std::right << std::setw(12) << "last input"
      << std::setw(10) << "rate" << std::setw(12) << "frames" << std::setw(10) << "errors" << "\n";
  const Json sensors = j.value("sensors", Json::object());
  for (const auto& [name, h] : sensors.items()) {
    const bool heard = h.contains("last_age_s") && h["last_age_s"].is_number();
    out << std::left << std::setw(11) << name << std::right << std::setw(12)
        << (heard ? num(h, "last_age_s", 2, " s") : std::string("never")) << std::setw(10)
        << num(h, "rate_hz", 1, " Hz") << std::setw(12) << num(h, "frames", 0) << std::setw(10)
        << num(h, "errors", 0) << "\n";
  }
}

}  // namespace

int run_status(std::span<const std::string> args, std::ostream& out) {
  const Options opt(args, {"url"}, {"json"});
  opt.max_positional(0);
  const Json j = client_from(opt).get("/api/v1/health");
  if (opt.flag("json")) {
    out << j.dump() << "\n";
  } else {
    print_health(j, out);
  }
  const std::string status = str(j, "status");
  if (status == "ok") return 0;
  if (status == "degraded") return kExitDegraded;
  return kExitFault;  // "fault", or a status this plansctl does not know: not ok
}

int run_position(std::span<const std::string> args, std::ostream& out) {
  const Options opt(args, {"url"}, {"json"});
  opt.max_positional(0);
  const Json j = client_from(opt).get("/api/v1/position");
  if (opt.flag("json")) {
    out << j.dump() << "\n";
  } else {
    print_position(j, out);
  }
  return 0;
}

}  // namespace plans::plansctl
