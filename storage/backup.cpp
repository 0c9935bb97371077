#include "storage/backup.h"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <thread>
#include <utility>

namespace lass::storage {

namespace fs = std::filesystem;

namespace {

struct CloseDb {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
using DbHandle = std::unique_ptr<sqlite3, CloseDb>;

// Read-write, not created: the copy's own connection closes last, so SQLite removes the WAL and
// shared-memory files it made to read a WAL-mode file.
DbHandle open_existing(const std::string& path) {
  sqlite3* db = nullptr;
  const int rc =
      sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX, nullptr);
  DbHandle h(db);
  if (rc != SQLITE_OK)
    throw StorageError("cannot open " + path + ": " + (db ? sqlite3_errmsg(db) : "out of memory"),
                       rc);
  sqlite3_busy_timeout(db, 5000);
  return h;
}

void remove_with_sidecars(const std::string& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-journal", "-wal", "-shm"}) fs::remove(path + suffix, ec);
}

// The rename itself is durable only once the folder's entry is on disk.
void sync_folder(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

void refuse_unless_valid(const std::string& src, const std::string& dst, bool force) {
  std::error_code ec;
  if (!fs::is_regular_file(src, ec)) throw BackupRefused("--db " + src + ": no such archive file");
  if (fs::exists(dst, ec)) {
    if (fs::equivalent(src, dst, ec))
      throw BackupRefused("--to " + dst + " is the source archive itself");
    if (!fs::is_regular_file(dst, ec))
      throw BackupRefused("--to " + dst + " exists and is not a regular file");
    if (!force)
      throw BackupRefused("--to " + dst +
                          " exists: not overwritten (--force replaces it with the copy)");
  }
  // A server that has DST open keeps its WAL beside it; replacing the file under it would mix
  // the old WAL into the new copy.
  if (fs::exists(dst + "-wal", ec))
    throw BackupRefused("--to " + dst + ": " + dst +
                        "-wal exists (a server may have it open): stop it first, and remove " +
                        dst + "-wal and " + dst + "-shm if it left them");
  const fs::path parent = fs::absolute(dst, ec).parent_path();
  if (!fs::is_directory(parent, ec))
    throw BackupRefused("--to " + dst + ": no such folder " + parent.string());
}

// The statement, or none when SQLite cannot prepare it (its reason then in sqlite3_errmsg).
std::optional<Statement> prepared(sqlite3* db, const char* sql) {
  try {
    return std::optional<Statement>(std::in_place, db, sql);
  } catch (const StorageError&) {
    return std::nullopt;
  }
}

std::int64_t count_runs(sqlite3* db, const std::string& path) {
  auto st = prepared(db, "SELECT COUNT(*) FROM runs");
  if (!st) throw StorageError(path + " is not a LASS archive: " + sqlite3_errmsg(db));
  return st->step() ? st->int_at(0) : 0;
}

void exec(sqlite3* db, const char* sql, const std::string& what) {
  if (sqlite3_exec(db, sql, nullptr, nullptr, nullptr) != SQLITE_OK)
    throw StorageError(what + ": " + sqlite3_errmsg(db), sqlite3_extended_errcode(db));
}

}  // namespace

std::string integrity_check_file(const std::string& path) {
  auto db = open_existing(path);
  auto st = prepared(db.get(), "PRAGMA integrity_check");
  if (!st) return sqlite3_errmsg(db.get());  // not a database at all: that is the finding
  std::string out;
  try {
    while (st->step()) {
      if (!out.empty()) out.push_back('\n');
      out.append(st->text_at(0));
    }
  } catch (const StorageError&) {  // a page too damaged to walk: SQLite's error is the finding
    if (!out.empty()) out.push_back('\n');
    out.append(sqlite3_errmsg(db.get()));
  }
  return out;
}

BackupSummary backup_archive(const std::string& src, const std::string& dst,
                             const BackupOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  refuse_unless_valid(src, dst, options.force);
  const std::string tmp = dst + ".tmp-" + std::to_string(::getpid());
  remove_with_sidecars(tmp);
  BackupSummary out;
  try {
    {
      // The source's read transaction spans every step: the copy is one snapshot, and the
      // backup does not restart each time the server commits (it would, read step by step,
      // and might never finish under a steady writer). In WAL mode the writer goes on; only
      // checkpoints wait past this snapshot until the copy is done.
      Connection source(src, /*read_only=*/true);
      source.exec("BEGIN");
      count_runs(source.handle(), src);  // opens the snapshot; no archive, no backup

      sqlite3* raw = nullptr;
      const int rc = sqlite3_open_v2(
          tmp.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
          nullptr);
      DbHandle copy(raw);
      if (rc != SQLITE_OK)
        throw StorageError(
            "cannot create " + tmp + ": " + (raw ? sqlite3_errmsg(raw) : "out of memory"), rc);
      sqlite3_backup* b = sqlite3_backup_init(copy.get(), "main", source.handle(), "main");
      if (!b) throw StorageError("backup of " + src + ": " + sqlite3_errmsg(copy.get()));
      auto busy_since = std::chrono::steady_clock::now();
      int step_rc;
      for (;;) {
        step_rc = sqlite3_backup_step(b, options.pages_per_step);
        ++out.steps;
        if (step_rc == SQLITE_DONE) break;
        if (step_rc == SQLITE_OK) {
          busy_since = std::chrono::steady_clock::now();
        } else if (step_rc == SQLITE_BUSY || step_rc == SQLITE_LOCKED) {
          if (std::chrono::steady_clock::now() - busy_since > options.busy_limit) break;
        } else {
          break;
        }
        std::this_thread::sleep_for(options.pause);
      }
      out.pages = sqlite3_backup_pagecount(b);
      sqlite3_backup_finish(b);
      if (step_rc != SQLITE_DONE)
        throw StorageError("backup of " + src + " stopped: " + sqlite3_errstr(step_rc), step_rc);
      source.exec("COMMIT");
      Statement page_size(copy.get(), "PRAGMA page_size");
      if (page_size.step()) out.page_size_bytes = page_size.int_at(0);
    }
    out.integrity = integrity_check_file(tmp);
    if (out.integrity != "ok")
      throw StorageError("the copy fails PRAGMA integrity_check (" + dst +
                         " left as it was): " + out.integrity.substr(0, 500));
    {
      auto copy = open_existing(tmp);
      out.runs = count_runs(copy.get(), tmp);
      // The copy carries the source's WAL flag; folded back, no -wal or -shm is left beside it.
      exec(copy.get(), "PRAGMA wal_checkpoint(TRUNCATE)", "checkpoint of " + tmp);
    }
    fs::rename(tmp, dst);
    sync_folder(fs::absolute(dst).parent_path());
  } catch (...) {
    remove_with_sidecars(tmp);
    throw;
  }
  out.size_bytes = static_cast<std::int64_t>(fs::file_size(dst));
  out.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace lass::storage
