#include "storage/store.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <future>
#include <iostream>
#include <utility>

#include "storage/schema.h"

namespace lass::storage {
namespace {

constexpr std::size_t kMaxBatch = 2000;  // writes per transaction
// Pause after a batch lost to a storage failure before the next attempt (retried final states).
constexpr auto kRetryPause = std::chrono::milliseconds(200);

// The WAL's bound. SQLite's own checkpoint (PASSIVE, past 4 MiB of frames) never waits for
// readers; should readers ever keep it from rewinding the WAL, past kWalRestartBytes a RESTART
// checkpoint waits (busy timeout) for the readers of old frames, so the next commit rewinds it, and
// journal_size_limit truncates the file. (The soak of 10,000 runs once grew a 2.8 GB WAL: the
// writer held a read transaction through statements left on a row; see open_writer.)
// Both bounds are in bytes, so they hold for any page size (the hook's argument).
constexpr std::int64_t kWalRestartBytes = 64 << 20;
constexpr std::int64_t kWalPassiveBytes = 4 << 20;  // about SQLite's default, 1000 frames of 4 KiB
constexpr const char* kJournalSizeLimit = "PRAGMA journal_size_limit=67108864";

int checkpoint_hook(void* page_size, sqlite3* db, const char* name, int frames) {
  const auto bytes = static_cast<std::int64_t>(frames) * reinterpret_cast<std::intptr_t>(page_size);
  if (bytes >= kWalRestartBytes)
    sqlite3_wal_checkpoint_v2(db, name, SQLITE_CHECKPOINT_RESTART, nullptr, nullptr);
  else if (bytes >= kWalPassiveBytes)  // SQLite's default, which this hook replaces
    sqlite3_wal_checkpoint_v2(db, name, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
  return SQLITE_OK;
}

// Why a write failed, in words fit for a client: SQLite's own messages may name paths.
std::string describe(int code) {
  switch (code & 0xff) {
    case SQLITE_READONLY:
      return "the archive is read-only";
    case SQLITE_FULL:
      return "the archive's disk is full";
    case SQLITE_IOERR:
      return "the archive had an I/O error";
    case SQLITE_CANTOPEN:
    case SQLITE_PERM:
      return "the archive cannot be opened for writing";
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return "the archive is locked by another process";
    default:
      return "the archive rejected the write";
  }
}

// Failures of the archive rather than of one statement: they may pass, so final states retry.
bool storage_failure(int code) {
  switch (code & 0xff) {
    case SQLITE_READONLY:
    case SQLITE_FULL:
    case SQLITE_IOERR:
    case SQLITE_CANTOPEN:
    case SQLITE_PERM:
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
    case SQLITE_NOMEM:
      return true;
    default:
      return false;
  }
}

const char* kRunColumns =
    "id, status, created_at, IFNULL(started_at,''), IFNULL(finished_at,''), label, "
    "scenario_json, scenario_hash, code_version, progress_t_s, progress_fraction, "
    "IFNULL(result_json,''), IFNULL(error,'')";

RunRecord read_run(const Statement& st) {
  RunRecord r;
  r.id = st.int_at(0);
  r.status = st.text_at(1);
  r.created_at = st.text_at(2);
  r.started_at = st.text_at(3);
  r.finished_at = st.text_at(4);
  r.label = st.text_at(5);
  r.scenario_json = st.text_at(6);
  r.scenario_hash = st.text_at(7);
  r.code_version = st.text_at(8);
  r.progress_t_s = st.real_at(9);
  r.progress_fraction = st.real_at(10);
  r.result_json = st.text_at(11);
  r.error = st.text_at(12);
  return r;
}

}  // namespace

std::string now_iso8601() {
  const auto now = std::chrono::system_clock::now();
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf;
}

class Store::ReaderLease {
 public:
  explicit ReaderLease(Store& s) : store_(s), conn_(s.acquire_reader()) {}
  // A cached statement left on a row keeps its read transaction, and so a stale WAL snapshot, open
  // on the pooled connection; reset them all before the connection goes back to the pool.
  ~ReaderLease() {
    sqlite3* h = conn_->handle();
    for (sqlite3_stmt* s = sqlite3_next_stmt(h, nullptr); s; s = sqlite3_next_stmt(h, s))
      sqlite3_reset(s);
    store_.release_reader(std::move(conn_));
  }
  Connection* operator->() { return conn_.get(); }
  Connection& operator*() { return *conn_; }

