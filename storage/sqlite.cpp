#include "storage/sqlite.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

namespace plans::storage {
namespace {

std::string describe(const std::string& message, int code, int system_errno,
                     const std::filesystem::path& path, const std::string& statement) {
  std::string s = path.empty() ? std::string("database") : path.string();
  s += ": " + message;
  if (code != 0) s += " (SQLite " + std::string(sqlite3_errstr(code)) + ", code " + std::to_string(code);
  if (system_errno != 0) s += ", " + std::string(std::strerror(system_errno));
  if (code != 0) s += ")";
  if (!statement.empty()) s += " in: " + statement;
  return s;
}

// sqlite3_system_errno is the thread's errno when the error reached the connection, which the
// rollback after a failed write has often overwritten by then (a write past RLIMIT_FSIZE reads 0,
// not EFBIG). The unix VFS keeps the errno of each file's latest failure: ask the WAL (or rollback
// journal), where commits write, then the database file, where checkpoints do. (Such an errno may
// be left from an earlier failure of that file, hence only when SQLite gives none.)
int file_errno(sqlite3* db) {
  int e = 0;
  sqlite3_file* journal = nullptr;
  if (sqlite3_file_control(db, "main", SQLITE_FCNTL_JOURNAL_POINTER, &journal) == SQLITE_OK && journal != nullptr &&
      journal->pMethods != nullptr &&
      journal->pMethods->xFileControl(journal, SQLITE_FCNTL_LAST_ERRNO, &e) == SQLITE_OK && e != 0) {
    return e;
  }
  e = 0;
  return sqlite3_file_control(db, "main", SQLITE_FCNTL_LAST_ERRNO, &e) == SQLITE_OK ? e : 0;
}

// The error of a connection, read before anything else can overwrite it.
StorageError error_of(sqlite3* db, int rc, const std::filesystem::path& path, std::string_view sql) {
  const int code = db != nullptr ? sqlite3_extended_errcode(db) : rc;
  const std::string message = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  int sys = db != nullptr ? sqlite3_system_errno(db) : 0;
  if (sys == 0 && db != nullptr && (rc & 0xff) == SQLITE_IOERR) sys = file_errno(db);
  // sqlite3_extended_errcode can lag behind rc for errors that did not go through the connection.
  return StorageError(message, (code & 0xff) == (rc & 0xff) ? code : rc, sys, path, std::string(sql));
}

}  // namespace

StorageError::StorageError(const std::string& message, int code, int system_errno,
                           std::filesystem::path path, std::string statement)
    : std::runtime_error(describe(message, code, system_errno, path, statement)),
      message_(message),
      code_(code),
      system_errno_(system_errno),
      path_(std::move(path)),
      statement_(std::move(statement)) {}

// ---------------------------------------------------------------------------------------------------

Database Database::open(const std::filesystem::path& path, OpenMode mode,
                        std::chrono::milliseconds busy_timeout) {
  int flags = SQLITE_OPEN_NOMUTEX;  // one thread per connection (see the header)
  switch (mode) {
    case OpenMode::read_write_create: flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE; break;
    case OpenMode::read_write: flags |= SQLITE_OPEN_READWRITE; break;
    case OpenMode::read_only: flags |= SQLITE_OPEN_READONLY; break;
  }
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, flags, nullptr);
  if (rc != SQLITE_OK) {
    // sqlite3_open_v2 hands out a connection even when it fails, to carry the message.
    StorageError e = error_of(raw, rc, path, "open");
    sqlite3_close_v2(raw);
    throw e;
  }
  Database db(raw, path);
  sqlite3_extended_result_codes(raw, 1);
  const auto ms = std::min<std::chrono::milliseconds::rep>(busy_timeout.count(),
                                                           std::numeric_limits<int>::max());
  sqlite3_busy_timeout(raw, static_cast<int>(ms));
  return db;
}

Database::Database(Database&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), path_(std::move(other.path_)) {}

Database& Database::operator=(Database&& other) noexcept {
  if (this != &other) {
    if (db_ != nullptr) sqlite3_close_v2(db_);
    db_ = std::exchange(other.db_, nullptr);
    path_ = std::move(other.path_);
  }
  return *this;
}

Database::~Database() {
  // close_v2: if a Statement outlived its Database by mistake, the connection closes with it.
  if (db_ != nullptr) sqlite3_close_v2(db_);
}

void Database::fail(int rc, std::string_view sql) const { throw error_of(db_, rc, path_, sql); }

void Database::exec(std::string_view sql) {
  const std::string text(sql);
  const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) fail(rc, sql);
}

Statement Database::prepare(std::string_view sql) { return Statement(*this, sql); }

std::int64_t Database::query_int(std::string_view sql) {
  Statement s(*this, sql);
  if (!s.step()) throw StorageError("no row returned", 0, 0, path_, std::string(sql));
  return s.column_int(0);
}

