// The database's schema, its versions and the forward migrations between them, and
// open_or_create(), which is how the daemon and the writer open the file.
//
// Versions (PRAGMA user_version):
//   1  meta, track, snapshots, events.
//   2  fixes, calibration, snapshot_calibration (the calibrations in use at each snapshot), and
//      indexes on the times of track, fixes and events. A fresh file is also created with
//      auto_vacuum = INCREMENTAL, so retention can give freed pages back a few at a time without a
//      VACUUM. That setting can only be chosen before the first table exists: a file migrated from
//      version 1 keeps auto_vacuum = NONE, reuses the pages that retention frees for new rows (the
//      file stops growing but does not shrink), and retention's incremental_vacuum does nothing.
//   3  smoother_steps (the filter's record for the smoother) and smoothed_track.
//   4  waypoints, route_points and route (the operator's route and its progress).
// A fresh database is built by running every migration from an empty file, so a migrated file and a
// fresh one have the same tables, columns and indexes.
#pragma once

#include <chrono>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "storage/sqlite.hpp"

namespace plans::storage {

inline constexpr int kSchemaVersion = 4;

// One forward step: from `to_version - 1` to `to_version`, in one transaction that also sets
// user_version, so a crash mid-migration leaves the file at the old version.
struct Migration {
  int to_version;
  std::string_view description;
  std::string_view sql;
};
// Every step, oldest first; migrations()[i].to_version == i + 1.
std::span<const Migration> migrations();

// PRAGMA user_version.
int schema_version(Database& db);
// Runs the migrations from the file's version up to `target` (≤ kSchemaVersion). The test suite
// uses target 1 to make a version-1 file as the first release wrote it.
void migrate(Database& db, int target = kSchemaVersion);

// Why a file was refused. Unusable files are never written to.
class UnusableDatabase : public StorageError {
 public:
  UnusableDatabase(const std::filesystem::path& path, const std::string& reason);
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

struct OpenOptions {
  std::chrono::milliseconds busy_timeout = std::chrono::seconds(5);
  // A file that is corrupt, not a database, not PLANS's, or from a newer schema: false throws
  // UnusableDatabase and leaves it as it is; true renames it (and its -wal/-shm) to
  // "<path>.unusable-<UTC time>" and creates a fresh database at path.
  bool create_fresh_if_unusable = false;
  // false skips PRAGMA quick_check (it reads the whole file): for a file this process has checked.
  bool quick_check = true;
  // Recorded in the meta table when given (which vehicle and configuration last wrote the file).
  std::optional<std::string> vehicle_id = std::nullopt;
  std::optional<std::string> config_fingerprint = std::nullopt;
};

struct OpenResult {
  Database db;                  // read-write, WAL, synchronous=NORMAL, schema kSchemaVersion
  int found_version = 0;        // user_version before opening (0: created)
  bool created = false;         // a new database was made
  std::optional<std::filesystem::path> moved_aside;  // where an unusable file went
  std::string notice;           // what was done, for the log: created, migrated, moved aside
};

// Opens the database at path, creating it (and the schema) if missing or empty and migrating an
// older schema forward. Checks, before anything is written: the file is an SQLite database, passes
// PRAGMA quick_check, is PLANS's (user_version 0 only for an empty file) and is not newer than
// kSchemaVersion. Throws UnusableDatabase for those (unless create_fresh_if_unusable), and
// StorageError when the file cannot be written (read-only, disk full, locked, I/O errors) — a
// condition that may pass, so nothing is moved.
OpenResult open_or_create(const std::filesystem::path& path, const OpenOptions& options = {});

// Renames <path>-wal and <path>-shm, if there are any, to <path>.<tag>-<UTC time>-wal/-shm (the
// names SQLite pairs with <path>.<tag>-<UTC time>). Returns that base name, or nothing if there
// were none. For the sidecars of a database file that is gone: left at the path, SQLite would take
// the old file's pages in them for the pages of whatever file is next created or put there.
std::optional<std::filesystem::path> move_sidecars_aside(const std::filesystem::path& path, std::string_view tag);

// The meta table (key → value): "vehicle_id", "config_fingerprint", "created_utc", "created_by".
std::optional<std::string> read_meta(Database& db, std::string_view key);
void write_meta(Database& db, std::string_view key, std::string_view value);

}  // namespace plans::storage
