#include "daemon/plansd/steering.hpp"

#include <cmath>
#include <condition_variable>
#include <cstdio>

#include "api/endpoints.hpp"
#include "api/server.hpp"
#include "api/time.hpp"
#include "api/waypoints.hpp"
#include "daemon/plansd/persistence.hpp"
#include "filter/geodesy.hpp"

namespace plans::plansd {
namespace {

api::Waypoint to_api(const storage::WaypointRow& w) { return api::Waypoint(w.id, w.name, w.lat_deg, w.lon_deg); }

steer::GeoPoint point(const storage::WaypointRow& w) { return steer::GeoPoint(w.lat_deg, w.lon_deg); }

// A waypoint of the route: remove() refuses to delete one, so a miss is a database edited by hand.
storage::WaypointRow route_point(storage::WaypointStore& store, std::int64_t id) {
  auto w = store.find(id);
  if (!w) throw api::ApiError(500, "the route names waypoint " + std::to_string(id) + ", which is not stored");
  return *w;
}

}  // namespace

Steering::Steering(const config::DaemonConfig& config, const bus::SnapshotPublisher& publisher, api::StreamHub& stream,
                   Persistence& events, daemon::Logger& log)
    : store_(config.storage.database, std::chrono::seconds(5), false), publisher_(publisher), stream_(stream), events_(events), log_(log) {}

Steering::~Steering() {
  if (thread_.joinable()) {
    thread_.request_stop();
    thread_.join();
  }
}

void Steering::start() {
  thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
}

std::optional<Steering::Fix> Steering::solution() const {
  const auto s = publisher_.latest();
  if (!s || !s->initialised) return std::nullopt;
  const nav::Solution& sol = s->solution;
  const double lat = sol.position.lat_rad / geodesy::deg, lon = sol.position.lon_rad / geodesy::deg;
  if (!std::isfinite(lat) || !std::isfinite(lon) || std::abs(lat) > 90) return std::nullopt;
  Fix f;
  f.at = steer::GeoPoint(lat, std::remainder(lon, 360.0));
  f.heading_deg = s->navigator.heading_initialised && std::isfinite(sol.heading_rad)
                      ? steer::wrap_0_360(sol.heading_rad / geodesy::deg)
                      : NAN;
  f.speed_mps = sol.speed_mps;
  f.utc = s->time;
  f.time = s->time ? api::Json(api::format_utc(*s->time)) : api::Json(nullptr);
  return f;
}

void Steering::arrived(int leg, int legs, const storage::WaypointRow& to, steer::Arrival how, double distance_m,
                       const Fix& fix) {
  char where[96];
  std::snprintf(where, sizeof where, "%.1f m from it", distance_m);
  std::string detail = "arrived at waypoint " + std::to_string(to.id) + " \"" + to.name + "\", the end of leg " +
                       std::to_string(leg) + " of " + std::to_string(legs) + " (" +
                       (how == steer::Arrival::radius ? "inside the arrival radius, " : "past the bisector, ") + where +
                       "); " + (leg + 1 < legs ? "now leg " + std::to_string(leg + 1) : std::string("the route is done"));
  log_.notice("waypoint_arrival: " + detail);
  events_.note(storage::EventKind::waypoint_arrival, detail, fix.utc);
  api::publish_event(stream_, fix.utc, "waypoint_arrival", detail);
}

api::Json Steering::steer_now() {
  const auto fix = solution();
  if (!fix) throw api::ApiError(503, "no solution yet: the filter has no start position (see /api/v1/health)");
  const std::lock_guard lock(mutex_);
  // Each pass either answers or records one arrival (or sees a new route): a route of n legs
  // needs at most n + 1 passes.
  for (int pass = 0; pass < 10000; ++pass) {
    const auto route = store_.route();
    if (!route) return api::no_leg_json();
    const int legs = static_cast<int>(route->waypoint_ids.size()) - 1;
    const int leg = route->active_leg;
    if (leg >= legs) return api::no_leg_json();
    const auto id = [&](int i) { return route->waypoint_ids[static_cast<std::size_t>(i)]; };
    const storage::WaypointRow from = route_point(store_, id(leg)), to = route_point(store_, id(leg + 1));
    std::optional<steer::GeoPoint> next;
    if (leg + 2 <= legs) next = point(route_point(store_, id(leg + 2)));
    const bool degenerate = steer::inverse(point(from), point(to)).distance_m < 1e-3;
    const steer::Arrival how = degenerate ? steer::Arrival::radius
                                          : steer::arrival(point(from), point(to), next, fix->at, route->arrival_radius_m);
    if (how == steer::Arrival::none) {
      const steer::Guidance g = steer::guide(point(from), point(to), fix->at, fix->heading_deg, fix->speed_mps);
      return api::steer_json(leg, to_api(from), to_api(to), g, route->arrival_radius_m, fix->time);
    }
    // Compare-and-set: when a PUT /route came in between, the next pass reads the new route.
    if (store_.advance(leg)) arrived(leg, legs, to, how, steer::inverse(fix->at, point(to)).distance_m, *fix);
  }
  throw api::ApiError(503, "the route kept changing while the steering was computed");
}

void Steering::run(std::stop_token stop) {
  std::mutex m;
  std::condition_variable_any cv;
  std::string last_error;
  while (!stop.stop_requested()) {
    try {
      const auto route = store_.route();
      if (route && route->active_leg < static_cast<int>(route->waypoint_ids.size()) - 1 && solution()) {
        const api::Json doc = steer_now();
        if (!doc["leg"].is_null()) stream_.publish("steer", doc);
      }
      last_error.clear();
    } catch (const std::exception& e) {
      if (last_error != e.what()) log_.warning(std::string("steering: ") + e.what());  // once, not every second
      last_error = e.what();
    }
    std::unique_lock lock(m);
    cv.wait_for(lock, stop, std::chrono::seconds(1), [] { return false; });
  }
}

}  // namespace plans::plansd
