// The waypoint store on real SQLite files: ids, updates, the route and its progress, what a
// waypoint of the route refuses, all-or-nothing imports, persistence across connections, and
// coexistence with the daemon's writer connection (WAL).
#include "storage/waypoints.hpp"

#include <gtest/gtest.h>

#include "storage/reader.hpp"
#include "storage/schema.hpp"
#include "tests/storage/fixtures.hpp"

namespace plans::storage {
namespace {

using test::TempDir;

WaypointRow wp(std::string name, double lat, double lon) {
  WaypointRow w;
  w.name = std::move(name);
  w.lat_deg = lat;
  w.lon_deg = lon;
  return w;
}

TEST(WaypointStore, AddsListsUpdatesAndRemoves) {
  TempDir dir;
  WaypointStore store(dir / "plans.db");
  EXPECT_TRUE(store.list().empty());
  const auto added = store.add({wp("bridge", 60.1, 24.9), wp("ford", 60.2, 25.0)});
  ASSERT_EQ(added.size(), 2u);
  EXPECT_GT(added[0].id, 0);
  EXPECT_NE(added[0].id, added[1].id);
  EXPECT_EQ(store.list().size(), 2u);
  auto found = store.find(added[1].id);
  ASSERT_TRUE(found);
  EXPECT_EQ(found->name, "ford");
  EXPECT_DOUBLE_EQ(found->lat_deg, 60.2);
  WaypointRow changed = *found;
  changed.name = "ford (north bank)";
  changed.lon_deg = -179.5;
  EXPECT_TRUE(store.update(changed));
  EXPECT_EQ(store.find(changed.id)->name, "ford (north bank)");
  EXPECT_DOUBLE_EQ(store.find(changed.id)->lon_deg, -179.5);
  changed.id = 999;
  EXPECT_FALSE(store.update(changed));
  EXPECT_FALSE(store.find(999));
  EXPECT_EQ(store.remove(999), WaypointStore::Removal::not_found);
  EXPECT_EQ(store.remove(added[0].id), WaypointStore::Removal::removed);
  EXPECT_EQ(store.list().size(), 1u);
  // Ids are never reused, not even the largest's once it is removed.
  EXPECT_EQ(store.remove(added[1].id), WaypointStore::Removal::removed);
  EXPECT_GT(store.add({wp("c", 1, 1)})[0].id, added[1].id);
}

TEST(WaypointStore, TheRouteAndItsProgress) {
  TempDir dir;
  WaypointStore store(dir / "plans.db");
  EXPECT_FALSE(store.route());
  const auto w = store.add({wp("a", 0, 0), wp("b", 0, 1), wp("c", 1, 1)});
  RouteRow r;
  r.waypoint_ids = {w[0].id, w[1].id, w[2].id};
  r.active_leg = 0;
  r.arrival_radius_m = 25;
  store.set_route(r);
  auto got = store.route();
  ASSERT_TRUE(got);
  EXPECT_EQ(got->waypoint_ids, r.waypoint_ids);
  EXPECT_EQ(got->active_leg, 0);
  EXPECT_DOUBLE_EQ(got->arrival_radius_m, 25);
  // Advancing is compare-and-set: only from the leg the caller saw, and not past the end.
  EXPECT_FALSE(store.advance(1));
  EXPECT_TRUE(store.advance(0));
  EXPECT_FALSE(store.advance(0));
  EXPECT_TRUE(store.advance(1));
  EXPECT_EQ(store.route()->active_leg, 2);  // = the legs' count: done
  EXPECT_FALSE(store.advance(2));
  // A waypoint of the route stays; off the route it can go.
  EXPECT_EQ(store.remove(w[1].id), WaypointStore::Removal::in_route);
  EXPECT_TRUE(store.find(w[1].id));
  // Bad routes change nothing.
  RouteRow bad = r;
  bad.waypoint_ids = {w[0].id, 4242};
  try {
    store.set_route(bad);
    ADD_FAILURE() << "an unknown waypoint was accepted";
  } catch (const UnknownWaypoint& e) {
    EXPECT_EQ(e.id(), 4242);
  }
  bad.waypoint_ids = {w[0].id};
  EXPECT_THROW(store.set_route(bad), std::invalid_argument);
  bad = r;
  bad.active_leg = 3;
  EXPECT_THROW(store.set_route(bad), std::invalid_argument);
  EXPECT_EQ(store.route()->waypoint_ids, r.waypoint_ids);
  EXPECT_EQ(store.route()->active_leg, 2);
  // Cleared: no route, and its waypoints can be removed.
  store.set_route(RouteRow{{}, 0, 50});
  EXPECT_FALSE(store.route());
  EXPECT_EQ(store.remove(w[1].id), WaypointStore::Removal::removed);
}

TEST(WaypointStore, PersistsAndSharesTheDaemonsFile) {
  TempDir dir;
  const auto path = dir / "plans.db";
  // The daemon's own connection is open (WAL) while the store writes through its own.
  auto daemon = open_or_create(path);
  std::int64_t id = 0;
  {
    WaypointStore store(path);
    id = store.add({wp("kept", -33.9, 151.2)})[0].id;
    RouteRow r;
    r.waypoint_ids = {id, store.add({wp("second", -34, 151.3)})[0].id};
    r.arrival_radius_m = 40;
    store.set_route(r);
  }
  EXPECT_EQ(daemon.db.query_int("SELECT count(*) FROM waypoints"), 2);
  WaypointStore again(path);
  EXPECT_EQ(again.find(id)->name, "kept");
  EXPECT_DOUBLE_EQ(again.route()->arrival_radius_m, 40);
  EXPECT_EQ(daemon.db.query_text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(daemon.db.query_text("PRAGMA integrity_check"), "ok");
}

TEST(WaypointStore, AFileRemovedUnderItIsNamed) {
  TempDir dir;
  WaypointStore store(dir / "plans.db");
  std::filesystem::remove(dir / "plans.db");
  try {
    store.list();
    ADD_FAILURE() << "no error";
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
}

// The operator's modes: none until written, then what was written, through another connection
// (the Reader plansd starts with) too; a value this program does not know is an error naming it.
TEST(WaypointStore, KeepsTheOperatorsModes) {
  TempDir dir;
  WaypointStore store(dir / "plans.db");
  EXPECT_FALSE(store.operator_modes());
  EXPECT_FALSE(Reader(dir / "plans.db").operator_modes());
  store.set_operator_modes({nav::GyroMode::directional, true});
  EXPECT_EQ(store.operator_modes(), (OperatorModes{nav::GyroMode::directional, true}));
  EXPECT_EQ(Reader(dir / "plans.db").operator_modes(), (OperatorModes{nav::GyroMode::directional, true}));
  store.set_operator_modes({std::nullopt, false});
  EXPECT_EQ(Reader(dir / "plans.db").operator_modes(), (OperatorModes{std::nullopt, false}));
  {
    Database db = Database::open(dir / "plans.db", OpenMode::read_write, std::chrono::seconds(1));
    write_meta(db, "operator_odometer_invalid", "maybe");
  }
  try {
    (void)store.operator_modes();
    FAIL() << "an unknown value was read";
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("operator_odometer_invalid is 'maybe'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace plans::storage
