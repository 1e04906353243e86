// What kind of trouble a storage error is, in the words the health API reports: the writer keeps the
// rows it could not write and tries again, and some faults need the connection reopened.
#pragma once

#include <string>
#include <string_view>

#include "storage/sqlite.hpp"

namespace plans::storage {

enum class FaultKind {
  none,
  disk_full,     // SQLITE_FULL, ENOSPC, EDQUOT, EFBIG (a file-size limit), or the configured size limit reached
  read_only,     // the file, its directory or the filesystem cannot be written
  file_removed,  // the database file was deleted (or renamed away) while open
  file_replaced, // another file now sits at the database's path
  locked,        // another program holds the write lock beyond the busy timeout
  unusable,      // corrupt, not a database, not PLANS's, or from a newer schema (never overwritten)
  other,         // anything else: I/O errors and the like, reported with SQLite's text
};
std::string_view name(FaultKind kind);

struct Fault {
  FaultKind kind = FaultKind::none;
  std::string reason;  // short: "disk full", "read-only", "database file removed", … or SQLite's text
  std::string detail;  // the whole error: file, SQLite code, errno, statement
};

Fault classify(const StorageError& error);

// Whether the writer must close and reopen the connection to get past this fault: a read-only or
// removed file needs a new connection, a full disk or a lock does not.
bool needs_reopen(FaultKind kind);

}  // namespace plans::storage
