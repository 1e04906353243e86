// The operator's waypoints and the route through them (schema version 4: tables waypoints,
// route_points, route), kept in the daemon's database so that they survive a restart.
//
// Every call opens its own connection to the file, as the Reader does (the Writer starts a new file
// when the old one was removed: a connection kept open would go on writing into the removed one),
// and every write is one immediate transaction: after a crash (SIGKILL, power loss) each write is
// either wholly in the file or not at all, and the file passes integrity_check. Thread-safe: calls
// from several threads (the API's workers, the steering loop) each have their connection, and
// SQLite's locks order their transactions.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "storage/operator_modes.hpp"
#include "storage/sqlite.hpp"

namespace plans::storage {

struct WaypointRow {
  std::int64_t id = 0;  // assigned by add(), > 0
  std::string name;
  double lat_deg = 0;   // WGS84, [-90, 90]
  double lon_deg = 0;   // [-180, 180)
};

struct RouteRow {
  std::vector<std::int64_t> waypoint_ids;  // in order; leg i runs from waypoint_ids[i] to [i + 1]
  int active_leg = 0;                      // 0 .. legs (= size − 1: the route is done)
  double arrival_radius_m = 0;             // > 0
};

// A write that names a waypoint id the table does not have (set_route).
class UnknownWaypoint : public std::invalid_argument {
 public:
  explicit UnknownWaypoint(std::int64_t id);
  std::int64_t id() const { return id_; }

 private:
  std::int64_t id_;
};

class WaypointStore {
 public:
  // With `create`, creates or migrates the schema if needed (open_or_create, without the quick_check
  // the daemon has already done) and throws StorageError / UnusableDatabase naming the file. Without
  // it (plansd, whose storage has already opened the file, or reported why it could not: a
  // read-only database must not stop the daemon), nothing is opened until the first call, and each
  // call throws what is wrong then.
  explicit WaypointStore(std::filesystem::path path, std::chrono::milliseconds busy_timeout = std::chrono::seconds(5),
                         bool create = true);

  std::vector<WaypointRow> list() const;  // by id
  std::optional<WaypointRow> find(std::int64_t id) const;
  // Stores every waypoint (their ids ignored) in one transaction and returns them with their ids:
  // all or none.
  std::vector<WaypointRow> add(const std::vector<WaypointRow>& waypoints);
  // Replaces the name and position of waypoint w.id; false when there is none.
  bool update(const WaypointRow& w);
  enum class Removal { removed, not_found, in_route };
  // A waypoint of the route is not removed (in_route): the route would lose a leg under the operator.
  Removal remove(std::int64_t id);

  // The route, or none when none is set (or it was set to no waypoints).
  std::optional<RouteRow> route() const;
  // Replaces the route in one transaction; no waypoints clears it. Throws UnknownWaypoint for an id
  // not in the table, std::invalid_argument for one waypoint only or active_leg outside 0..legs.
  void set_route(const RouteRow& route);
  // The active leg moves from `leg` to leg + 1, only if it is still `leg` (another writer may have
  // set a new route meanwhile): true when it moved.
  bool advance(int leg);

  // The operator's modes (storage/operator_modes.hpp), in one transaction; none if never written.
  void set_operator_modes(const OperatorModes& modes);
  std::optional<OperatorModes> operator_modes() const;

 private:
  Database open() const;
  std::filesystem::path path_;
  std::chrono::milliseconds busy_timeout_;
};

}  // namespace plans::storage