 private:
  Store& store_;
  std::unique_ptr<Connection> conn_;
};

Store::Store(const std::string& path, std::size_t max_queued)
    : path_(path), max_queued_(std::max<std::size_t>(max_queued, 1)) {
  try {
    open_writer();
  } catch (const StorageError& e) {
    // Cannot be written (write-protected file or folder, full disk): serve it read-only if it
    // can be read, otherwise fail with the writer's reason.
    bool readable = true;
    try {
      ReaderLease db(*this);
      auto& st = db->prepare("SELECT IFNULL(MAX(id),0) FROM runs");
      st.step();
      next_id_ = st.int_at(0) + 1;
      auto& sw = db->prepare("SELECT IFNULL(MAX(id),0) FROM sweeps");
      sw.step();
      next_sweep_id_ = sw.int_at(0) + 1;
    } catch (const StorageError&) {
      readable = false;
    }
    if (!readable) throw;
    std::cerr << "lass storage: " << e.what()
              << "; serving the archive read-only until it can be written\n";
    failing_ = true;
  }
  writer_ = std::thread([this] { writer_loop(); });
}

// Opens the read-write connection (the writer thread's, or the constructor's). The first time,
// runs a previous process left queued or running are marked interrupted.
void Store::open_writer() {
  auto db = std::make_unique<Connection>(path_, false);
  db->exec(kJournalSizeLimit);
  std::intptr_t page_size = 4096;
  {
    auto& st = db->prepare("PRAGMA page_size");
    while (st.step()) page_size = static_cast<std::intptr_t>(st.int_at(0));
  }
  sqlite3_wal_hook(db->handle(), checkpoint_hook, reinterpret_cast<void*>(page_size));
  migrate(*db);
  // A previous process that stopped without finishing (crash, kill -9). A study `importing` in
  // parts is left as it is: its client drives it, and resumes from the rows it has.
  if (!writer_opened_) {
    db->exec("BEGIN IMMEDIATE");
    db->prepare(
          "UPDATE runs SET status='interrupted', finished_at=?, "
          "error='the server stopped before the run finished' "
          "WHERE status IN ('queued','running')",
          {now_iso8601()})
        .run();
    interrupted_on_open_ = sqlite3_changes(db->handle());
    db->prepare(
          "UPDATE sweeps SET status='interrupted', finished_at=?, "
          "error=CASE status WHEN 'running' THEN 'the server stopped during the ' || kind ELSE "
          "'the server stopped before the ' || kind || ' started' END "
          "WHERE status IN ('queued','running')",
          {now_iso8601()})
        .run();
    db->exec("COMMIT");
  }
  // Stepped to the end: a cached statement left on its row keeps a read transaction open on
  // the writer, and then no checkpoint can copy the WAL back (it grew without bound).
  auto max_id = [&db](const char* sql) {
    auto& st = db->prepare(sql);
    std::int64_t v = 0;
    while (st.step()) v = st.int_at(0);
    return v;
  };
  const std::int64_t runs_max = max_id("SELECT IFNULL(MAX(id),0) FROM runs");
  const std::int64_t sweeps_max = max_id("SELECT IFNULL(MAX(id),0) FROM sweeps");
  {
    std::lock_guard lock(id_mutex_);
    next_id_ = std::max(next_id_, runs_max + 1);
    next_sweep_id_ = std::max(next_sweep_id_, sweeps_max + 1);
  }
  writer_db_ = std::move(db);
  writer_opened_ = true;
  layout_ids_.clear();  // ids are looked up again on the new connection
  last_layout_.reset();
}

Store::~Store() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  writer_.join();
  readers_.clear();
  if (!writer_db_) return;
  try {
    writer_db_->exec("PRAGMA wal_checkpoint(TRUNCATE)");
  } catch (const StorageError&) {
    // a reader elsewhere holds the WAL; the next open checkpoints it
  }
}

std::optional<std::string> Store::run_write_failed(std::int64_t id) const {
  std::lock_guard lock(failed_mutex_);
  auto it = failed_runs_.find(id);
  if (it == failed_runs_.end()) return std::nullopt;
  return it->second;
}

void Store::note_lost(std::int64_t run_id, int code) {
  std::lock_guard lock(failed_mutex_);
  failed_runs_.emplace(run_id, describe(code));
}

// The next id of a table (runs or sweeps), allocated before the insert is queued.
std::int64_t Store::take_id(std::int64_t& counter) {
  std::lock_guard lock(id_mutex_);
  return counter++;
}

// Queues a write and blocks until the writer thread has committed it; throws WriteFailed when
// it was not.
void Store::apply_and_wait(std::function<void(Connection&)> apply) {
  auto done = std::make_shared<std::promise<void>>();
  auto fut = done->get_future();
  Op op{std::move(apply), {}};
  op.result = [done](const OpError* e) {
    if (!e) return done->set_value();
    done->set_exception(std::make_exception_ptr(WriteFailed(describe(e->code), e->code)));
  };
  enqueue(std::move(op));
  fut.get();
}

// Waits while the queue is full (backpressure to the producer), except on the writer thread,
// which empties it.
void Store::enqueue(Op op) {
  {
    std::unique_lock lock(mutex_);
    if (std::this_thread::get_id() != writer_.get_id())
      space_cv_.wait(lock, [this] { return queue_.size() < max_queued_; });
    queue_.push_back(std::move(op));
  }
  cv_.notify_one();
}

void Store::observe(std::function<void(const BatchReport&)> observer) {
  auto p = std::make_shared<const std::function<void(const BatchReport&)>>(std::move(observer));
  std::lock_guard lock(mutex_);
  observer_ = std::move(p);
}

std::size_t Store::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

// The writer's id of a layout, inserted into sample_layouts when new (in the batch's transaction).
std::int64_t Store::writer_layout_id(const std::shared_ptr<const SampleLayout>& layout) {
  if (layout == last_layout_) return last_layout_id_;
  const std::string& key = layout->fields_json();
  auto it = layout_ids_.find(key);
  if (it == layout_ids_.end()) it = layout_ids_.emplace(key, layout_id(*writer_db_, key)).first;
  last_layout_ = layout;
  last_layout_id_ = it->second;
  return it->second;
}

// One transaction for the batch; each op's error (nullopt: committed). A statement error that
// leaves the transaction open costs that write only (for a block of samples, the block's); one that
// ends it (a full disk, I/O error, read-only file may roll the whole transaction back), or a failed
// BEGIN or COMMIT, costs all. Samples are held per run and written as blocks: when a run's block is
// full, its seq or layout changes, and before any other write (which may read them, as finish_run
// reads run_write_failed, or delete them).
std::vector<std::optional<Store::OpError>> Store::commit(std::vector<Op>& batch) {
  std::vector<std::optional<OpError>> errors(batch.size());
  std::optional<OpError> whole;
  auto failed = [&](const StorageError& e, const std::size_t* ops, std::size_t n) {
    const OpError err{e.what(), e.code()};
    if (sqlite3_get_autocommit(writer_db_->handle())) {
      whole = err;
      return;
    }
    // Those writes only; storage failures are logged once per outage (writer_loop).
    if (!storage_failure(e.code())) std::cerr << "lass storage: " << e.what() << "\n";
    for (std::size_t k = 0; k < n; ++k) {
      errors[ops[k]] = err;
      // Noted now, so that a final state later in this batch already sees it.
      const Op& op = batch[ops[k]];
      if (op.run_id != 0 && !op.retry) note_lost(op.run_id, e.code());
    }
  };
  struct OpenBlock {
    BlockWriter block;
    std::int64_t layout_id = 0;
    std::vector<std::size_t> ops;
  };
  std::map<std::int64_t, OpenBlock> open;  // by run
  auto write_block = [&](std::int64_t run, OpenBlock& b) {
    if (b.block.count() == 0) return;
    try {
      const std::string& data = b.block.data();
      auto& st = writer_db_->prepare(kInsertBlock);
      st.bind_int(1, run);
      st.bind_int(2, b.block.first_seq());
      st.bind_int(3, b.block.last_seq());
      st.bind_real(4, b.block.t_min());
      st.bind_real(5, b.block.t_max());
      st.bind_int(6, b.layout_id);
      st.bind_blob_static(7, data);
      st.run();
    } catch (const StorageError& e) {
      failed(e, b.ops.data(), b.ops.size());
    }
    b.block.clear();
    b.ops.clear();
  };
  auto write_all = [&] {
    for (auto& [run, b] : open)
      if (!whole) write_block(run, b);
  };
  try {
    if (!writer_db_) open_writer();
    writer_db_->exec("BEGIN IMMEDIATE");
    for (std::size_t i = 0; i < batch.size() && !whole; ++i) {
      Op& op = batch[i];
      if (op.layout) {
        std::int64_t layout = 0;
        try {
          layout = writer_layout_id(op.layout);
        } catch (const StorageError& e) {
          failed(e, &i, 1);
          continue;
        }
        OpenBlock& b = open[op.run_id];
        if (b.block.count() > 0 && (layout != b.layout_id || op.seq <= b.block.last_seq() ||
                                    b.block.count() >= kBlockSamples))
          write_block(op.run_id, b);
        if (whole) break;
        if (b.block.count() == 0 && b.block.layout() != op.layout) b.block.clear(op.layout);
        b.layout_id = layout;
        b.block.add(op.seq, op.t_s, op.fields);
        b.ops.push_back(i);
        continue;
      }
      write_all();
      if (whole) break;
      try {
        op.apply(*writer_db_);
      } catch (const StorageError& e) {
        failed(e, &i, 1);
      }
    }
    if (!whole) write_all();
    if (!whole) writer_db_->exec("COMMIT");
  } catch (const StorageError& e) {
    whole = OpError{e.what(), e.code()};
  }
  if (whole) {
    if (writer_db_ && !sqlite3_get_autocommit(writer_db_->handle())) {
      try {
        writer_db_->exec("ROLLBACK");
      } catch (const StorageError&) {
      }
    }
    layout_ids_.clear();  // layouts inserted by this batch are gone with it
    last_layout_.reset();
    for (std::size_t i = 0; i < batch.size(); ++i) {
      errors[i] = whole;
      if (batch[i].run_id != 0 && !batch[i].retry) note_lost(batch[i].run_id, whole->code);
    }
  }
  return errors;
}

void Store::writer_loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty() && stopping_) return;
    std::vector<Op> batch;
    while (!queue_.empty() && batch.size() < kMaxBatch) {
      batch.push_back(std::move(queue_.front()));
      queue_.pop_front();
    }
    const bool last_chance = stopping_;
    const auto observer = observer_;
    lock.unlock();
    space_cv_.notify_all();
    const auto started = std::chrono::steady_clock::now();
    const auto errors = commit(batch);
    if (observer) {
      const auto failed = static_cast<std::size_t>(
          std::count_if(errors.begin(), errors.end(), [](const auto& e) { return e.has_value(); }));
      (*observer)(
          {batch.size(), failed,
           std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()});
    }
    std::vector<Op> again;  // final states, retried after a storage failure
    std::optional<OpError> failure;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      Op& op = batch[i];
      const bool storage = errors[i] && storage_failure(errors[i]->code);
      if (storage && !failure) failure = errors[i];
      if (storage && op.retry && !last_chance) {
        again.push_back(std::move(op));
        continue;
      }
      if (op.result) op.result(errors[i] ? &*errors[i] : nullptr);
      if (op.committed) op.committed();
    }
    if (failure.has_value() != failing_) {  // log the start and the end of an outage only
      failing_ = failure.has_value();
      if (failing_)
        std::cerr << "lass storage: writes failing: " << failure->what << "\n";
      else
        std::cerr << "lass storage: writes succeed again\n";
    }
    lock.lock();
    for (auto it = again.rbegin(); it != again.rend(); ++it) queue_.push_front(std::move(*it));
    if (failure) cv_.wait_for(lock, kRetryPause, [this] { return stopping_; });
  }
}

