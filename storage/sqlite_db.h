#pragma once
// A thin RAII layer over one SQLite connection: prepared statements cached by their SQL text,
// binding by position, and errors as StorageError with SQLite's message.

#include <sqlite3.h>

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace lass::storage {

class StorageError : public std::runtime_error {
 public:
  explicit StorageError(const std::string& what, int code = SQLITE_ERROR)
      : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }  // SQLite's extended result code

 private:
  int code_;
};

// A bound parameter: NULL, integer, real or text.
using Value = std::variant<std::nullptr_t, std::int64_t, double, std::string>;

class Statement;

class Connection {
 public:
  // Opens `path` (created when absent unless read_only), WAL journal, busy_timeout 5 s.
  Connection(const std::string& path, bool read_only);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  void exec(const std::string& sql);  // one or more statements, no results
  // A cached prepared statement, reset and with `args` bound.
  Statement& prepare(const char* sql, const std::vector<Value>& args = {});
  sqlite3* handle() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
  std::map<std::string, std::unique_ptr<Statement>, std::less<>> cache_;
};

class Statement {
 public:
  Statement(sqlite3* db, const char* sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void bind(const std::vector<Value>& args);
  // Binding in place, for the hot paths: after prepare(sql) (which resets and clears).
  void bind_int(int k, std::int64_t v);
  void bind_real(int k, double v);
  // Not copied: `v` must outlive the statement's step()s.
  void bind_text_static(int k, std::string_view v);
  void bind_blob_static(int k, std::string_view v);
  bool step();  // true while a row is available
  void run();   // steps to completion
  std::int64_t int_at(int col) const;
  double real_at(int col) const;
  std::string text_at(int col) const;
  // Valid until the next step() or reset.
  std::string_view blob_at(int col) const;
  bool null_at(int col) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace lass::storage
