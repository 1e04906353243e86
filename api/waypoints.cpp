#include "api/waypoints.hpp"

#include <cpl_error.h>
#include <cpl_minixml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "api/export.hpp"
#include "filter/gridref.hpp"

namespace plans::api {
namespace {

// Longitude into [-180, 180): 180 and -180 are one meridian, stored one way.
double lon_pm180(double lon_deg) {
  double d = std::fmod(lon_deg, 360.0);
  if (d < -180.0) d += 360.0;
  if (d >= 180.0) d -= 360.0;
  return d;
}

// Grid coordinates back to geodetic, a 400 naming the object when they are outside the zone.
gridref::LatLon from_grid_or_400(const std::string& where, int zone, bool northern, double e, double n) {
  try {
    return gridref::from_grid(zone, northern, e, n);
  } catch (const std::invalid_argument& x) {
    bad_request(where + ": " + x.what());
  }
}

gridref::LatLon grid_form(Fields& body, const std::string& key, bool ups) {
  Fields g(body.object(key), key);
  const int zone = ups ? 0 : static_cast<int>(g.integer("zone", 1, 60));
  const bool northern = g.choice("hemisphere", {"N", "S"}) == "N";
  const double e = g.number("easting_m", 0, 1e7);
  const double n = g.number("northing_m", 0, 1e7);
  g.done();
  return from_grid_or_400(key, zone, northern, e, n);
}

struct XmlFree {
  void operator()(CPLXMLNode* n) const { CPLDestroyXMLNode(n); }
};

double gpx_coordinate(const CPLXMLNode* wpt, const char* key, double limit, const std::string& which) {
  const char* text = CPLGetXMLValue(wpt, key, nullptr);
  if (text == nullptr) bad_request(which + ": no " + key + " attribute");
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  while (end != nullptr && (*end == ' ' || *end == '\t' || *end == '\n' || *end == '\r')) ++end;
  if (end == text || end == nullptr || *end != '\0' || !std::isfinite(v)) {
    bad_request(which + ": " + key + " \"" + text + "\" is not a number");
  }
  if (v < -limit || v > limit) {
    bad_request(which + ": " + key + " " + text + " is outside -" + std::to_string(static_cast<int>(limit)) + ".." +
                std::to_string(static_cast<int>(limit)));
  }
  return v;
}

// CPL mini-XML counts lines from 0 ("Line 0: ..." is the first line): as people and editors count.
std::string with_line_from_1(const std::string& message) {
  if (message.rfind("Line ", 0) != 0) return message;
  char* end = nullptr;
  const long line = std::strtol(message.c_str() + 5, &end, 10);
  if (end == message.c_str() + 5) return message;
  return "line " + std::to_string(line + 1) + std::string(end);
}

}  // namespace

Waypoint waypoint_from_json(const Json& body) {
  Fields f(body);
  Waypoint w;
  w.name = f.string("name", kMaxWaypointName);
  if (w.name.empty()) bad_request("name must not be empty");
  std::vector<std::string> given;
  if (f.has("lat_deg") || f.has("lon_deg")) given.emplace_back("lat_deg/lon_deg");
  for (const char* key : {"mgrs", "utm", "ups"}) {
    if (f.has(key)) given.emplace_back(key);
  }
  if (given.size() != 1) {
    std::string list;
    for (const auto& g : given) list += (list.empty() ? "" : ", ") + g;
    bad_request("give the position in exactly one form: lat_deg and lon_deg, mgrs, utm or ups (" +
                (given.empty() ? std::string("none given") : "got " + list) + ")");
  }
  gridref::LatLon p;
  if (given[0] == "lat_deg/lon_deg") {
    p.lat_deg = f.number("lat_deg", -90, 90);
    p.lon_deg = f.number("lon_deg", -180, 180);
  } else if (given[0] == "mgrs") {
    const std::string mgrs = f.string("mgrs", 64);
    try {
      p = gridref::from_mgrs(mgrs);
    } catch (const std::invalid_argument& e) {
      bad_request(std::string("mgrs: ") + e.what());
    }
  } else {
    p = grid_form(f, given[0], given[0] == "ups");
  }
  f.done();
  w.lat_deg = p.lat_deg;
  w.lon_deg = lon_pm180(p.lon_deg);
  return w;
}

Json waypoint_json(const Waypoint& w) {
  Json j;
  j["id"] = w.id;
  j["name"] = w.name;
  j["lat_deg"] = w.lat_deg;
  j["lon_deg"] = w.lon_deg;
  add_grid_forms(j, w.lat_deg, w.lon_deg);
  return j;
}

Json waypoints_json(const std::vector<Waypoint>& list) {
  Json all = Json::array();
  for (const auto& w : list) all.push_back(waypoint_json(w));
  return Json{{"waypoints", std::move(all)}, {"count", list.size()}};
}

Route route_from_json(const Json& body) {
  Fields f(body);
  Route r;
  const Json& ids = f.array("waypoints");
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::string where = "waypoints[" + std::to_string(i) + "]";
    if (!ids[i].is_number_integer() || ids[i].get<long long>() < 1) {
      bad_request(where + " must be a waypoint id (a positive integer), not " + ids[i].dump());
    }
    r.waypoint_ids.push_back(ids[i].get<std::int64_t>());
    if (i > 0 && r.waypoint_ids[i] == r.waypoint_ids[i - 1]) {
      bad_request(where + ": waypoint " + std::to_string(r.waypoint_ids[i]) + " twice in a row makes a leg of no length");
    }
  }
  if (r.waypoint_ids.size() == 1) bad_request("waypoints: a route needs at least two waypoints (or [] for none)");
  r.active_leg = static_cast<int>(f.optional_integer("active_leg", 0, std::max(r.legs(), 0)).value_or(0));
  r.arrival_radius_m = f.optional_number("arrival_radius_m", 0.1, 100000.0).value_or(Route::kDefaultArrivalRadiusM);
  f.done();
  return r;
}