std::int64_t Store::create_run(const std::string& label, const std::string& scenario_json,
                               const std::string& scenario_hash, const std::string& code_version,
                               const std::string& idempotency_key, const std::string& body_hash) {
  const std::int64_t id = take_id(next_id_);
  const std::string created = now_iso8601();
  apply_and_wait([=](Connection& db) {
    db.prepare(
          "INSERT INTO runs(id, status, created_at, label, scenario_json, "
          "scenario_hash, code_version) VALUES (?, 'queued', ?, ?, ?, ?, ?)",
          {id, created, label, scenario_json, scenario_hash, code_version})
        .run();
    if (!idempotency_key.empty())
      db.prepare("INSERT INTO idempotency_keys(key, body_hash, run_id) VALUES (?, ?, ?)",
                 {idempotency_key, body_hash, id})
          .run();
  });
  return id;
}

void Store::mark_running(std::int64_t id) {
  const std::string t = now_iso8601();
  enqueue({[=](Connection& db) {
             db.prepare("UPDATE runs SET status='running', started_at=? WHERE id=?", {t, id}).run();
           },
           {},
           id});
}

void Store::add_sample(std::int64_t id, std::int64_t seq, const Sample& s) {
  Op op{{}, {}, id};
  op.layout = SampleLayout::dictionary();
  op.seq = seq;
  op.t_s = s.t_s;
  op.fields = pack_sample(s);
  enqueue(std::move(op));
}

