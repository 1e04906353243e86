// The HTTP side of the waypoints, the route and the steering (api/README.md, "Waypoints, route and
// steering"): bodies in and documents out through api/waypoints.hpp, rows through the Steering's
// WaypointStore.
#include <cctype>
#include <memory>

#include "api/endpoints.hpp"
#include "api/waypoints.hpp"
#include "daemon/plansd/steering.hpp"

namespace plans::plansd {
namespace {

using api::ApiError;
using api::ApiReply;
using api::ApiRequest;
using api::Json;

api::Waypoint to_api(const storage::WaypointRow& w) { return api::Waypoint(w.id, w.name, w.lat_deg, w.lon_deg); }

storage::WaypointRow to_row(const api::Waypoint& w, std::int64_t id) {
  storage::WaypointRow r;
  r.id = id;
  r.name = w.name;
  r.lat_deg = w.lat_deg;
  r.lon_deg = w.lon_deg;
  return r;
}

std::vector<api::Waypoint> to_api(const std::vector<storage::WaypointRow>& rows) {
  std::vector<api::Waypoint> out;
  for (const auto& r : rows) out.push_back(to_api(r));
  return out;
}

// The {id} of the path: a positive integer, else no such waypoint.
std::int64_t waypoint_id(const ApiRequest& request) {
  for (const auto& [key, value] : request.path_params) {
    if (key != "id") continue;
    std::int64_t id = 0;
    bool digits = !value.empty() && value.size() <= 18;
    for (char c : value) digits = digits && std::isdigit(static_cast<unsigned char>(c));
    if (digits) id = std::stoll(value);
    if (id < 1) throw ApiError(404, "no waypoint '" + value + "' (ids are positive integers)");
    return id;
  }
  throw ApiError(500, "the path has no {id}");
}

// A database that cannot be read or written now is the daemon's problem, and may pass: 503.
template <class F>
api::Handler guarded(F f) {
  return [f = std::move(f)](const ApiRequest& request) -> ApiReply {
    try {
      return f(request);
    } catch (const storage::StorageError& e) {
      throw ApiError(503, std::string("the database: ") + e.what());
    }
  };
}

api::Route route_of(storage::WaypointStore& store) {
  api::Route r;
  if (const auto row = store.route()) {
    r.waypoint_ids = row->waypoint_ids;
    r.active_leg = row->active_leg;
    r.arrival_radius_m = row->arrival_radius_m;
  }
  return r;
}

// The import's Content-Type: GPX is XML, and clients send it as any of the three.
void check_gpx_type(const ApiRequest& request) {
  std::string type;
  for (char c : request.content_type.substr(0, request.content_type.find(';'))) {
    if (c != ' ' && c != '\t') type += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (type != "application/gpx+xml" && type != "application/xml" && type != "text/xml") {
    throw ApiError(415, "the body must be GPX with Content-Type application/gpx+xml, application/xml or text/xml (got " +
                            (request.content_type.empty() ? std::string("none") : "'" + request.content_type + "'") + ")");
  }
}

}  // namespace

void add_waypoint_endpoints(api::ApiServer& server, OperatorContext& context) {
  // Held by the handlers, so it lives as long as the server's endpoints; it keeps references to
  // what run_live owns, never to the context itself.
  auto steering = std::make_shared<Steering>(context.config, context.publisher, context.stream, context.storage,
                                             context.log);
  storage::WaypointStore& store = steering->store();

  server.add({"/api/v1/waypoints",
              {{"GET", guarded([steering, &store](const ApiRequest&) { return ApiReply(200, api::waypoints_json(to_api(store.list()))); })},
               {"POST", guarded([steering, &store](const ApiRequest& request) {
                  const api::Waypoint w = api::waypoint_from_json(api::json_body(request));
                  return ApiReply(201, api::waypoint_json(to_api(store.add({to_row(w, 0)}).front())));
                })}}});

  server.add({"/api/v1/waypoints/{id}",
              {{"GET", guarded([steering, &store](const ApiRequest& request) {
                  const auto id = waypoint_id(request);
                  const auto w = store.find(id);
                  if (!w) throw ApiError(404, "no waypoint " + std::to_string(id));
                  return ApiReply(200, api::waypoint_json(to_api(*w)));
                })},
               {"PUT", guarded([steering, &store](const ApiRequest& request) {
                  const auto id = waypoint_id(request);
                  const auto row = to_row(api::waypoint_from_json(api::json_body(request)), id);
                  if (!store.update(row)) throw ApiError(404, "no waypoint " + std::to_string(id));
                  return ApiReply(200, api::waypoint_json(to_api(row)));
                })},
               {"DELETE", guarded([steering, &store](const ApiRequest& request) {
                  const auto id = waypoint_id(request);
                  switch (store.remove(id)) {
                    case storage::WaypointStore::Removal::removed: break;
                    case storage::WaypointStore::Removal::not_found:
                      throw ApiError(404, "no waypoint " + std::to_string(id));
                    case storage::WaypointStore::Removal::in_route: {
                      const api::Route r = route_of(store);
                      throw ApiError(409, "waypoint " + std::to_string(id) + " is in the route " +
                                              api::route_json(r)["waypoints"].dump() +
                                              ": change the route first (PUT /api/v1/route)");
                    }
                  }
                  return ApiReply(200, Json{{"id", id}, {"deleted", true}});
                })}}});

  server.add({"/api/v1/route",
              {{"GET", guarded([steering, &store](const ApiRequest&) { return ApiReply(200, api::route_json(route_of(store))); })},
               {"PUT", guarded([steering, &store](const ApiRequest& request) {
                  const api::Route r = api::route_from_json(api::json_body(request));
                  try {
                    store.set_route(storage::RouteRow{r.waypoint_ids, r.active_leg, r.arrival_radius_m});
                  } catch (const storage::UnknownWaypoint& e) {
                    std::size_t i = 0;
                    while (i < r.waypoint_ids.size() && r.waypoint_ids[i] != e.id()) ++i;
                    throw ApiError(400, "waypoints[" + std::to_string(i) + "]: no waypoint " + std::to_string(e.id()));
                  }
                  return ApiReply(200, api::route_json(route_of(store)));
                })}}});

  server.add({"/api/v1/steer", {{"GET", guarded([steering](const ApiRequest&) { return ApiReply(200, steering->steer_now()); })}}});

  api::Endpoint gpx{"/api/v1/waypoints.gpx",
                    {{"GET", guarded([steering, &store](const ApiRequest&) {
                        return ApiReply::text(api::waypoints_gpx(to_api(store.list())), "application/gpx+xml",
                                              "waypoints.gpx");
                      })},
                     {"POST", guarded([steering, &store](const ApiRequest& request) {
                        check_gpx_type(request);
                        std::vector<storage::WaypointRow> rows;
                        for (const auto& w : api::waypoints_from_gpx(request.body)) rows.push_back(to_row(w, 0));
                        return ApiReply(201, api::waypoints_json(to_api(store.add(rows))));  // one transaction
                      })}},
                    api::kMaxUploadBody};
  server.add(std::move(gpx));
  steering->start();
}

}  // namespace plans::plansd
