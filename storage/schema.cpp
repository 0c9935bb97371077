#include "storage/schema.h"

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "storage/sample_codec.h"

namespace lass::storage {

const char* const kInsertBlock =
    "INSERT INTO sample_blocks(run_id, first_seq, last_seq, t_min_s, t_max_s, layout_id, data) "
    "VALUES (?, ?, ?, ?, ?, ?, ?)";

std::int64_t layout_id(Connection& db, const std::string& fields_json) {
  db.prepare("INSERT OR IGNORE INTO sample_layouts(fields_json) VALUES (?)", {fields_json}).run();
  auto& st = db.prepare("SELECT id FROM sample_layouts WHERE fields_json=?", {fields_json});
  std::int64_t id = 0;
  while (st.step()) id = st.int_at(0);  // to the end: no read transaction left open
  return id;
}

namespace {

// A migration: its SQL, then (optionally) C++ that moves data, in the same transaction.
struct Migration {
  const char* sql;
  void (*then)(Connection&) = nullptr;
};

void samples_into_blocks(Connection& db);

// Samples (since migration 2): blocks of up to kBlockSamples consecutive samples of one run in
// sample_blocks (storage/sample_codec.h: per sample seq, t_s and each field, numbers as binary64),
// seq and t_s ranges in columns for range queries; each block names its layout in
// sample_layouts (field keys and types in order, JSON), so the telemetry dictionary grows without
// a migration. Events keep their JSON object in `data`. (Migration 1's `samples` held one JSON
// object per row, ~1.2 kB that spilled into an overflow page each; migration 2 moves them.)
const std::vector<Migration>& migrations() {
  static const std::vector<Migration> list = {
      // 1: runs, events, samples, sweeps, idempotency keys.
      {R"sql(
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
)sql"},
      // 2: samples in compact blocks; v1 rows are moved into them and `samples` dropped.
      {R"sql(
CREATE TABLE sample_layouts (
  id INTEGER PRIMARY KEY,
  fields_json TEXT NOT NULL UNIQUE
);
CREATE TABLE sample_blocks (
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  first_seq INTEGER NOT NULL,
  last_seq INTEGER NOT NULL,
  t_min_s REAL NOT NULL,
  t_max_s REAL NOT NULL,
  layout_id INTEGER NOT NULL REFERENCES sample_layouts(id),
  data BLOB NOT NULL,
  PRIMARY KEY (run_id, first_seq)
) WITHOUT ROWID;
)sql",
       samples_into_blocks},
      // 3: a sweep's rows as they are flown (each row's JSON object by its index in the
      // range), so that a sweep cut short keeps them; deleted once the final document is stored.
      {R"sql(
CREATE TABLE sweep_rows (
  sweep_id INTEGER NOT NULL REFERENCES sweeps(id) ON DELETE CASCADE,
  idx INTEGER NOT NULL,
  data TEXT NOT NULL,
  PRIMARY KEY (sweep_id, idx)
) WITHOUT ROWID;
)sql"},
      // 4: Monte Carlo studies (POST /api/studies) live in `sweeps` beside the abort sweeps, one
      // queue, progress, rows and restart rule for both; `kind` tells them apart.
      {R"sql(
ALTER TABLE sweeps ADD COLUMN kind TEXT NOT NULL DEFAULT 'sweep';
CREATE INDEX sweeps_kind ON sweeps(kind, id);
)sql"},
  };
  return list;
}

// Migration 2's data step: each v1 row's JSON object is parsed, its layout taken from its keys
// and value types, and consecutive rows of a run with one layout packed into blocks.
void samples_into_blocks(Connection& db) {
  std::map<std::string, std::int64_t> layout_ids;
  BlockWriter block;
  std::int64_t block_run = 0, block_layout = 0;
  auto write_block = [&] {
    if (block.count() == 0) return;
    const std::string& data = block.data();
    auto& st = db.prepare(kInsertBlock);
    st.bind_int(1, block_run);
    st.bind_int(2, block.first_seq());
    st.bind_int(3, block.last_seq());
    st.bind_real(4, block.t_min());
    st.bind_real(5, block.t_max());
    st.bind_int(6, block_layout);
    st.bind_blob_static(7, data);
    st.run();
    block.clear();
  };
  auto& rows = db.prepare("SELECT run_id, seq, t_s, data FROM samples ORDER BY run_id, seq");
  while (rows.step()) {
    const std::int64_t run = rows.int_at(0), seq = rows.int_at(1);
    const double t_s = rows.real_at(2);
    auto object = nlohmann::json::parse(rows.text_at(3), nullptr, false);
    if (!object.is_object()) object = nlohmann::json::object();  // unreadable: no fields kept
    const auto layout = layout_of(object);
    auto [it, fresh] = layout_ids.try_emplace(layout->fields_json(), 0);
    if (fresh) it->second = layout_id(db, layout->fields_json());
    if (block.count() > 0 &&
        (run != block_run || it->second != block_layout || block.count() >= kBlockSamples))
      write_block();
    if (block.count() == 0) block.clear(layout);
    block_run = run;
    block_layout = it->second;
    block.add(seq, t_s, pack_json(object, *layout));
  }
  write_block();
  db.exec("DROP TABLE samples");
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
      const Migration& m = migrations()[static_cast<std::size_t>(v)];
      db.exec(m.sql);
      if (m.then) m.then(db);
      db.prepare("INSERT INTO schema_version(version) VALUES (?)", {std::int64_t{v + 1}}).run();
      db.exec("COMMIT");
    } catch (...) {
      db.exec("ROLLBACK");
      throw;
    }
  }
}

}  // namespace lass::storage