void Store::add_sample(std::int64_t id, const StoredSample& s) {
  Op op{{}, {}, id};
  op.layout = s.layout;
  op.seq = s.seq;
  op.t_s = s.t_s;
  op.fields = pack_stored(s);
  enqueue(std::move(op));
}

void Store::add_event(std::int64_t id, std::int64_t seq, double t_s, std::string data) {
  // Bound in place: the JSON text is neither copied into a Value nor by SQLite (it lives in the
  // op until the statement has run).
  enqueue({[=, data = std::move(data)](Connection& db) {
             auto& st =
                 db.prepare("INSERT INTO events(run_id, seq, t_s, data) VALUES (?, ?, ?, ?)");
             st.bind_int(1, id);
             st.bind_int(2, seq);
             st.bind_real(3, t_s);
             st.bind_text_static(4, data);
             st.run();
           },
           {},
           id});
}

void Store::set_progress(std::int64_t id, double t_s, double fraction) {
  enqueue({[=](Connection& db) {
             db.prepare("UPDATE runs SET progress_t_s=?, progress_fraction=? WHERE id=?",
                        {t_s, fraction, id})
                 .run();
           },
           {},
           id});
}

void Store::finish_run(std::int64_t id, const std::string& status, const std::string& result_json,
                       const std::string& error, std::function<void()> committed) {
  const std::string t = now_iso8601();
  Op op{[=, this](Connection& db) {
          std::string st = status, result = result_json, why = error;
          if (!result.empty()) {  // a success; not when the archive lost part of the run
            if (auto lost = run_write_failed(id)) {
              st = "failed";
              result.clear();
              why = "the run's telemetry could not be stored: " + *lost;
            }
          }
          db.prepare("UPDATE runs SET status=?, finished_at=?, result_json=?, error=? WHERE id=?",
                     {st, t, result.empty() ? Value{nullptr} : Value{result},
                      why.empty() ? Value{nullptr} : Value{why}, id})
              .run();
        },
        [this, id, committed = std::move(committed)] {
          {
            std::lock_guard lock(failed_mutex_);
            failed_runs_.erase(id);
          }
          if (committed) committed();
        },
        id, /*retry=*/true};
  enqueue(std::move(op));
}