Json route_json(const Route& r) {
  Json j;
  j["waypoints"] = r.waypoint_ids;
  j["active_leg"] = r.active_leg;
  j["arrival_radius_m"] = r.arrival_radius_m;
  j["legs"] = r.legs();
  j["done"] = !r.waypoint_ids.empty() && r.active_leg >= r.legs();
  return j;
}

Json steer_json(int leg, const Waypoint& from, const Waypoint& to, const steer::Guidance& g, double arrival_radius_m,
                const Json& time) {
  Json j;
  j["leg"] = Json{{"index", leg}, {"from", waypoint_json(from)}, {"to", waypoint_json(to)}};
  j["distance_m"] = g.distance_m;
  j["bearing_deg"] = g.bearing_deg;
  j["desired_heading_deg"] = g.desired_heading_deg;
  j["course_deviation_deg"] = std::isfinite(g.course_deviation_deg) ? Json(g.course_deviation_deg) : Json(nullptr);
  j["cross_track_m"] = g.cross_track_m;
  j["eta_s"] = g.eta_s ? Json(*g.eta_s) : Json(nullptr);
  j["bow_tie"] = Json{{"steer", steer::name(g.bow_tie.steer)}, {"level", g.bow_tie.level}};
  j["along_track_m"] = g.along_track_m;
  j["leg_length_m"] = g.leg_length_m;
  j["arrival_radius_m"] = arrival_radius_m;
  j["time"] = time;
  return j;
}

Json no_leg_json() { return Json{{"leg", nullptr}}; }

std::string waypoints_gpx(const std::vector<Waypoint>& list) {
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<gpx version=\"1.1\" creator=\"plansd\" xmlns=\"http://www.topografix.com/GPX/1/1\" "
      "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
      "xsi:schemaLocation=\"http://www.topografix.com/GPX/1/1 http://www.topografix.com/GPX/1/1/gpx.xsd\">\n";
  char buf[96];
  for (const auto& w : list) {
    // 1e-9° is 0.1 mm: the stored double, for any use a GPX reader has.
    std::snprintf(buf, sizeof buf, "  <wpt lat=\"%.9f\" lon=\"%.9f\">", w.lat_deg, w.lon_deg);
    out += buf;
    out += "<name>" + xml_escape(w.name) + "</name></wpt>\n";
  }
  out += "</gpx>\n";
  return out;
}

std::vector<Waypoint> waypoints_from_gpx(const std::string& document) {
  // GDAL reports a parse error through its error state (per thread), not an exception.
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
  std::unique_ptr<CPLXMLNode, XmlFree> root(CPLParseXMLString(document.c_str()));
  const std::string error = CPLGetLastErrorType() != CE_None ? with_line_from_1(CPLGetLastErrorMsg()) : "";
  CPLPopErrorHandler();
  if (!root) bad_request("the GPX file is not well-formed XML: " + (error.empty() ? std::string("empty") : error));
  CPLStripXMLNamespace(root.get(), nullptr, TRUE);
  const CPLXMLNode* gpx = CPLGetXMLNode(root.get(), "=gpx");
  if (gpx == nullptr) bad_request("not a GPX file: no <gpx> element at the top");
  std::vector<Waypoint> out;
  for (const CPLXMLNode* n = gpx->psChild; n != nullptr; n = n->psNext) {
    if (n->eType != CXT_Element || std::string_view(n->pszValue) != "wpt") continue;
    const std::string which = "wpt " + std::to_string(out.size() + 1);
    Waypoint w;
    w.lat_deg = gpx_coordinate(n, "lat", 90, which);
    w.lon_deg = lon_pm180(gpx_coordinate(n, "lon", 180, which));
    std::string name = CPLGetXMLValue(n, "name", "");
    if (name.size() > kMaxWaypointName) {
      bad_request(which + ": the name is " + std::to_string(name.size()) + " bytes long, more than " +
                  std::to_string(kMaxWaypointName));
    }
    w.name = name.empty() ? "WPT " + std::to_string(out.size() + 1) : std::move(name);
    out.push_back(std::move(w));
  }
  if (out.empty()) bad_request("the GPX file has no <wpt> elements (routes and tracks are not imported)");
  return out;
}

}  // namespace plans::api
