#include "storage/schema.h"

#include <string>
#include <vector>

namespace lass::storage {
namespace {

// Samples keep each telemetry sample as its JSON object (every key of the telemetry
// dictionary, api::sample_to_json) in `data`: the dictionary grows without a migration, and t_s
// has its own column for range queries.
const std::vector<const char*>& migrations() {
  static const std::vector<const char*> list = {
      // 1: runs, events, samples, sweeps, idempotency keys.
      R"sql(
CREATE TABLE runs (
  id INTEGER PRIMARY KEY,
  status TEXT NOT NULL,
  created_at TEXT NOT NULL,
  started_at TEXT,
  finished_at TEXT,
  label TEXT NOT NULL DEFAULT '',
  scenario_json TEXT NOT NULL,
  scenario_hash TEXT NOT NULL,
  code_version TEXT NOT NULL,
  progress_t_s REAL NOT NULL DEFAULT 0,
  progress_fraction REAL NOT NULL DEFAULT 0,
  result_json TEXT,
  error TEXT
);
CREATE INDEX runs_status ON runs(status);
CREATE INDEX runs_label ON runs(label);
CREATE TABLE events (
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  seq INTEGER NOT NULL,
  t_s REAL NOT NULL,
  data TEXT NOT NULL,
  PRIMARY KEY (run_id, seq)
) WITHOUT ROWID;
CREATE TABLE samples (
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  seq INTEGER NOT NULL,
  t_s REAL NOT NULL,
  data TEXT NOT NULL,
  PRIMARY KEY (run_id, seq)
) WITHOUT ROWID;
CREATE TABLE sweeps (
  id INTEGER PRIMARY KEY,
  status TEXT NOT NULL,
  created_at TEXT NOT NULL,
  started_at TEXT,
  finished_at TEXT,
  label TEXT NOT NULL DEFAULT '',
  request_json TEXT NOT NULL,
  code_version TEXT NOT NULL,
  progress_fraction REAL NOT NULL DEFAULT 0,
  result_json TEXT,
  error TEXT
);
CREATE TABLE idempotency_keys (
  key TEXT PRIMARY KEY,
  body_hash TEXT NOT NULL,
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE
);
)sql",
  };
  return list;
}

int current_version(Connection& db) {
  db.exec("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
  auto& st = db.prepare("SELECT MAX(version) FROM schema_version");
  int v = 0;
  // Stepped to the end: left on its row, the cached statement would hold a read transaction on
  // the writer connection, and no checkpoint could then copy the WAL back.
  while (st.step())
    if (!st.null_at(0)) v = static_cast<int>(st.int_at(0));
  return v;
}

}  // namespace

int latest_schema_version() {
  return static_cast<int>(migrations().size());
}

void migrate(Connection& db) {
  const int have = current_version(db);
  if (have > latest_schema_version())
    throw StorageError("database schema version " + std::to_string(have) +
                       " is newer than this build (" + std::to_string(latest_schema_version()) +
                       ")");
  for (int v = have; v < latest_schema_version(); ++v) {
    db.exec("BEGIN IMMEDIATE");
    try {
      db.exec(migrations()[static_cast<std::size_t>(v)]);
      db.prepare("INSERT INTO schema_version(version) VALUES (?)", {std::int64_t{v + 1}}).run();
      db.exec("COMMIT");
    } catch (...) {
      db.exec("ROLLBACK");
      throw;
    }
  }
}

}  // namespace lass::storage