std::int64_t Store::create_sweep(const std::string& label, const std::string& request_json,
                                 const std::string& code_version, const std::string& kind,
                                 const std::string& status, const std::string& result_json) {
  const std::int64_t id = take_id(next_sweep_id_);
  const std::string created = now_iso8601();
  apply_and_wait([=](Connection& db) {
    db.prepare(
          "INSERT INTO sweeps(id, status, created_at, started_at, label, request_json, "
          "code_version, kind, result_json) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
          {id, status, created, status == "queued" ? Value{nullptr} : Value{created}, label,
           request_json, code_version, kind,
           result_json.empty() ? Value{nullptr} : Value{result_json}})
        .run();
  });
  return id;
}

void Store::update_sweep(std::int64_t id, const std::string& status, double fraction,
                         const std::string& result_json, const std::string& error) {
  const std::string t = now_iso8601();
  enqueue({[=](Connection& db) {
             const bool running = status == "running" || status == "importing";
             db.prepare(
                   "UPDATE sweeps SET status=?, progress_fraction=?, "
                   "started_at=CASE WHEN ? AND started_at IS NULL THEN ? ELSE started_at END, "
                   "finished_at=CASE WHEN ? THEN finished_at ELSE ? END, "
                   "result_json=COALESCE(?, result_json), error=COALESCE(?, error) WHERE id=?",
                   {status, fraction, std::int64_t{running}, t, std::int64_t{running}, t,
                    result_json.empty() ? Value{nullptr} : Value{result_json},
                    error.empty() ? Value{nullptr} : Value{error}, id})
                 .run();
             if (!running && !result_json.empty())  // the document has every row
               db.prepare("DELETE FROM sweep_rows WHERE sweep_id=?", {id}).run();
           },
           {},
           0,
           /*retry=*/status != "running" && status != "importing"});
}

