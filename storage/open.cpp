// open_or_create (schema.hpp): the checks before anything is written, moving an unusable file
// aside, and creating or migrating the schema.
#include <sqlite3.h>

#include <unistd.h>

#include <cerrno>
#include <ctime>
#include <system_error>

#include "storage/rows.hpp"
#include "storage/schema.hpp"

namespace plans::storage {
namespace {

namespace fs = std::filesystem;

std::string file_stamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  const std::size_t n = std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return std::string(buf, n);
}

bool present(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() != fs::file_type::not_found && !ec;
}

fs::path sidecar(const fs::path& db, std::string_view suffix) { return fs::path(db.string() + std::string(suffix)); }

// Renames path and its -wal/-shm to "<path>.<tag>-<time>[-n]" and the sidecars beside it with
// their suffixes, so SQLite still pairs them if someone opens the moved file.
fs::path move_aside(const fs::path& path, std::string_view tag, bool main_file) {
  const std::string base = path.string() + "." + std::string(tag) + "-" + file_stamp();
  fs::path target = base;
  for (int n = 1; present(target) || present(sidecar(target, "-wal")); ++n) target = base + "-" + std::to_string(n);
  try {
    if (main_file) fs::rename(path, target);
    for (std::string_view suffix : {"-wal", "-shm"}) {
      if (present(sidecar(path, suffix))) fs::rename(sidecar(path, suffix), sidecar(target, suffix));
    }
  } catch (const fs::filesystem_error& e) {
    throw StorageError("cannot move the file aside to " + target.string() + ": " + e.code().message(), 0,
                       e.code().value(), path, "");
  }
  return target;
}

bool unusable_code(int primary) { return primary == SQLITE_NOTADB || primary == SQLITE_CORRUPT; }

// The file as found, read and never written: its schema version, or UnusableDatabase.
int inspect(Database& db, bool quick_check) {
  int version = 0;
  std::string check;
  try {
    version = schema_version(db);
    if (version > kSchemaVersion) {
      throw UnusableDatabase(db.path(), "schema version " + std::to_string(version) +
                                            " is newer than this program's (" + std::to_string(kSchemaVersion) +
                                            "): the file was written by a newer PLANS");
    }
    if (version < 0) {
      throw UnusableDatabase(db.path(), "schema version " + std::to_string(version) + " is not a PLANS version");
    }
    check = quick_check ? db.query_text("PRAGMA quick_check") : "ok";
    if (version == 0 && db.query_int("SELECT count(*) FROM sqlite_master") > 0) {
      throw UnusableDatabase(db.path(), "not a PLANS database: it has tables but no schema version (user_version 0)");
    }
  } catch (const UnusableDatabase&) {
    throw;
  } catch (const StorageError& e) {
    if (!unusable_code(e.primary_code())) throw;  // locked, I/O error, …: may pass, not the file's fault
    throw UnusableDatabase(db.path(), e.primary_code() == SQLITE_NOTADB
                                          ? "not an SQLite database (" + e.message() + ")"
                                          : "corrupt (" + e.message() + ")");
  }
  if (check != "ok") throw UnusableDatabase(db.path(), "corrupt: PRAGMA quick_check reports \"" + check + "\"");
  return version;
}

// Creating the file: SQLite's error for a directory it cannot write to is "unable to open" with
// the errno of its last try (ENOENT, from opening read-only); name the directory and the real reason.
Database create_file(const fs::path& path, std::chrono::milliseconds busy_timeout) {
  try {
    return Database::open(path, OpenMode::read_write_create, busy_timeout);
  } catch (const StorageError& e) {
    if (e.primary_code() != SQLITE_CANTOPEN) throw;
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    if (::access(dir.c_str(), W_OK) == 0 || errno == ENOENT) throw;
    const int err = errno;
    throw StorageError("cannot create the database: the directory " + dir.string() + " cannot be written",
                       e.code(), err, path, "open");
  }
}

// Schema for an empty file. auto_vacuum first: it cannot be changed once a table exists.
void create_schema(Database& db) {
  db.exec("PRAGMA auto_vacuum = INCREMENTAL");
  db.use_wal();
  migrate(db);
}

}  // namespace

std::optional<fs::path> move_sidecars_aside(const fs::path& path, std::string_view tag) {
  if (!present(sidecar(path, "-wal")) && !present(sidecar(path, "-shm"))) return std::nullopt;
  return move_aside(path, tag, false);
}

OpenResult open_or_create(const fs::path& path, const OpenOptions& options) {
  std::optional<Database> db;
  int found = 0;
  bool created = false;
  std::optional<fs::path> moved;
  std::string notice;

  if (!present(path)) {
    // A -wal without its database (the file was deleted while open) must not be replayed into the
    // new file: SQLite would take its pages for the new database's.
    if (const auto orphans = move_sidecars_aside(path, "orphaned")) {
      notice = "moved the -wal/-shm of a removed database to " + orphans->string() + "-wal/-shm; ";
    }
    db = create_file(path, options.busy_timeout);
    create_schema(*db);
    created = true;
    notice += "created " + path.string();
  } else {
    try {
      Database existing = Database::open(path, OpenMode::read_write, options.busy_timeout);
      found = inspect(existing, options.quick_check);
      db = std::move(existing);
    } catch (const UnusableDatabase& e) {
      if (!options.create_fresh_if_unusable) throw;
      moved = move_aside(path, "unusable", true);  // the connection above is closed by now
      db = create_file(path, options.busy_timeout);
      create_schema(*db);
      created = true;
      notice = path.string() + ": " + e.reason() + "; moved it to " + moved->string() +
               " and created a fresh database";
    }
    if (db->read_only()) {
      throw StorageError("the database cannot be written (read-only file or filesystem)", SQLITE_READONLY, 0,
                         path, "open");
    }
    if (!created && found == 0) {  // an empty file
      create_schema(*db);
      created = true;
      notice = "created the schema in the empty file " + path.string();
    } else if (!created) {
      db->use_wal();
      if (found < kSchemaVersion) {
        migrate(*db);
        notice = path.string() + ": migrated from schema version " + std::to_string(found) + " to " +
                 std::to_string(kSchemaVersion);
      }
    }
  }
  if (created) {
    write_meta(*db, "created_utc", iso8601(std::chrono::floor<std::chrono::microseconds>(
                                       std::chrono::system_clock::now())));
    write_meta(*db, "created_by", "plans storage schema " + std::to_string(kSchemaVersion));
  }
  if (options.vehicle_id && read_meta(*db, "vehicle_id") != options.vehicle_id) {
    write_meta(*db, "vehicle_id", *options.vehicle_id);
  }
  if (options.config_fingerprint && read_meta(*db, "config_fingerprint") != options.config_fingerprint) {
    write_meta(*db, "config_fingerprint", *options.config_fingerprint);
  }
  return OpenResult{std::move(*db), found, created, moved, notice};
}

}  // namespace plans::storage
