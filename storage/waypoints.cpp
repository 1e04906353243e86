#include "storage/waypoints.hpp"

#include <cerrno>

#include "storage/file_id.hpp"
#include "storage/schema.hpp"

namespace plans::storage {
namespace {

WaypointRow read_waypoint(const Statement& s) {
  WaypointRow w;
  w.id = s.column_int(0);
  w.name = s.column_text(1);
  w.lat_deg = s.column_real(2);
  w.lon_deg = s.column_real(3);
  return w;
}

constexpr std::string_view kColumns = "id, name, lat_deg, lon_deg";

bool exists(Database& db, std::int64_t id) {
  Statement s(db, "SELECT 1 FROM waypoints WHERE id = ?1");
  s.bind_int(1, id);
  return s.step();
}

}  // namespace

UnknownWaypoint::UnknownWaypoint(std::int64_t id)
    : std::invalid_argument("no waypoint " + std::to_string(id)), id_(id) {}

WaypointStore::WaypointStore(std::filesystem::path path, std::chrono::milliseconds busy_timeout, bool create)
    : path_(std::move(path)), busy_timeout_(busy_timeout) {
  if (!create) return;
  OpenOptions o;
  o.busy_timeout = busy_timeout;
  o.quick_check = false;
  open_or_create(path_, o);
}

Database WaypointStore::open() const {
  if (!file_id(path_)) {
    const int err = errno;
    throw StorageError("cannot open the database for the waypoints: the file is missing or unreachable", 0, err,
                       path_, "");
  }
  Database db = Database::open(path_, OpenMode::read_write, busy_timeout_);
  const int version = schema_version(db);
  if (version != kSchemaVersion) {
    throw StorageError("schema version " + std::to_string(version) + ", the waypoints need version " +
                           std::to_string(kSchemaVersion),
                       0, 0, path_, "PRAGMA user_version");
  }
  db.exec("PRAGMA foreign_keys = ON");  // route_points' reference, a backstop to remove()'s check
  return db;
}

std::vector<WaypointRow> WaypointStore::list() const {
  Database db = open();
  Statement s(db, "SELECT " + std::string(kColumns) + " FROM waypoints ORDER BY id");
  std::vector<WaypointRow> out;
  while (s.step()) out.push_back(read_waypoint(s));
  return out;
}

std::optional<WaypointRow> WaypointStore::find(std::int64_t id) const {
  Database db = open();
  Statement s(db, "SELECT " + std::string(kColumns) + " FROM waypoints WHERE id = ?1");
  s.bind_int(1, id);
  if (!s.step()) return std::nullopt;
  return read_waypoint(s);
}

std::vector<WaypointRow> WaypointStore::add(const std::vector<WaypointRow>& waypoints) {
  Database db = open();
  Transaction tx(db);
  Statement s(db, "INSERT INTO waypoints (name, lat_deg, lon_deg) VALUES (?1, ?2, ?3)");
  std::vector<WaypointRow> out;
  out.reserve(waypoints.size());
  for (WaypointRow w : waypoints) {
    s.bind_text(1, w.name).bind_real(2, w.lat_deg).bind_real(3, w.lon_deg).run();
    w.id = db.last_insert_rowid();
    out.push_back(std::move(w));
  }
  tx.commit();
  return out;
}

bool WaypointStore::update(const WaypointRow& w) {
  Database db = open();
  Transaction tx(db);
  Statement s(db, "UPDATE waypoints SET name = ?2, lat_deg = ?3, lon_deg = ?4 WHERE id = ?1");
  s.bind_int(1, w.id).bind_text(2, w.name).bind_real(3, w.lat_deg).bind_real(4, w.lon_deg).run();
  const bool found = db.changes() > 0;
  tx.commit();
  return found;
}

WaypointStore::Removal WaypointStore::remove(std::int64_t id) {
  Database db = open();
  Transaction tx(db);
  Statement used(db, "SELECT 1 FROM route_points WHERE waypoint_id = ?1");
  used.bind_int(1, id);
  if (used.step()) return Removal::in_route;
  Statement s(db, "DELETE FROM waypoints WHERE id = ?1");
  s.bind_int(1, id).run();
  const bool found = db.changes() > 0;
  tx.commit();
  return found ? Removal::removed : Removal::not_found;
}

std::optional<RouteRow> WaypointStore::route() const {
  Database db = open();
  Transaction tx(db, Transaction::Kind::deferred);  // the points and the progress from one moment
  Statement r(db, "SELECT active_leg, arrival_radius_m FROM route WHERE id = 1");
  if (!r.step()) return std::nullopt;
  RouteRow route;
  route.active_leg = static_cast<int>(r.column_int(0));
  route.arrival_radius_m = r.column_real(1);
  Statement p(db, "SELECT waypoint_id FROM route_points ORDER BY position");
  while (p.step()) route.waypoint_ids.push_back(p.column_int(0));
  if (route.waypoint_ids.empty()) return std::nullopt;
  return route;
}

void WaypointStore::set_route(const RouteRow& route) {
  const auto n = static_cast<int>(route.waypoint_ids.size());
  if (n == 1) throw std::invalid_argument("a route needs at least two waypoints (or none, to clear it)");
  if (n > 0 && (route.active_leg < 0 || route.active_leg > n - 1)) {
    throw std::invalid_argument("active_leg " + std::to_string(route.active_leg) + " is outside 0.." +
                                std::to_string(n - 1));
  }
  if (!(route.arrival_radius_m > 0)) throw std::invalid_argument("the arrival radius must be positive");
  Database db = open();
  Transaction tx(db);
  db.exec("DELETE FROM route_points; DELETE FROM route;");
  if (n > 0) {
    Statement p(db, "INSERT INTO route_points (position, waypoint_id) VALUES (?1, ?2)");
    for (int i = 0; i < n; ++i) {
      const std::int64_t id = route.waypoint_ids[static_cast<std::size_t>(i)];
      if (!exists(db, id)) throw UnknownWaypoint(id);
      p.bind_int(1, i).bind_int(2, id).run();
    }
    Statement r(db, "INSERT INTO route (id, active_leg, arrival_radius_m) VALUES (1, ?1, ?2)");
    r.bind_int(1, route.active_leg).bind_real(2, route.arrival_radius_m).run();
  }
  tx.commit();
}

bool WaypointStore::advance(int leg) {
  Database db = open();
  Transaction tx(db);
  Statement s(db, "UPDATE route SET active_leg = ?1 + 1 WHERE id = 1 AND active_leg = ?1 AND "
                  "?1 + 1 < (SELECT count(*) FROM route_points)");
  s.bind_int(1, leg).run();
  const bool moved = db.changes() > 0;
  tx.commit();
  return moved;
}

void WaypointStore::set_operator_modes(const OperatorModes& modes) {
  Database db = open();
  Transaction tx(db);
  write_operator_modes(db, modes);
  tx.commit();
}

std::optional<OperatorModes> WaypointStore::operator_modes() const {
  Database db = open();
  return read_operator_modes(db);
}

}  // namespace plans::storage
