#pragma once
// An online copy of a run archive (`lass backup`, docs/operations.md): SQLite's backup API reads
// the source under one read transaction, so the copy is the archive as of one instant while a
// server keeps writing to it (WAL: a reader never blocks the writer).

#include <chrono>
#include <cstdint>
#include <string>

#include "storage/sqlite_db.h"

namespace lass::storage {

// A backup that will not start: DST is SRC, DST exists without `force`, SRC is missing.
class BackupRefused : public StorageError {
 public:
  using StorageError::StorageError;
};

struct BackupOptions {
  bool force = false;        // replace an existing DST
  int pages_per_step = 256;  // pages copied per sqlite3_backup_step (1 MiB at 4 KiB pages)
  std::chrono::milliseconds pause{2};            // between steps: the writer's I/O goes first
  std::chrono::milliseconds busy_limit{30'000};  // SQLITE_BUSY/LOCKED for this long: give up
};

struct BackupSummary {
  std::int64_t pages = 0;
  std::int64_t page_size_bytes = 0;
  std::int64_t size_bytes = 0;  // of DST
  std::int64_t runs = 0;        // rows of `runs` in the copy
  int steps = 0;
  std::string integrity;  // PRAGMA integrity_check of the copy: "ok" when sound
  double elapsed_s = 0;
};

// Copies `src` to `dst`: into DST.tmp-PID beside DST, checked with PRAGMA integrity_check, then
// renamed over DST (DST is never left half written). Throws BackupRefused before touching
// anything, StorageError when the copy fails or its integrity check is not "ok" (DST untouched).
BackupSummary backup_archive(const std::string& src, const std::string& dst,
                             const BackupOptions& options = {});

// PRAGMA integrity_check of the file at `path`, its lines joined by '\n' ("ok" when sound).
std::string integrity_check_file(const std::string& path);

}  // namespace lass::storage
