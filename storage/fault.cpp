#include "storage/fault.hpp"

#include <sqlite3.h>

#include <cerrno>

#include "storage/schema.hpp"

namespace plans::storage {

std::string_view name(FaultKind kind) {
  switch (kind) {
    case FaultKind::none: return "none";
    case FaultKind::disk_full: return "disk_full";
    case FaultKind::read_only: return "read_only";
    case FaultKind::file_removed: return "file_removed";
    case FaultKind::file_replaced: return "file_replaced";
    case FaultKind::locked: return "locked";
    case FaultKind::unusable: return "unusable";
    case FaultKind::other: return "other";
  }
  return "?";
}

Fault classify(const StorageError& e) {
  const int primary = e.primary_code();
  const int err = e.system_errno();
  Fault f;
  f.detail = e.what();
  if (dynamic_cast<const UnusableDatabase*>(&e) != nullptr) {
    f.kind = FaultKind::unusable;
    f.reason = "database unusable: " + static_cast<const UnusableDatabase&>(e).reason();
  } else if (primary == SQLITE_FULL || err == ENOSPC || err == EDQUOT) {
    f.kind = FaultKind::disk_full;
    f.reason = "disk full";
  } else if (err == EFBIG) {
    // SQLite reports a write beyond the process's RLIMIT_FSIZE (or the filesystem's largest file)
    // as a plain I/O error; it is the disk refusing to grow the file, and passes the same way.
    f.kind = FaultKind::disk_full;
    f.reason = "disk full: file size limit reached";
  } else if (e.code() == SQLITE_READONLY_DBMOVED) {
    f.kind = FaultKind::file_removed;
    f.reason = "database file removed";
  } else if (primary == SQLITE_READONLY || err == EROFS || err == EACCES || err == EPERM) {
    f.kind = FaultKind::read_only;
    f.reason = "read-only";
  } else if (primary == SQLITE_BUSY || primary == SQLITE_LOCKED) {
    f.kind = FaultKind::locked;
    f.reason = "database is locked by another program";
  } else {
    f.kind = FaultKind::other;
    f.reason = e.message();
  }
  return f;
}

bool needs_reopen(FaultKind kind) {
  return kind != FaultKind::disk_full && kind != FaultKind::locked && kind != FaultKind::none;
}

}  // namespace plans::storage