void Store::add_sweep_rows(std::int64_t id,
                           std::vector<std::pair<std::int64_t, std::string>> rows) {
  if (rows.empty()) return;
  enqueue({[id, rows = std::move(rows)](Connection& db) {
             for (const auto& [idx, data] : rows)
               db.prepare("INSERT OR REPLACE INTO sweep_rows(sweep_id, idx, data) VALUES (?, ?, ?)",
                          {id, idx, data})
                   .run();
           },
           {}});
}

std::vector<std::pair<std::int64_t, std::string>> Store::sweep_rows(std::int64_t id) {
  ReaderLease db(*this);
  auto& st = db->prepare("SELECT idx, data FROM sweep_rows WHERE sweep_id=? ORDER BY idx", {id});
  std::vector<std::pair<std::int64_t, std::string>> out;
  while (st.step()) out.emplace_back(st.int_at(0), st.text_at(1));
  return out;
}

std::vector<std::pair<std::int64_t, std::string>> Store::sweep_rows(std::int64_t id,
                                                                    std::int64_t first,
                                                                    std::int64_t limit) {
  ReaderLease db(*this);
  auto& st = db->prepare(
      "SELECT idx, data FROM sweep_rows WHERE sweep_id=? AND idx>=? ORDER BY idx LIMIT ?",
      {id, first, limit});
  std::vector<std::pair<std::int64_t, std::string>> out;
  while (st.step()) out.emplace_back(st.int_at(0), st.text_at(1));
  return out;
}

std::int64_t Store::sweep_rows_end(std::int64_t id) {
  ReaderLease db(*this);
  auto& st = db->prepare("SELECT IFNULL(MAX(idx)+1, 0) FROM sweep_rows WHERE sweep_id=?", {id});
  std::int64_t end = 0;
  while (st.step()) end = st.int_at(0);
  return end;
}

std::vector<std::string> Store::document_array(std::int64_t id, const std::string& path,
                                               std::int64_t first, std::int64_t limit) {
  ReaderLease db(*this);
  auto& st = db->prepare(
      "SELECT e.value FROM sweeps, json_each(sweeps.result_json, ?) AS e WHERE sweeps.id=? "
      "LIMIT ? OFFSET ?",
      {path, id, limit, first});
  std::vector<std::string> out;
  while (st.step()) out.push_back(st.text_at(0));
  return out;
}

std::int64_t Store::document_array_length(std::int64_t id, const std::string& path) {
  ReaderLease db(*this);
  auto& st = db->prepare(
      "SELECT IFNULL(json_array_length(result_json, ?), 0) FROM sweeps WHERE id=?", {path, id});
  std::int64_t n = 0;
  while (st.step()) n = st.int_at(0);
  return n;
}

