#pragma once
// The run archive (SQLite, WAL). One writer thread owns the read-write connection and commits
// queued writes in batches (one transaction per batch, prepared statements); readers use their
// own read-only connections from a small pool, so queries never wait for a batch. Opening the
// archive marks runs, sweeps and studies left queued or running by a previous process as
// `interrupted` (a study `importing` in parts stays so).
//
// Samples are stored compact (storage/sample_codec.h): add_sample packs the fields of a
// lass::Sample (no JSON), and each batch writes the consecutive samples of a run it holds as
// blocks of at most kBlockSamples (storage/schema.h), one row each; samples() decodes them.
//
// Write failures (read-only file, full disk, I/O error): the writes that wait (create_run,
// delete_run, create_sweep) throw WriteFailed; a run whose samples, events or progress were lost
// is reported by run_write_failed(), and its final state, if it claims success, is stored as
// `failed` with the reason; final states (finish_run, terminal update_sweep) are retried until
// they commit or the Store closes. An archive that cannot be written when it opens is served
// read-only; each batch then tries to open it for writing again, so writes resume once it can.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/simulation_result.h"
#include "storage/sample_codec.h"
#include "storage/sqlite_db.h"

namespace lass::storage {

struct RunRecord {
  std::int64_t id = 0;
  std::string status;  // queued | running | completed | failed | cancelled | interrupted
  std::string created_at, started_at, finished_at;  // ISO 8601 UTC; empty when not yet
  std::string label, scenario_json, scenario_hash, code_version;
  double progress_t_s = 0, progress_fraction = 0;
  std::string result_json, error;  // empty when absent
  bool operator==(const RunRecord&) const = default;
};

// An abort sweep (kind "sweep") or a Monte Carlo study (kind "study"): one table, one life cycle.
struct SweepRecord {
  std::int64_t id = 0;
  // queued | running | importing | completed | failed | cancelled | interrupted. `importing`: a
  // study sent in parts (POST /api/studies/imports); a restart leaves it importing.
  std::string status;
  std::string created_at, started_at, finished_at, label, request_json, code_version;
  double progress_fraction = 0;
  std::string result_json, error;  // the `lass sweep` / `lass montecarlo` document; empty: none
  std::string kind = "sweep";
};

struct SweepQuery {
  std::string kind = "sweep";
  int limit = 50;
  std::int64_t before_id = 0;  // 0: from the newest
};

struct RunQuery {
  std::string status, label;  // empty: any
  int limit = 50;
  std::int64_t before_id = 0;  // 0: from the newest
};

// One stored event: its order within the run, time and JSON text.
struct Row {
  std::int64_t seq = 0;
  double t_s = 0;
  std::string data;
};

// A write that was not committed; what() says why in words fit for a client (no paths).
class WriteFailed : public StorageError {
 public:
  using StorageError::StorageError;
};

// ISO 8601 UTC with milliseconds, e.g. 2024-05-01T12:00:00.123Z.
std::string now_iso8601();

// Writes queued at most (kMaxQueuedWrites by default): a producer that finds the queue full waits
// for the writer (a run's worker slows to the archive's pace) instead of the queue growing with
// what the disk cannot take; nothing is dropped. A sample's write holds its packed fields (about
// 1 kB), so the queue holds some 16 MB at most. The writer thread itself (a `committed` callback
// that writes) never waits.
constexpr std::size_t kMaxQueuedWrites = 16384;

// One transaction of the writer (Store::observe): its writes, those that failed, its wall time.
struct BatchReport {
  std::size_t writes = 0, failed = 0;
  double seconds = 0;
};

class Store {
 public:
  explicit Store(const std::string& path, std::size_t max_queued = kMaxQueuedWrites);
  ~Store();  // commits everything queued, then closes
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  // Runs marked interrupted when this Store opened.
  int interrupted_on_open() const { return interrupted_on_open_.load(); }
  // Why a write of run `id` was lost (nullopt while all of them committed). Forgotten once the
  // run's final state commits.
  std::optional<std::string> run_write_failed(std::int64_t id) const;

  // ---- writes, committed in queue order ----
  // Inserts a queued run (and its idempotency key when not empty); waits for the commit.
  // Throws WriteFailed when it is not stored.
  std::int64_t create_run(const std::string& label, const std::string& scenario_json,
                          const std::string& scenario_hash, const std::string& code_version,
                          const std::string& idempotency_key = "",
                          const std::string& body_hash = "");
  void mark_running(std::int64_t id);
  // A sample of run `id`, its fields in the telemetry dictionary's layout. The seqs of a run
  // ascend (a sample whose seq does not starts a new block).
  void add_sample(std::int64_t id, std::int64_t seq, const Sample& s);
  // A decoded sample (another archive's), in its own layout, at its seq.
  void add_sample(std::int64_t id, const StoredSample& s);
  void add_event(std::int64_t id, std::int64_t seq, double t_s, std::string data);
  void set_progress(std::int64_t id, double t_s, double fraction);
  // Sets the final status; `committed` (optional) runs on the writer thread after the commit.
  void finish_run(std::int64_t id, const std::string& status, const std::string& result_json,
                  const std::string& error, std::function<void()> committed = {});
  // Deletes a run with its samples and events; waits for the commit.
  void delete_run(std::int64_t id);
  // Sweeps and studies: a row in `status` (queued, or importing with its document so far,
  // started now; waits for the commit), then status / progress / result updates. `running` and
  // `importing` are the active states: an update to them sets no finished_at.
  std::int64_t create_sweep(const std::string& label, const std::string& request_json,
                            const std::string& code_version, const std::string& kind = "sweep",
                            const std::string& status = "queued",
                            const std::string& result_json = "");
  void update_sweep(std::int64_t id, const std::string& status, double fraction,
                    const std::string& result_json = "", const std::string& error = "");
  // Rows of a running sweep as they are flown: each row's JSON object at its index in the range
  // (one statement per row, all in the writer's next batch). A terminal update_sweep with a
  // result document deletes them (one with none keeps them: a study imported in parts); a sweep
  // left running by a crash keeps them (sweep_rows).
  void add_sweep_rows(std::int64_t id, std::vector<std::pair<std::int64_t, std::string>> rows);
  // Waits until every write queued so far is committed (or has failed).
  void flush();
  // Writes queued now, not yet taken by the writer (at most max_queued, the constructor's).
  std::size_t queued() const;
  // Called on the writer thread after each batch, from the next one on (the server's metrics:
  // storage knows nothing of them); replaces the one before.
  void observe(std::function<void(const BatchReport&)> observer);