std::string Database::query_text(std::string_view sql) {
  Statement s(*this, sql);
  if (!s.step()) throw StorageError("no row returned", 0, 0, path_, std::string(sql));
  return s.column_text(0);
}

void Database::use_wal() {
  const std::string mode = query_text("PRAGMA journal_mode = WAL");
  if (mode != "wal") {
    throw StorageError("cannot use WAL: the journal mode stayed '" + mode + "'", 0, 0, path_,
                       "PRAGMA journal_mode = WAL");
  }
  exec("PRAGMA synchronous = NORMAL");
}

bool Database::read_only() const { return sqlite3_db_readonly(db_, "main") == 1; }

std::int64_t Database::last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }

std::int64_t Database::changes() const { return sqlite3_changes64(db_); }

// ---------------------------------------------------------------------------------------------------

Statement::Statement(Database& db, std::string_view sql) : db_(db.handle()), path_(db.path()) {
  if (sql.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw StorageError("statement too long", SQLITE_TOOBIG, 0, path_, "");
  }
  const int rc = sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr);
  if (rc != SQLITE_OK) throw error_of(db_, rc, path_, sql);
  if (stmt_ == nullptr) throw StorageError("empty statement", SQLITE_MISUSE, 0, path_, std::string(sql));
}

Statement::Statement(Statement&& other) noexcept
    : stmt_(std::exchange(other.stmt_, nullptr)), db_(other.db_), path_(std::move(other.path_)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(stmt_);
    stmt_ = std::exchange(other.stmt_, nullptr);
    db_ = other.db_;
    path_ = std::move(other.path_);
  }
  return *this;
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

std::string Statement::sql() const {
  const char* s = stmt_ != nullptr ? sqlite3_sql(stmt_) : nullptr;
  return s != nullptr ? s : "";
}

void Statement::check_bind(int rc, int index) const {
  if (rc != SQLITE_OK) {
    StorageError e = error_of(db_, rc, path_, sql());
    throw StorageError(e.message() + " (parameter " + std::to_string(index) + ")", e.code(),
                       e.system_errno(), path_, sql());
  }
}

Statement& Statement::bind_real(int index, double value) {
  check_bind(std::isnan(value) ? sqlite3_bind_null(stmt_, index) : sqlite3_bind_double(stmt_, index, value),
             index);
  return *this;
}

Statement& Statement::bind_int(int index, std::int64_t value) {
  check_bind(sqlite3_bind_int64(stmt_, index, value), index);
  return *this;
}

Statement& Statement::bind_text(int index, std::string_view value) {
  check_bind(sqlite3_bind_text64(stmt_, index, value.data(), value.size(), SQLITE_TRANSIENT, SQLITE_UTF8),
             index);
  return *this;
}

Statement& Statement::bind_blob(int index, std::span<const std::byte> value) {
  // A zero-length blob must still be a blob, not NULL: give SQLite a valid pointer.
  static constexpr std::byte empty{};
  const void* data = value.empty() ? &empty : value.data();
  check_bind(sqlite3_bind_blob64(stmt_, index, data, value.size(), SQLITE_TRANSIENT), index);
  return *this;
}

Statement& Statement::bind_null(int index) {
  check_bind(sqlite3_bind_null(stmt_, index), index);
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  StorageError e = error_of(db_, rc, path_, sql());
  sqlite3_reset(stmt_);
  throw e;
}

void Statement::run() {
  while (step()) {
  }
  reset();
}

void Statement::reset() {
  sqlite3_reset(stmt_);  // its result repeats the last step's error, already reported
  sqlite3_clear_bindings(stmt_);
}

bool Statement::column_is_null(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

double Statement::column_real(int column) const {
  if (column_is_null(column)) return std::numeric_limits<double>::quiet_NaN();
  return sqlite3_column_double(stmt_, column);
}

std::int64_t Statement::column_int(int column) const { return sqlite3_column_int64(stmt_, column); }

std::string Statement::column_text(int column) const {
  const unsigned char* text = sqlite3_column_text(stmt_, column);
  const int n = sqlite3_column_bytes(stmt_, column);
  if (text == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(n));
}

std::vector<std::byte> Statement::column_blob(int column) const {
  const void* data = sqlite3_column_blob(stmt_, column);
  const int n = sqlite3_column_bytes(stmt_, column);
  std::vector<std::byte> out(static_cast<std::size_t>(n));
  if (n > 0 && data != nullptr) std::memcpy(out.data(), data, out.size());
  return out;
}

// ---------------------------------------------------------------------------------------------------

Transaction::Transaction(Database& db, Kind kind) : db_(db) {
  db_.exec(kind == Kind::immediate ? "BEGIN IMMEDIATE" : "BEGIN");
}

void Transaction::commit() {
  db_.exec("COMMIT");
  open_ = false;
}

Transaction::~Transaction() {
  // After SQLITE_FULL, IOERR or NOMEM SQLite may already have rolled back by itself.
  if (open_ && sqlite3_get_autocommit(db_.handle()) == 0) {
    sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

}  // namespace plans::storage
