// The documents of the waypoint, route and steering endpoints (api/README.md, "Waypoints, route
// and steering"), and the GPX 1.1 form of the waypoints. Pure functions: no I/O, no storage. A bad
// body throws ApiError 400 naming the key (api/endpoints.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "api/endpoints.hpp"
#include "api/json.hpp"
#include "filter/steer.hpp"

namespace plans::api {

struct Waypoint {
  Waypoint() = default;
  Waypoint(std::int64_t id_, std::string name_, double lat, double lon)
      : id(id_), name(std::move(name_)), lat_deg(lat), lon_deg(lon) {}
  std::int64_t id = 0;  // 0 until stored
  std::string name;     // 1..256 bytes
  double lat_deg = 0;   // WGS84, [-90, 90]
  double lon_deg = 0;   // [-180, 180)
};

inline constexpr std::size_t kMaxWaypointName = 256;

// A POST or PUT /waypoints body: "name" and exactly one position form, {"lat_deg", "lon_deg"},
// {"mgrs"}, {"utm": {"zone", "hemisphere", "easting_m", "northing_m"}} or {"ups": {"hemisphere",
// "easting_m", "northing_m"}}. The answer's id is 0.
Waypoint waypoint_from_json(const Json& body);
// {"id", "name", "lat_deg", "lon_deg", "utm" | "ups", "mgrs"}: every form, UPS beyond 84°N/80°S.
Json waypoint_json(const Waypoint& w);
// {"waypoints": [...]}, and "count".
Json waypoints_json(const std::vector<Waypoint>& list);

struct Route {
  std::vector<std::int64_t> waypoint_ids;  // in order; empty: no route
  int active_leg = 0;                      // leg i: waypoint_ids[i] → [i + 1]; = legs: done
  double arrival_radius_m = kDefaultArrivalRadiusM;
  // 50 m: a few times a land vehicle's position error after a long dead-reckoned stretch, and
  // inside any turn it could take at a track junction.
  static constexpr double kDefaultArrivalRadiusM = 50.0;
  int legs() const { return waypoint_ids.empty() ? 0 : static_cast<int>(waypoint_ids.size()) - 1; }
};
// A PUT /route body: "waypoints" [ids] (none: no route; else at least two, no id twice in a row),
// "active_leg" (default 0, 0..legs), "arrival_radius_m" (default 50, (0, 100 000]).
Route route_from_json(const Json& body);
// {"waypoints", "active_leg", "arrival_radius_m"}; additions: "legs", "done".
Json route_json(const Route& r);

// GET /steer on the active leg: {"leg": {"index", "from", "to"}, "distance_m", "bearing_deg",
// "desired_heading_deg", "course_deviation_deg" (null without a heading), "cross_track_m", "eta_s"
// (null when too slow), "bow_tie": {"steer", "level"}}; additions: "along_track_m", "leg_length_m",
// "arrival_radius_m", "time" (of the solution, null before UTC).
Json steer_json(int leg, const Waypoint& from, const Waypoint& to, const steer::Guidance& g, double arrival_radius_m,
                const Json& time);
// {"leg": null}: no route, or its end reached.
Json no_leg_json();

// GPX 1.1 with one <wpt lat lon><name/></wpt> per waypoint.
std::string waypoints_gpx(const std::vector<Waypoint>& list);
// The <wpt> elements of a GPX document (1.0 or 1.1; routes and tracks are not waypoints and are
// left out), names kept; a wpt without a name is called "WPT n" (its place in the file, from 1).
// A malformed document, no <gpx> element, no <wpt>, or a wpt whose lat/lon is missing or out of
// range: ApiError 400 saying which line or which wpt.
std::vector<Waypoint> waypoints_from_gpx(const std::string& document);

}  // namespace plans::api
