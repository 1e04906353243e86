#include "storage/schema.hpp"

#include <array>

namespace plans::storage {
namespace {

// Version 1, as the first release created it. Never edit a released step: add a new one. The
// comments stay in sqlite_master, so `sqlite3 plans.db .schema` documents the columns.
constexpr std::string_view kVersion1 = R"sql(
CREATE TABLE meta (
  key TEXT PRIMARY KEY NOT NULL,
  value TEXT NOT NULL
);
CREATE TABLE track (              -- the fused solution, once a second
  id INTEGER PRIMARY KEY,
  time_us INTEGER NOT NULL,       -- UTC, microseconds since 1970 (Unix time)
  lat_deg REAL, lon_deg REAL,     -- WGS84
  height_m REAL,                  -- above mean sea level
  heading_deg REAL,               -- clockwise from true north
  speed_mps REAL, vn_mps REAL, ve_mps REAL,
  sigma_north_m REAL, sigma_east_m REAL, sigma_height_m REAL, sigma_heading_deg REAL,  -- 1 sigma
  gyro_mode TEXT NOT NULL,        -- off, settling, gyrocompass, directional
  status TEXT NOT NULL            -- ok, degraded, fault
);
CREATE TABLE snapshots (          -- the filter's state, what a restart resumes from
  id INTEGER PRIMARY KEY,
  time_us INTEGER NOT NULL,       -- UTC, microseconds since 1970
  vehicle_id TEXT NOT NULL,
  config_fingerprint TEXT NOT NULL,
  nav_time_s REAL,                -- the filter's clock when taken
  lat_rad REAL, lon_rad REAL, height_m REAL,  -- the dead-reckoning position
  heading_adjustment_rad REAL,    -- added to the gyro heading
  metres_per_pulse REAL,          -- odometer scale in use
  gyro_mode TEXT NOT NULL,
  height_msl_m REAL,
  heading_initialised INTEGER NOT NULL,
  x BLOB NOT NULL,                -- 8 little-endian doubles, filter/nav_state.hpp order
  p BLOB NOT NULL                 -- 64 little-endian doubles, row-major 8x8 covariance
);
CREATE INDEX snapshots_time ON snapshots (time_us);
CREATE TABLE events (             -- mode changes, DG resets, sensor faults, restarts, ...
  id INTEGER PRIMARY KEY,
  time_us INTEGER NOT NULL,
  kind TEXT NOT NULL,
  detail TEXT NOT NULL
);
)sql";

// Version 2: fixes and calibrations, the calibrations in use at each snapshot, time indexes.
constexpr std::string_view kVersion2 = R"sql(
CREATE INDEX track_time ON track (time_us);
CREATE INDEX events_time ON events (time_us);
CREATE TABLE fixes (              -- every Transit-type and GNSS fix received
  id INTEGER PRIMARY KEY,
  time_us INTEGER NOT NULL,       -- of the fix (Transit: time of closest approach)
  source TEXT NOT NULL,           -- transit, gnss
  lat_deg REAL, lon_deg REAL,
  sigma_m REAL,                   -- 1 sigma the filter assumed
  innovation_north_m REAL, innovation_east_m REAL,  -- fix minus prediction
  test_ratio REAL,                -- innovation^2 / gate^2
  accepted INTEGER NOT NULL,
  reason TEXT NOT NULL            -- why rejected
);
CREATE INDEX fixes_time ON fixes (time_us);
CREATE TABLE calibration (        -- every calibration obtained; the filter loads the latest of each kind
  id INTEGER PRIMARY KEY,
  kind TEXT NOT NULL,             -- magnetic, odometer_scale, gyro_misalignment
  coefficients BLOB NOT NULL,     -- little-endian doubles, storage/rows.hpp layouts
  obtained_us INTEGER NOT NULL,   -- when obtained, UTC microseconds
  method TEXT NOT NULL            -- how obtained
);
CREATE INDEX calibration_kind ON calibration (kind, obtained_us);
CREATE TABLE snapshot_calibration (  -- the calibrations in use at a snapshot
  snapshot_id INTEGER NOT NULL REFERENCES snapshots (id) ON DELETE CASCADE,
  kind TEXT NOT NULL,
  coefficients BLOB NOT NULL,
  obtained_us INTEGER NOT NULL,
  method TEXT NOT NULL,
  PRIMARY KEY (snapshot_id, kind)
);
)sql";

