// plansctl waypoint add|list|rm, route set, steer: the operator's route through the API
// (api/README.md, "Waypoints, route and steering"); writes carry the token of --token-file.
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/cli/args.hpp"
#include "tools/plansctl/client.hpp"
#include "tools/plansctl/commands.hpp"

namespace plans::plansctl {

using cli::Options;
using cli::UsageError;

const char* const waypoint_help = R"(usage: plansctl waypoint add NAME (--lat DEG --lon DEG | --mgrs REF |
                                       --zone Z --hemisphere N|S --easting M --northing M)
       plansctl waypoint list
       plansctl waypoint rm ID
  [--url URL] [--token-file FILE] [--json]

The waypoints stored by a running plansd (/api/v1/waypoints).
  add    stores a waypoint, given as latitude/longitude (WGS84, degrees), an MGRS reference, or UTM
         (--zone 1..60) / UPS (--zone 0) easting and northing in metres; prints it with its id
  list   every waypoint: id, name, latitude, longitude, MGRS
  rm     removes one (not while it is in the route: change the route first)
  --url URL          the API (default http://127.0.0.1:8947)
  --token-file FILE  the API token for writes (default /etc/plans/api-token)
  --json             the server's JSON document (id, name, lat_deg, lon_deg, utm or ups, mgrs)
Exit status 1 when plansd cannot be reached or refuses (the reason is printed).
)";

const char* const route_help = R"(usage: plansctl route set ID ID [ID ...] [--radius M] [--active-leg I]
       plansctl route set --clear
  [--url URL] [--token-file FILE] [--json]

Sets the route of a running plansd (PUT /api/v1/route): the waypoints by id, in order; leg i runs
from the i-th to the next. The active leg moves on when the vehicle comes within the arrival radius
(--radius, metres, default 50) of its end or passes the bisector of the turn there.
  --active-leg I     start on leg I (default 0)
  --clear            no route
  --url, --token-file, --json  as for plansctl waypoint
)";

const char* const steer_help = R"(usage: plansctl steer [--url URL] [--token-file FILE] [--json]

The heading to steer on the active leg (GET /api/v1/steer): the leg's waypoints, distance and
bearing to go, desired heading, course deviation (heading − desired), cross-track distance (+ right
of the track), ETA and the bow-tie indication (steer left/right, level 0..5).
  --json  the server's document (leg {index, from, to}, distance_m, bearing_deg, desired_heading_deg,
          course_deviation_deg, cross_track_m, eta_s, bow_tie {steer, level}, ...)
)";

namespace {

using Json = nlohmann::ordered_json;

ApiClient writer_from(const Options& opt) {
  ApiClient c(parse_api_url(opt.value("url").value_or(kDefaultApiUrl)));
  const std::string file = opt.value("token-file").value_or(kDefaultTokenFile);
  c.set_token(read_token(file), file);
  return c;
}

// Reads need the token only from an API off loopback: sent when --token-file is given.
ApiClient reader_from(const Options& opt) {
  if (opt.has("token-file")) return writer_from(opt);
  return ApiClient(parse_api_url(opt.value("url").value_or(kDefaultApiUrl)));
}

std::string fixed(const Json& j, const char* key, int decimals) {
  if (!j.contains(key) || !j[key].is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, j[key].get<double>());
  return buf;
}

void print_waypoint_row(const Json& w, std::ostream& out) {
  out << std::right << std::setw(6) << w.value("id", 0) << "  " << std::left << std::setw(24) << w.value("name", "")
      << std::right << std::setw(14) << fixed(w, "lat_deg", 7) << std::setw(14) << fixed(w, "lon_deg", 7) << "  "
      << w.value("mgrs", "-") << "\n";
}

void print_waypoints(const Json& list, std::ostream& out) {
  out << std::right << std::setw(6) << "id" << "  " << std::left << std::setw(24) << "name" << std::right
      << std::setw(14) << "lat_deg" << std::setw(14) << "lon_deg" << "  mgrs\n";
  for (const auto& w : list) print_waypoint_row(w, out);
}

Json waypoint_body(const Options& opt, const std::string& name) {
  Json body{{"name", name}};
  const bool latlon = opt.has("lat") || opt.has("lon"), mgrs = opt.has("mgrs"), grid = opt.has("zone");
  if (latlon + mgrs + grid != 1) throw UsageError("give the position one way: --lat/--lon, --mgrs or --zone/--hemisphere/--easting/--northing");
  if (latlon) {
    body["lat_deg"] = opt.number("lat", -90, 90);
    body["lon_deg"] = opt.number("lon", -180, 180);
  } else if (mgrs) {
    body["mgrs"] = *opt.value("mgrs");
  } else {
    const int zone = static_cast<int>(opt.number("zone", 0, 60));
    const std::string hemisphere = opt.value("hemisphere").value_or("");
    if (hemisphere != "N" && hemisphere != "S") throw UsageError("--hemisphere must be N or S");
    Json g{{"hemisphere", hemisphere}, {"easting_m", opt.number("easting", 0, 1e7)}, {"northing_m", opt.number("northing", 0, 1e7)}};
    if (zone > 0) g = Json{{"zone", zone}, {"hemisphere", hemisphere}, {"easting_m", g["easting_m"]}, {"northing_m", g["northing_m"]}};
    body[zone > 0 ? "utm" : "ups"] = std::move(g);
  }
  return body;
}

std::int64_t id_argument(const std::string& text) {
  const auto v = cli::parse_number(text);
  if (!v || *v < 1 || *v != static_cast<double>(static_cast<std::int64_t>(*v))) {
    throw UsageError("'" + text + "' is not a waypoint id (a positive integer)");
  }
  return static_cast<std::int64_t>(*v);
}

void print_steer(const Json& j, std::ostream& out) {
  if (j["leg"].is_null()) {
    out << "no active leg (no route, or its end was reached)\n";
    return;
  }
  const Json& leg = j["leg"];
  const Json& bow = j["bow_tie"];
  out << "leg        " << leg.value("index", 0) << ": " << leg["from"].value("name", "") << " -> "
      << leg["to"].value("name", "") << "\n"
      << "to go      " << fixed(j, "distance_m", 1) << " m, bearing " << fixed(j, "bearing_deg", 1) << "°\n"
      << "steer      " << fixed(j, "desired_heading_deg", 1) << "° (deviation " << fixed(j, "course_deviation_deg", 1)
      << "°), bow-tie " << bow.value("steer", "") << " " << bow.value("level", 0) << "\n"
      << "off track  " << fixed(j, "cross_track_m", 1) << " m (+ right)\n"
      << "ETA        " << (j["eta_s"].is_number() ? fixed(j, "eta_s", 0) + " s" : std::string("- (too slow to say)")) << "\n";
}

}  // namespace