  // ---- reads ----
  std::optional<RunRecord> run(std::int64_t id);
  std::vector<RunRecord> runs(const RunQuery& q);
  std::optional<SweepRecord> sweep(std::int64_t id);
  // Sweeps (or studies) of q.kind, newest first, without their documents (result_json empty).
  std::vector<SweepRecord> sweeps(const SweepQuery& q);
  // The stored rows of a sweep (add_sweep_rows) by index: the JSON objects.
  std::vector<std::pair<std::int64_t, std::string>> sweep_rows(std::int64_t id);
  // At most `limit` of them from index `first` on, in order.
  std::vector<std::pair<std::int64_t, std::string>> sweep_rows(std::int64_t id, std::int64_t first,
                                                               std::int64_t limit);
  // One past the greatest index stored (0: none); for rows stored in order, their count.
  std::int64_t sweep_rows_end(std::int64_t id);
  // The elements of the array at `path` ("$.rows") of a sweep's document, at most `limit` from
  // `first` on, as JSON text, and that array's length (0 when absent): read by SQLite's JSON
  // functions, so that the server never builds the whole document to serve a page of it.
  std::vector<std::string> document_array(std::int64_t id, const std::string& path,
                                          std::int64_t first, std::int64_t limit);
  std::int64_t document_array_length(std::int64_t id, const std::string& path);
  // Samples with from_s <= t_s <= to_s and seq > after_seq, ascending by seq; limit < 0: all.
  std::vector<StoredSample> samples(std::int64_t id, double from_s, double to_s,
                                    std::int64_t after_seq, int limit);
  // The t_s of the last sample (greatest seq) with from_s <= t_s <= to_s; nullopt: none. Reads
  // the run's blocks from its last one back, so usually one block.
  std::optional<double> last_sample_t(std::int64_t id, double from_s, double to_s);
  std::vector<Row> events(std::int64_t id);
  // (run id, body hash) of an idempotency key.
  std::optional<std::pair<std::int64_t, std::string>> idempotency(const std::string& key);
  std::string integrity_check();  // "ok" when sound

 private:
  struct OpError {
    std::string what;
    int code = 0;  // SQLite's extended result code
  };
  struct Op {
    std::function<void(Connection&)> apply;
    std::function<void()> committed;  // after the commit, or once the write is given up
    std::int64_t run_id = 0;          // the run whose data it writes (0: none)
    bool retry = false;               // a final state: retried after a storage failure
    std::function<void(const OpError*)> result = {};  // nullptr: committed
    // A sample (apply empty, layout set): commit() packs it into a block of its run.
    std::shared_ptr<const SampleLayout> layout = {};
    std::int64_t seq = 0;
    double t_s = 0;
    std::string fields = {};  // packed in `layout`
  };
  class ReaderLease;

  void enqueue(Op op);
  void apply_and_wait(std::function<void(Connection&)> apply);
  std::int64_t take_id(std::int64_t& counter);
  void open_writer();
  std::vector<std::optional<OpError>> commit(std::vector<Op>& batch);
  void note_lost(std::int64_t run_id, int code);
  std::int64_t writer_layout_id(const std::shared_ptr<const SampleLayout>& layout);
  std::shared_ptr<const SampleLayout> stored_layout(Connection& db, std::int64_t id);
  void writer_loop();
  std::unique_ptr<Connection> acquire_reader();
  void release_reader(std::unique_ptr<Connection> c);

  std::string path_;
  std::unique_ptr<Connection> writer_db_;  // null while the archive cannot be written
  bool writer_opened_ = false;             // once: runs of a previous process marked
  bool failing_ = false;                   // the last batch failed (logged once per outage)
  std::atomic<int> interrupted_on_open_{0};
  // The writer's layout ids (fields_json -> id), forgotten when a batch rolls back.
  std::map<std::string, std::int64_t, std::less<>> layout_ids_;
  std::shared_ptr<const SampleLayout> last_layout_;  // held: its address is not reused
  std::int64_t last_layout_id_ = 0;
  std::int64_t next_sweep_id_ = 1;
  std::int64_t next_id_ = 1;
  std::mutex id_mutex_;

  const std::size_t max_queued_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::condition_variable space_cv_;  // the writer took a batch: room in the queue
  std::deque<Op> queue_;
  std::shared_ptr<const std::function<void(const BatchReport&)>> observer_;
  bool stopping_ = false;
  std::thread writer_;

  mutable std::mutex failed_mutex_;
  std::map<std::int64_t, std::string> failed_runs_;  // run id -> why a write was lost

  std::mutex layouts_mutex_;  // the readers' layouts by id (committed ones never change)
  std::map<std::int64_t, std::shared_ptr<const SampleLayout>> layouts_;

  std::mutex readers_mutex_;
  std::vector<std::unique_ptr<Connection>> readers_;
};

}  // namespace lass::storage