// Version 3: what the fixed-interval smoother needs (filter/smoother.hpp), and its track.
constexpr std::string_view kVersion3 = R"sql(
CREATE TABLE smoother_steps (     -- the filter's record, one row per interval between two epochs
  id INTEGER PRIMARY KEY,
  time_us INTEGER,                -- UTC at the interval's end; NULL before the receiver gave UTC
  sequence INTEGER NOT NULL,      -- 0 at a run's start, then 1, 2, ...; a replay writes a number again
  start INTEGER NOT NULL,         -- 1: a run's epoch 0 (only x, p_post and the solution)
  updated INTEGER NOT NULL,       -- 1: updates in the interval (x_post, p_post, x stored)
  nav_start_s REAL NOT NULL, nav_time_s REAL NOT NULL,  -- the filter's clock at the two epochs
  lat_rad REAL, lon_rad REAL, height_m REAL, heading_rad REAL, speed_mps REAL,  -- the filter's solution
  gyro_mode TEXT NOT NULL,
  status TEXT NOT NULL,           -- ok, degraded, fault
  data BLOB NOT NULL              -- phi, x_pred, p_pred [, x_post, p_post, x]: masked little-endian doubles
);
CREATE INDEX smoother_steps_time ON smoother_steps (time_us);
CREATE TABLE smoothed_track (     -- plansctl smooth's output, the columns of track
  id INTEGER PRIMARY KEY,
  time_us INTEGER NOT NULL,
  lat_deg REAL, lon_deg REAL, height_m REAL, heading_deg REAL,
  speed_mps REAL, vn_mps REAL, ve_mps REAL,
  sigma_north_m REAL, sigma_east_m REAL, sigma_height_m REAL, sigma_heading_deg REAL,
  gyro_mode TEXT NOT NULL,
  status TEXT NOT NULL
);
CREATE INDEX smoothed_track_time ON smoothed_track (time_us);
)sql";

// Version 4: the operator's waypoints and the route through them (storage/waypoints.hpp).
constexpr std::string_view kVersion4 = R"sql(
CREATE TABLE waypoints (          -- stored waypoints, by API or GPX import
  id INTEGER PRIMARY KEY AUTOINCREMENT,  -- never reused: a client's old id cannot name a new waypoint
  name TEXT NOT NULL,
  lat_deg REAL NOT NULL,          -- WGS84
  lon_deg REAL NOT NULL           -- [-180, 180)
);
CREATE TABLE route_points (       -- the route: its waypoints in order
  position INTEGER PRIMARY KEY,   -- 0, 1, 2, ...
  waypoint_id INTEGER NOT NULL REFERENCES waypoints (id) ON DELETE RESTRICT
);
CREATE TABLE route (              -- one row: the route's progress
  id INTEGER PRIMARY KEY CHECK (id = 1),
  active_leg INTEGER NOT NULL,    -- leg i runs from route_points i to i + 1; = the legs' count at the end
  arrival_radius_m REAL NOT NULL
);
)sql";

constexpr std::array<Migration, 4> kMigrations{{
    {1, "track, snapshots, events and meta", kVersion1},
    {2, "fixes, calibration, calibrations in use at snapshots, time indexes", kVersion2},
    {3, "the smoother's record and the smoothed track", kVersion3},
    {4, "waypoints and the route", kVersion4},
}};
static_assert(kMigrations.size() == kSchemaVersion, "one migration per version");

}  // namespace

std::span<const Migration> migrations() { return kMigrations; }

int schema_version(Database& db) { return static_cast<int>(db.query_int("PRAGMA user_version")); }

void migrate(Database& db, int target) {
  if (target < 0 || target > kSchemaVersion) {
    throw StorageError("no schema version " + std::to_string(target) + " (this program knows 1.." +
                           std::to_string(kSchemaVersion) + ")",
                       0, 0, db.path(), "");
  }
  for (;;) {
    // The version is read inside the write lock: another process may have migrated meanwhile.
    Transaction tx(db);
    const int version = schema_version(db);
    if (version >= target) break;
    const Migration& step = kMigrations[static_cast<std::size_t>(version)];
    db.exec(step.sql);
    db.exec("PRAGMA user_version = " + std::to_string(step.to_version));
    tx.commit();
  }
}

std::optional<std::string> read_meta(Database& db, std::string_view key) {
  Statement s(db, "SELECT value FROM meta WHERE key = ?1");
  s.bind_text(1, key);
  if (!s.step()) return std::nullopt;
  return s.column_text(0);
}

void write_meta(Database& db, std::string_view key, std::string_view value) {
  Statement s(db, "INSERT INTO meta (key, value) VALUES (?1, ?2) "
                  "ON CONFLICT (key) DO UPDATE SET value = excluded.value");
  s.bind_text(1, key).bind_text(2, value).run();
}

UnusableDatabase::UnusableDatabase(const std::filesystem::path& path, const std::string& reason)
    : StorageError(reason + "; refusing to use it, the file is left as it is (move it away, or set "
                            "[storage] create_fresh_if_unusable = true to start a fresh database beside it)",
                   0, 0, path, ""),
      reason_(reason) {}

}  // namespace plans::storage