int run_waypoint(std::span<const std::string> args, const cli::Io& io) {
  const Options opt(args, {"url", "token-file", "lat", "lon", "mgrs", "zone", "hemisphere", "easting", "northing"}, {"json"});
  const auto& pos = opt.positional();
  if (pos.empty()) throw UsageError("give add, list or rm");
  const bool json = opt.flag("json");
  if (pos[0] == "list") {
    opt.max_positional(1);
    const Json j = reader_from(opt).get("/api/v1/waypoints");
    json ? void(io.out << j.dump() << "\n") : print_waypoints(j["waypoints"], io.out);
    return 0;
  }
  if (pos[0] == "add") {
    if (pos.size() < 2) throw UsageError("waypoint add needs a NAME");
    opt.max_positional(2);
    const Json body = waypoint_body(opt, pos[1]);
    const Json j = writer_from(opt).send("POST", "/api/v1/waypoints", &body);
    json ? void(io.out << j.dump() << "\n") : print_waypoint_row(j, io.out);
    return 0;
  }
  if (pos[0] == "rm") {
    if (pos.size() < 2) throw UsageError("waypoint rm needs an ID");
    opt.max_positional(2);
    const Json j = writer_from(opt).send("DELETE", "/api/v1/waypoints/" + std::to_string(id_argument(pos[1])), nullptr);
    if (json) io.out << j.dump() << "\n";
    return 0;
  }
  throw UsageError("unknown waypoint command '" + pos[0] + "' (add, list, rm)");
}

int run_route(std::span<const std::string> args, const cli::Io& io) {
  const Options opt(args, {"url", "token-file", "radius", "active-leg"}, {"json", "clear"});
  const auto& pos = opt.positional();
  if (pos.empty() || pos[0] != "set") throw UsageError("give set");
  Json body{{"waypoints", Json::array()}};
  if (!opt.flag("clear")) {
    if (pos.size() < 3) throw UsageError("route set needs at least two waypoint ids (or --clear)");
    for (std::size_t i = 1; i < pos.size(); ++i) body["waypoints"].push_back(id_argument(pos[i]));
    if (const auto r = opt.optional_number("radius", 0.1, 100000)) body["arrival_radius_m"] = *r;
    if (const auto leg = opt.optional_number("active-leg", 0, 1e6)) body["active_leg"] = static_cast<int>(*leg);
  } else {
    opt.max_positional(1);
  }
  const Json j = writer_from(opt).send("PUT", "/api/v1/route", &body);
  if (opt.flag("json")) {
    io.out << j.dump() << "\n";
  } else {
    io.out << "route " << j["waypoints"].dump() << ", active leg " << j.value("active_leg", 0) << " of "
           << j.value("legs", 0) << ", arrival radius " << fixed(j, "arrival_radius_m", 1) << " m\n";
  }
  return 0;
}

int run_steer(std::span<const std::string> args, std::ostream& out) {
  const Options opt(args, {"url", "token-file"}, {"json"});
  opt.max_positional(0);
  const Json j = reader_from(opt).get("/api/v1/steer");
  if (opt.flag("json")) {
    out << j.dump() << "\n";
  } else {
    print_steer(j, out);
  }
  return 0;
}

}  // namespace plans::plansctl
