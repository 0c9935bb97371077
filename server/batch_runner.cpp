#include "server/batch_runner.h"

#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "server/metrics.h"

namespace lass::server {

using Clock = std::chrono::steady_clock;

// How often a running batch's progress is written: a sweep flies hundreds of cases a second,
// and the dashboard polls every 500 ms.
constexpr auto kProgressEvery = std::chrono::milliseconds(250);
// Rows flown are stored in batches of at most this many (and at least every kProgressEvery), so
// that a batch cut by a crash keeps all but its last rows.
constexpr std::size_t kRowBatch = 64;

BatchRunner::Sink::Sink(storage::Store& store, std::int64_t id)
    : store_(store), id_(id), rows_due_(Clock::now() + kProgressEvery) {}

// One progress write per kProgressEvery, whichever thread finishes a case first after it: a
// relaxed load per case, a compare-exchange when one is due.
void BatchRunner::Sink::progress(std::size_t done, std::size_t total) {
  const Clock::rep now = Clock::now().time_since_epoch().count();
  Clock::rep due = next_progress_.load(std::memory_order_relaxed);
  if (now < due ||
      !next_progress_.compare_exchange_strong(
          due, now + std::chrono::duration_cast<Clock::duration>(kProgressEvery).count()))
    return;
  if (done < total)  // the final state carries 1.0
    store_.update_sweep(id_, "running", static_cast<double>(done) / static_cast<double>(total));
}

// Stored by whichever thread fills a batch (or finds one due).
void BatchRunner::Sink::row(std::int64_t index, std::string json) {
  std::vector<std::pair<std::int64_t, std::string>> batch;
  {
    std::lock_guard lock(rows_mutex_);
    pending_.emplace_back(index, std::move(json));
    const auto now = Clock::now();
    if (pending_.size() < kRowBatch && now < rows_due_) return;
    rows_due_ = now + kProgressEvery;
    batch.swap(pending_);
  }
  store_.add_sweep_rows(id_, std::move(batch));
}

BatchRunner::BatchRunner(storage::Store& store, unsigned jobs, std::size_t max_queue)
    : store_(store), jobs_(jobs), max_queue_(max_queue), worker_([this] { loop(); }) {}

BatchRunner::~BatchRunner() {
  stop();
}

bool BatchRunner::submit(Job job) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || queue_.size() >= max_queue_) return false;
    queue_.push_back(std::move(job));
  }
  cv_.notify_one();
  return true;
}

BatchRunner::Cancel BatchRunner::cancel(std::int64_t id) {
  std::lock_guard lock(mutex_);
  for (auto q = queue_.begin(); q != queue_.end(); ++q) {
    if (q->id != id) continue;
    metrics::service().sweeps.inc({q->kind, "cancelled"});
    store_.update_sweep(id, "cancelled", 0.0, "", "cancelled before it started");
    queue_.erase(q);
    return Cancel::kCancelled;
  }
  if (id == 0 || id != running_id_) return Cancel::kNotActive;
  cancel_requested_ = true;
  stop_running_.store(true);
  return Cancel::kCancelled;
}

void BatchRunner::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    stop_running_.store(true);
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void BatchRunner::loop() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;  // queued batches stay queued: the archive marks them interrupted
      job = std::move(queue_.front());
      queue_.pop_front();
      running_id_ = job.id;
      cancel_requested_ = false;
      stop_running_.store(false);
    }
    execute(job);
  }
}

void BatchRunner::execute(const Job& job) {
  store_.update_sweep(job.id, "running", 0.0);
  Sink sink(store_, job.id);
  sink.jobs = jobs_;
  sink.stop = &stop_running_;
  std::string status, result, error;
  double fraction = 1.0;
  try {
    const Flown r = job.work(sink);
    result = r.document;
    if (r.complete) {
      status = "completed";
    } else {
      const std::string flown = cases_flown(r.done, r.total);
      fraction = flown_fraction(r.done, r.total);
      std::lock_guard lock(mutex_);
      status = cancel_requested_ ? "cancelled" : "interrupted";
      error = (cancel_requested_ ? "cancelled during the " : "the server stopped during the ") +
              job.kind + ": " + flown;
    }
  } catch (const std::exception& e) {  // a failing batch fails alone; the server lives on
    status = "failed";
    result.clear();
    error = e.what();
  }
  // Under the mutex: a cancel() either comes before (and is answered by this final state) or
  // finds no running batch; the stored row then already has its final state queued.
  std::lock_guard lock(mutex_);
  running_id_ = 0;
  metrics::service().sweeps.inc({job.kind, status});  // before the commit a client may read
  store_.update_sweep(job.id, status, fraction, result, error);
}

std::string cases_flown(std::size_t done, std::size_t total) {
  return std::to_string(done) + " of " + std::to_string(total) + " cases flown";
}

double flown_fraction(std::size_t done, std::size_t total) {
  return total ? static_cast<double>(done) / static_cast<double>(total) : 0.0;
}

std::vector<std::string> leading_rows(storage::Store& store, std::int64_t id) {
  std::vector<std::string> rows;
  for (auto& [index, data] : store.sweep_rows(id)) {
    if (index != static_cast<std::int64_t>(rows.size())) break;
    rows.push_back(std::move(data));
  }
  return rows;
}

}  // namespace lass::server
