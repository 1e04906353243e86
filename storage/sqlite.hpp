// RAII over the SQLite C API: a connection (Database), a prepared statement (Statement) and a
// transaction (Transaction). Every failure is a StorageError that carries SQLite's message, its
// extended result code, the OS errno behind it, the database file and the statement, so a log line
// says what failed where.
//
// Durability (why synchronous=NORMAL is crash-safe in WAL mode): a commit appends the transaction's
// pages to the -wal file, each frame carrying a running checksum over all frames before it and the
// WAL's salt; a frame that ends a transaction is marked as a commit. Recovery after a crash keeps the
// longest prefix of frames whose checksums verify and ends it at the last commit frame, and the main
// database file is only written by a checkpoint after the WAL has been fsynced. So whatever the
// moment of the crash, the file opens consistent and holds a prefix of the committed transactions:
//  - a process crash (SIGKILL, abort, OOM kill) loses nothing committed: the frames are in the
//    kernel's page cache and reach the disk without the process;
//  - a power loss loses the transactions committed since the WAL was last fsynced. With NORMAL that
//    happens at each checkpoint, not at each commit (FULL would fsync every commit), so the Writer
//    checkpoints after every snapshot and at least every checkpoint_interval: a power loss costs at
//    most that much track, never the database and never an older snapshot.
// The assumption is the one SQLite makes: the disk honours fsync and writes sectors atomically
// enough that a torn frame fails its checksum.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace plans::storage {

class StorageError : public std::runtime_error {
 public:
  // message: what went wrong (SQLite's text, or ours). code: SQLite's extended result code, 0 when
  // the error is not SQLite's. system_errno: the errno of the failed system call, 0 if none.
  StorageError(const std::string& message, int code, int system_errno, std::filesystem::path path,
               std::string statement);
  int code() const { return code_; }
  int primary_code() const { return code_ & 0xff; }
  int system_errno() const { return system_errno_; }
  const std::filesystem::path& path() const { return path_; }
  const std::string& statement() const { return statement_; }
  const std::string& message() const { return message_; }

 private:
  std::string message_;
  int code_;
  int system_errno_;
  std::filesystem::path path_;
  std::string statement_;
};

enum class OpenMode {
  read_write_create,  // create the file if it is missing
  read_write,         // the file must exist; SQLite falls back to read-only if it cannot write it
  read_only,
};

class Statement;

// One connection. Not thread-safe: use it from one thread at a time (each thread or each owner its
// own connection; WAL lets readers and the writer run side by side).
class Database {
 public:
  // busy_timeout: how long a statement waits for another connection's lock before SQLITE_BUSY.
  static Database open(const std::filesystem::path& path, OpenMode mode,
                       std::chrono::milliseconds busy_timeout = std::chrono::seconds(5));
  Database(Database&& other) noexcept;
  Database& operator=(Database&& other) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  // One or more statements without results (DDL, pragmas, BEGIN/COMMIT).
  void exec(std::string_view sql);
  Statement prepare(std::string_view sql);
  // The first column of the first row of a query (a pragma, a count); throws if there is no row.
  std::int64_t query_int(std::string_view sql);
  std::string query_text(std::string_view sql);

  // journal_mode=WAL and synchronous=NORMAL (see the header comment); throws if WAL cannot be set
  // (a read-only file that is not in WAL mode already, a filesystem without shared memory).
  void use_wal();
  // True if SQLite opened the file read-only (asked to, or the file could not be opened for writing).
  bool read_only() const;
  std::int64_t last_insert_rowid() const;
  // Rows changed by the last INSERT, UPDATE or DELETE.
  std::int64_t changes() const;

  const std::filesystem::path& path() const { return path_; }
  sqlite3* handle() const { return db_; }
  // Throws the StorageError for a result code of this connection.
  [[noreturn]] void fail(int rc, std::string_view sql) const;

 private:
  Database(sqlite3* db, std::filesystem::path path) : db_(db), path_(std::move(path)) {}
  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
};

// A prepared statement; parameters are 1-based, columns 0-based. Lives no longer than its Database.
class Statement {
 public:
  Statement(Database& db, std::string_view sql);
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  // A NaN is stored as NULL (SQLite has no NaN) and read back as NaN by column_real.
  Statement& bind_real(int index, double value);
  Statement& bind_int(int index, std::int64_t value);
  Statement& bind_text(int index, std::string_view value);
  Statement& bind_blob(int index, std::span<const std::byte> value);
  Statement& bind_null(int index);

  // Runs to the next row: true if a row is ready, false when done.
  bool step();
  // step() on a statement that returns no rows, then reset().
  void run();
  // Ready to run again, with every parameter cleared.
  void reset();

  bool column_is_null(int column) const;
  double column_real(int column) const;  // NULL reads as NaN
  std::int64_t column_int(int column) const;
  std::string column_text(int column) const;
  std::vector<std::byte> column_blob(int column) const;

  std::string sql() const;
  const std::filesystem::path& path() const { return path_; }

 private:
  void check_bind(int rc, int index) const;
  sqlite3_stmt* stmt_ = nullptr;
  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
};

// BEGIN … COMMIT; rolled back by the destructor unless committed. An immediate transaction takes
// the write lock at BEGIN, so a busy database fails there and not half-way through the inserts.
class Transaction {
 public:
  enum class Kind { deferred, immediate };
  explicit Transaction(Database& db, Kind kind = Kind::immediate);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();
  void commit();

 private:
  Database& db_;
  bool open_ = true;
};

}  // namespace plans::storage