namespace {

// The columns of a SweepRecord, its document (result_json) last: a listing leaves it out.
constexpr const char* kSweepColumns =
    "id, status, created_at, IFNULL(started_at,''), IFNULL(finished_at,''), label, "
    "request_json, code_version, progress_fraction, IFNULL(error,''), kind";

SweepRecord sweep_record(Statement& st) {
  SweepRecord r;
  r.id = st.int_at(0);
  r.status = st.text_at(1);
  r.created_at = st.text_at(2);
  r.started_at = st.text_at(3);
  r.finished_at = st.text_at(4);
  r.label = st.text_at(5);
  r.request_json = st.text_at(6);
  r.code_version = st.text_at(7);
  r.progress_fraction = st.real_at(8);
  r.error = st.text_at(9);
  r.kind = st.text_at(10);
  return r;
}

}  // namespace

std::optional<SweepRecord> Store::sweep(std::int64_t id) {
  ReaderLease db(*this);
  static const std::string sql =
      std::string("SELECT ") + kSweepColumns + ", IFNULL(result_json,'') FROM sweeps WHERE id=?";
  auto& st = db->prepare(sql.c_str(), {id});
  if (!st.step()) return std::nullopt;
  SweepRecord r = sweep_record(st);
  r.result_json = st.text_at(11);
  while (st.step()) {
  }  // to the end: no read transaction left open
  return r;
}

std::vector<SweepRecord> Store::sweeps(const SweepQuery& q) {
  ReaderLease db(*this);
  static const std::string sql =
      std::string("SELECT ") + kSweepColumns +
      " FROM sweeps WHERE kind=? AND (?=0 OR id<?) ORDER BY id DESC LIMIT ?";
  auto& st = db->prepare(sql.c_str(), {q.kind, q.before_id, q.before_id, std::int64_t{q.limit}});
  std::vector<SweepRecord> out;
  while (st.step()) out.push_back(sweep_record(st));
  return out;
}

void Store::delete_run(std::int64_t id) {
  apply_and_wait([=](Connection& db) {
    db.prepare("DELETE FROM idempotency_keys WHERE run_id=?", {id}).run();
    db.prepare("DELETE FROM sample_blocks WHERE run_id=?", {id}).run();
    db.prepare("DELETE FROM events WHERE run_id=?", {id}).run();
    db.prepare("DELETE FROM runs WHERE id=?", {id}).run();
  });
}

void Store::flush() {
  try {
    apply_and_wait([](Connection&) {});
  } catch (const WriteFailed&) {
    // flush only waits; the writes that failed were reported where they were made
  }
}

std::unique_ptr<Connection> Store::acquire_reader() {
  {
    std::lock_guard lock(readers_mutex_);
    if (!readers_.empty()) {
      auto c = std::move(readers_.back());
      readers_.pop_back();
      return c;
    }
  }
  return std::make_unique<Connection>(path_, true);
}

void Store::release_reader(std::unique_ptr<Connection> c) {
  std::lock_guard lock(readers_mutex_);
  if (readers_.size() < 8) readers_.push_back(std::move(c));
}

std::optional<RunRecord> Store::run(std::int64_t id) {
  ReaderLease db(*this);
  static const std::string sql = std::string("SELECT ") + kRunColumns + " FROM runs WHERE id=?";
  auto& st = db->prepare(sql.c_str(), {id});
  if (!st.step()) return std::nullopt;
  return read_run(st);
}

std::vector<RunRecord> Store::runs(const RunQuery& q) {
  ReaderLease db(*this);
  static const std::string sql = std::string("SELECT ") + kRunColumns +
                                 " FROM runs WHERE (?1 = '' OR status = ?1) AND "
                                 "(?2 = '' OR label = ?2) AND (?3 = 0 OR id < ?3) "
                                 "ORDER BY id DESC LIMIT ?4";
  auto& st = db->prepare(sql.c_str(), {q.status, q.label, q.before_id, std::int64_t{q.limit}});
  std::vector<RunRecord> out;
  while (st.step()) out.push_back(read_run(st));
  return out;
}

