#include "api/json.hpp"

#include <cmath>
#include <string>

#include "api/time.hpp"
#include "filter/geodesy.hpp"
#include "filter/gridref.hpp"

namespace plans::api {

namespace {

constexpr double kRadToDeg = 180.0 / geodesy::pi;

Json time_or_null(const std::optional<bus::UtcTime>& t) {
  return t ? Json(format_utc(*t)) : Json(nullptr);
}

Json number_or_null(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

// Longitude in degrees in [-180, 180).
double lon_deg_pm180(double lon_rad) {
  double d = geodesy::wrap_lon_rad(lon_rad) * kRadToDeg;
  if (d >= 180.0) d -= 360.0;  // π − ε can round to exactly 180
  return d;
}

}  // namespace

Json fix_json(const nav::FixReport& f, const std::optional<bus::UtcTime>& time) {
  return Json{{"time", time_or_null(time)},
              {"source", f.type == nav::Fusion::transit  ? "transit"
                         : f.type == nav::Fusion::manual ? "manual"
                                                         : "gnss"},
              {"lat_deg", f.lat_rad * kRadToDeg},
              {"lon_deg", lon_deg_pm180(f.lon_rad)},
              {"sigma_m", f.sigma_m},
              {"innovation_north_m", f.innovation_north_m},
              {"innovation_east_m", f.innovation_east_m},
              {"test_ratio", f.test_ratio},
              {"accepted", f.accepted},
              {"reason", f.reason},
              {"sequence", f.sequence}};
}

Json event_json(const std::optional<bus::UtcTime>& time, std::string_view kind, std::string_view detail) {
  Json j;
  j["time"] = time_or_null(time);
  j["kind"] = kind;
  j["detail"] = detail;
  return j;
}

void add_grid_forms(Json& j, double lat_deg, double lon_deg) {
  if (!std::isfinite(lat_deg) || !std::isfinite(lon_deg) || std::abs(lat_deg) > 90.0) return;
  const gridref::GridPosition g = gridref::to_grid(lat_deg, lon_deg);
  Json grid;
  if (!g.ups) grid["zone"] = g.zone;
  grid["hemisphere"] = g.northern ? "N" : "S";  // not "35N", which would read as an MGRS band
  grid["easting_m"] = g.easting_m;
  grid["northing_m"] = g.northing_m;
  j[g.ups ? "ups" : "utm"] = std::move(grid);
  j["mgrs"] = g.mgrs;
}

double heading_deg_0_360(double heading_rad) {
  double d = std::fmod(heading_rad * kRadToDeg, 360.0);
  if (d < 0) d += 360.0;
  if (d >= 360.0) d = 0.0;  // −ε + 360 rounds to 360
  return d;
}

Json position_json(const bus::Snapshot& s) {
  const nav::Solution& sol = s.solution;
  const double lat_deg = sol.position.lat_rad * kRadToDeg;
  const double lon_deg = std::isfinite(sol.position.lon_rad) ? lon_deg_pm180(sol.position.lon_rad)
                                                             : sol.position.lon_rad;
  Json j;
  j["time"] = time_or_null(s.time);
  j["lat_deg"] = lat_deg;
  j["lon_deg"] = lon_deg;
  j["height_m"] = sol.position.height_m;
  j["heading_deg"] = heading_deg_0_360(sol.heading_rad);
  j["speed_mps"] = sol.speed_mps;
  j["speed_kmh"] = sol.speed_mps * 3.6;
  j["vn_mps"] = sol.vn_mps;
  j["ve_mps"] = sol.ve_mps;
  j["sigma"] = {{"north_m", sol.sigma_north_m},
                {"east_m", sol.sigma_east_m},
                {"height_m", sol.sigma_height_m},
                {"heading_deg", sol.sigma_heading_rad * kRadToDeg}};
  // A diverged (non-finite) solution still reports its status; it just has no grid reference.
  add_grid_forms(j, lat_deg, lon_deg);
  j["gyro_mode"] = name(s.gyro_mode);
  j["status"] = bus::name(s.health);
  j["last_fix_age_s"] = number_or_null(s.last_fix_age_s);
  return j;
}

Json state_json(const bus::Snapshot& s) {
  Json j;
  j["time"] = time_or_null(s.time);
  j["bus_time_s"] = s.bus_time_s;
  Json states = Json::array();
  for (const char* n : bus::kStateNames) states.push_back(n);
  j["states"] = std::move(states);
  Json x = Json::array();
  for (int i = 0; i < 8; ++i) x.push_back(s.x(i));
  j["x"] = std::move(x);
  Json p = Json::array();
  for (int r = 0; r < 8; ++r) {
    Json row = Json::array();
    for (int c = 0; c < 8; ++c) row.push_back(s.P(r, c));
    p.push_back(std::move(row));
  }
  j["P"] = std::move(p);
  j["gyro_mode"] = name(s.gyro_mode);
  return j;
}

Json replay_json(const bus::ReplayStatus& r) {
  Json files = Json::object();
  std::uint64_t refused = 0;
  for (const auto& [file, f] : r.files) {
    files[file] = {{"lines", f.lines},
                   {"refused", f.refused},
                   {"refused_total", f.refused_total()},
                   {"rejected", f.rejected},
                   {"rejected_total", f.rejected_total()}};
    refused += f.refused_total();
  }
  return {{"dir", r.dir}, {"pace", r.pace}, {"finished", r.finished}, {"session_s", r.session_s},
          {"refused_total", refused}, {"files", std::move(files)}};
}

Json health_json(const bus::Snapshot& s) {
  const nav::NavigatorStatus& nav = s.navigator;
  Json j;
  j["status"] = bus::name(s.health);
  j["time"] = time_or_null(s.time);
  j["problems"] = s.problems;
  j["start"] = s.start;
  j["storage"] = s.storage;
  Json sensors;
  for (int i = 0; i < bus::kSensorIds; ++i) {
    const bus::SensorHealth& h = s.sensors[static_cast<std::size_t>(i)];
    sensors[std::string(bus::name(static_cast<bus::SensorId>(i)))] = {
        {"last_age_s", number_or_null(h.last_age_s)},
        {"rate_hz", h.rate_hz},
        {"frames", h.frames},
        {"errors", h.errors}};
  }
  j["sensors"] = std::move(sensors);
  auto link = [](const bus::LinkHealth& l) {
    return Json{{"state", l.state}, {"connects", l.connects}, {"losses", l.losses},
                {"kernel_drops", l.kernel_drops}, {"write_drops", l.write_drops}};
  };
  auto output = [](const bus::OutputHealth& o) {
    return Json{{"state", o.state},           {"port", o.port},   {"clients", o.clients},
                {"connections", o.connections}, {"messages_sent", o.messages_sent},
                {"drops", o.drops},           {"refused", o.refused}};
  };
  j["links"] = {{"can", link(s.links.can)},
                {"receiver", link(s.links.receiver)},
                {"gpsd_out", output(s.links.gpsd_out)},
                {"nmea_out", output(s.links.nmea_out)}};
  j["bus"] = {{"delivered", s.bus.delivered},
              {"overflow", s.bus.overflow},
              {"reordered", s.bus.reordered},
              {"late", s.bus.late}};
  Json fusion;
  for (int i = 0; i < nav::kFusionTypes; ++i) {
    const nav::FusionStatus& f = nav.fusion[static_cast<std::size_t>(i)];
    fusion[std::string(nav::name(static_cast<nav::Fusion>(i)))] = {
        {"accepted", f.accepted},
        {"rejected", f.rejected},
        {"last_innovation", f.last_innovation},
        {"last_test_ratio", f.last_test_ratio}};
  }
  j["fusion"] = std::move(fusion);
  Json inputs;
  for (int i = 0; i < nav::kSensors; ++i) {
    const nav::SensorStatus& in = nav.sensors[static_cast<std::size_t>(i)];
    inputs[std::string(nav::name(static_cast<nav::Sensor>(i)))] = {
        {"last_s", number_or_null(in.last_s)}, {"stale", in.stale}};
  }
  j["inputs"] = std::move(inputs);
  j["gyro_mode"] = name(s.gyro_mode);
  j["gyro_settled"] = nav.gyro_settled;
  j["heading_initialised"] = nav.heading_initialised;
  j["dg_fallback"] = nav.dg_fallback;
  j["magnetic_deweighted"] = nav.magnetic_deweighted;
  j["odometer_invalid"] = nav.odometer_invalid;
  j["no_map"] = nav.no_map;
  j["dg_resets"] = nav.dg_resets;
  if (s.replay) j["replay"] = replay_json(*s.replay);
  return j;
}

Json track_point_json(const TrackPoint& p) {
  return {{"time", format_utc(p.time)},
          {"lat_deg", p.lat_deg},
          {"lon_deg", p.lon_deg},
          {"height_m", p.height_m},
          {"heading_deg", p.heading_deg},
          {"speed_mps", p.speed_mps},
          {"sigma_north_m", p.sigma_north_m},
          {"sigma_east_m", p.sigma_east_m}};
}

Json track_json(const TrackPage& page) {
  Json points = Json::array();
  for (const TrackPoint& p : page.points) points.push_back(track_point_json(p));
  Json j;
  j["points"] = std::move(points);
  j["count"] = page.points.size();
  // Microseconds: the next page must start exactly at the first point not returned.
  if (page.next_since) j["next_since"] = format_utc(*page.next_since, 6);
  return j;
}

namespace {

Json finite_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

template <typename Record, typename One>
Json page_json(const char* key, const RecordPage<Record>& page, One one) {
  Json items = Json::array();
  for (const Record& r : page.items) items.push_back(one(r));
  Json j;
  j[key] = std::move(items);
  j["count"] = page.items.size();
  if (page.next_since) j["next_since"] = format_utc(*page.next_since, 6);
  return j;
}

}  // namespace

Json fix_json(const FixRecord& f) {
  return {{"time", format_utc(f.time)},
          {"source", f.source},
          {"lat_deg", f.lat_deg},
          {"lon_deg", f.lon_deg},
          {"sigma_m", finite_or_null(f.sigma_m)},
          {"innovation_north_m", finite_or_null(f.innovation_north_m)},
          {"innovation_east_m", finite_or_null(f.innovation_east_m)},
          {"test_ratio", finite_or_null(f.test_ratio)},
          {"accepted", f.accepted},
          {"reason", f.reason}};
}

Json event_json(const EventRecord& e) {
  return {{"time", format_utc(e.time)}, {"kind", e.kind}, {"detail", e.detail}};
}

Json fixes_json(const FixPage& page) {
  return page_json("fixes", page, [](const FixRecord& f) { return fix_json(f); });
}
Json events_json(const EventPage& page) {
  return page_json("events", page, [](const EventRecord& e) { return event_json(e); });
}

Json error_json(std::string_view message) {
  Json j;
  j["error"] = message;
  return j;
}

}  // namespace plans::api
