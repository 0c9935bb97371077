#include "storage/sqlite_db.h"

namespace lass::storage {
namespace {

[[noreturn]] void fail(sqlite3* db, const std::string& what) {
  throw StorageError(what + ": " + (db ? sqlite3_errmsg(db) : "out of memory"),
                     db ? sqlite3_extended_errcode(db) : SQLITE_NOMEM);
}

}  // namespace

Connection::Connection(const std::string& path, bool read_only) {
  const int flags =
      (read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) |
      SQLITE_OPEN_NOMUTEX;
  if (const int rc = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr); rc != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StorageError("cannot open database " + path + ": " + msg, rc);
  }
  sqlite3_busy_timeout(db_, 5000);
  if (read_only) return;
  try {
    // SQLite silently opens a write-protected file read-only; a writer must not start so.
    if (sqlite3_db_readonly(db_, "main") == 1)
      throw StorageError("cannot open database " + path + " for writing: it is read-only",
                         SQLITE_READONLY);
    exec("PRAGMA journal_mode=WAL");
    // NORMAL is durable across process crashes (kill -9) in WAL mode; only power loss may
    // lose the last transactions, never consistency.
    exec("PRAGMA synchronous=NORMAL");
    exec("PRAGMA foreign_keys=ON");
  } catch (...) {
    sqlite3_close(db_);  // the destructor does not run for a constructor that throws
    throw;
  }
}

Connection::~Connection() {
  cache_.clear();  // every statement finalized before the close (else it fails, leaking)
  sqlite3_close(db_);
}

void Connection::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw StorageError("sql failed: " + msg, sqlite3_extended_errcode(db_));
  }
}

Statement& Connection::prepare(const char* sql, const std::vector<Value>& args) {
  auto it = cache_.find(std::string_view(sql));  // no std::string built on the hot path
  if (it == cache_.end()) it = cache_.emplace(sql, std::make_unique<Statement>(db_, sql)).first;
  it->second->bind(args);
  return *it->second;
}

Statement::Statement(sqlite3* db, const char* sql) : db_(db) {
  if (sqlite3_prepare_v3(db, sql, -1, SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr) != SQLITE_OK)
    fail(db, "prepare");
}

Statement::~Statement() {
  sqlite3_finalize(stmt_);
}

void Statement::bind(const std::vector<Value>& args) {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const int k = static_cast<int>(i) + 1;
    int rc = SQLITE_OK;
    if (std::holds_alternative<std::int64_t>(args[i]))
      rc = sqlite3_bind_int64(stmt_, k, std::get<std::int64_t>(args[i]));
    else if (std::holds_alternative<double>(args[i]))
      rc = sqlite3_bind_double(stmt_, k, std::get<double>(args[i]));
    else if (std::holds_alternative<std::string>(args[i])) {
      const auto& s = std::get<std::string>(args[i]);
      rc = sqlite3_bind_text(stmt_, k, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
    } else
      rc = sqlite3_bind_null(stmt_, k);
    if (rc != SQLITE_OK) fail(db_, "bind");
  }
}

void Statement::bind_int(int k, std::int64_t v) {
  if (sqlite3_bind_int64(stmt_, k, v) != SQLITE_OK) fail(db_, "bind");
}
void Statement::bind_real(int k, double v) {
  if (sqlite3_bind_double(stmt_, k, v) != SQLITE_OK) fail(db_, "bind");
}
void Statement::bind_text_static(int k, std::string_view v) {
  if (sqlite3_bind_text(stmt_, k, v.data(), static_cast<int>(v.size()), SQLITE_STATIC) != SQLITE_OK)
    fail(db_, "bind");
}

void Statement::bind_blob_static(int k, std::string_view v) {
  if (sqlite3_bind_blob(stmt_, k, v.data(), static_cast<int>(v.size()), SQLITE_STATIC) != SQLITE_OK)
    fail(db_, "bind");
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(db_, "step");
}

void Statement::run() {
  while (step()) {
  }
}

std::int64_t Statement::int_at(int col) const {
  return sqlite3_column_int64(stmt_, col);
}
double Statement::real_at(int col) const {
  return sqlite3_column_double(stmt_, col);
}
bool Statement::null_at(int col) const {
  return sqlite3_column_type(stmt_, col) == SQLITE_NULL;
}
std::string Statement::text_at(int col) const {
  const auto* p = sqlite3_column_text(stmt_, col);
  return p ? std::string(reinterpret_cast<const char*>(p),
                         static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col)))
           : std::string();
}

std::string_view Statement::blob_at(int col) const {
  const void* p = sqlite3_column_blob(stmt_, col);
  return p ? std::string_view(static_cast<const char*>(p),
                              static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col)))
           : std::string_view();
}

}  // namespace lass::storage