// A layout by id, as readers see it; cached (a committed layout never changes).
std::shared_ptr<const SampleLayout> Store::stored_layout(Connection& db, std::int64_t id) {
  {
    std::lock_guard lock(layouts_mutex_);
    if (auto it = layouts_.find(id); it != layouts_.end()) return it->second;
  }
  auto& st = db.prepare("SELECT fields_json FROM sample_layouts WHERE id=?", {id});
  if (!st.step()) throw StorageError("a sample block names a missing layout", SQLITE_CORRUPT);
  auto layout = SampleLayout::from_json(st.text_at(0));
  while (st.step()) {
  }
  std::lock_guard lock(layouts_mutex_);
  return layouts_.emplace(id, std::move(layout)).first->second;
}

// The blocks that may hold a wanted sample (seq and time ranges overlap), in seq order, decoded
// until `limit` samples were taken.
std::vector<StoredSample> Store::samples(std::int64_t id, double from_s, double to_s,
                                         std::int64_t after_seq, int limit) {
  ReaderLease db(*this);
  auto& st = db->prepare(
      "SELECT layout_id, data FROM sample_blocks WHERE run_id=? AND last_seq>? AND t_max_s>=? "
      "AND t_min_s<=? ORDER BY first_seq",
      {id, after_seq, from_s, to_s});
  std::vector<StoredSample> out;
  const auto full = [&] { return limit >= 0 && out.size() >= static_cast<std::size_t>(limit); };
  const std::function<int(std::int64_t, double)> keep = [&](std::int64_t seq, double t_s) {
    if (full()) return -1;
    return seq > after_seq && t_s >= from_s && t_s <= to_s ? 1 : 0;
  };
  while (!full() && st.step()) {
    const auto layout = stored_layout(*db, st.int_at(0));
    if (!decode_block(st.blob_at(1), layout, keep, out)) break;
  }
  // Blocks of a run do not overlap when its seqs ascended as written (add_sample).
  if (!std::is_sorted(out.begin(), out.end(),
                      [](const auto& a, const auto& b) { return a.seq < b.seq; }))
    std::stable_sort(out.begin(), out.end(),
                     [](const auto& a, const auto& b) { return a.seq < b.seq; });
  return out;
}

// Blocks do not overlap when a run's seqs ascended as written (add_sample): the last block that
// holds a wanted sample holds the last one.
std::optional<double> Store::last_sample_t(std::int64_t id, double from_s, double to_s) {
  ReaderLease db(*this);
  auto& st = db->prepare(
      "SELECT layout_id, data FROM sample_blocks WHERE run_id=? AND t_max_s>=? AND t_min_s<=? "
      "ORDER BY first_seq DESC",
      {id, from_s, to_s});
  std::optional<std::pair<std::int64_t, double>> last;  // (seq, t_s)
  const std::function<int(std::int64_t, double)> keep = [&](std::int64_t seq, double t_s) {
    if (t_s >= from_s && t_s <= to_s && (!last || seq > last->first)) last = {seq, t_s};
    return 0;  // nothing to decode: the seq and time are enough
  };
  std::vector<StoredSample> none;
  while (!last && st.step())
    decode_block(st.blob_at(1), stored_layout(*db, st.int_at(0)), keep, none);
  if (!last) return std::nullopt;
  return last->second;
}

std::vector<Row> Store::events(std::int64_t id) {
  ReaderLease db(*this);
  auto& st = db->prepare("SELECT seq, t_s, data FROM events WHERE run_id=? ORDER BY seq", {id});
  std::vector<Row> out;
  while (st.step()) out.push_back({st.int_at(0), st.real_at(1), st.text_at(2)});
  return out;
}

std::optional<std::pair<std::int64_t, std::string>> Store::idempotency(const std::string& key) {
  ReaderLease db(*this);
  auto& st = db->prepare("SELECT run_id, body_hash FROM idempotency_keys WHERE key=?", {key});
  if (!st.step()) return std::nullopt;
  return std::make_pair(st.int_at(0), st.text_at(1));
}

std::string Store::integrity_check() {
  ReaderLease db(*this);
  auto& st = db->prepare("PRAGMA integrity_check");
  std::string out;
  while (st.step()) {
    if (!out.empty()) out.push_back('\n');
    out.append(st.text_at(0));
  }
  return out;
}

}  // namespace lass::storage
