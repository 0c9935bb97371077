#pragma once
// Background batches of the service: abort sweeps (POST /api/sweeps, api::run_sweep) and Monte
// Carlo studies (POST /api/studies, api::run_montecarlo), the same code as `lass sweep` and
// `lass montecarlo`. One background thread runs queued batches in turn and stores their progress
// (at most every kProgressEvery), their rows as they are flown, in batches
// (Store::add_sweep_rows, so that a batch cut by a crash keeps them; the final document replaces
// them), and their final document. Bounded queue. cancel() drops a queued batch or stops the
// running one between cases (its rows so far are stored); stop() (and the destructor) stops the
// running batch the same way, stored `interrupted`, and leaves queued ones for the archive to
// mark interrupted on the next start.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "storage/store.h"

namespace lass::server {

class BatchRunner {
 public:
  BatchRunner(storage::Store& store, unsigned jobs, std::size_t max_queue = 4);
  ~BatchRunner();  // stop()
  BatchRunner(const BatchRunner&) = delete;
  BatchRunner& operator=(const BatchRunner&) = delete;

  // What a batch's work is given: the worker count, the stop flag and thread-safe, cheap sinks
  // for its progress and its rows (callable from the work's threads concurrently).
  class Sink {
   public:
    unsigned jobs = 1;
    const std::atomic<bool>* stop = nullptr;
    void progress(std::size_t done, std::size_t total);  // written at most every kProgressEvery
    void row(std::int64_t index, std::string json);      // stored in batches

   private:
    friend class BatchRunner;
    Sink(storage::Store& store, std::int64_t id);
    storage::Store& store_;
    std::int64_t id_;
    std::atomic<std::chrono::steady_clock::rep> next_progress_{0};
    std::mutex rows_mutex_;
    std::vector<std::pair<std::int64_t, std::string>> pending_;
    std::chrono::steady_clock::time_point rows_due_;
  };
  // A batch's end: its document (JSON text) and the cases flown of the cases asked for.
  struct Flown {
    std::string document;
    std::size_t done = 0, total = 0;
    bool complete = true;
  };
  struct Job {
    std::int64_t id = 0;
    std::string kind;                  // "sweep" | "study", as its messages name it
    std::function<Flown(Sink&)> work;  // throws: the batch is stored `failed` with what()
  };
  bool submit(Job job);  // false when the queue is full or the runner is stopping

  enum class Cancel { kCancelled, kNotActive };
  // A queued batch is removed and stored `cancelled`; the running one stops after its cases in
  // flight and is stored `cancelled` by the worker. kNotActive: not queued nor running here.
  Cancel cancel(std::int64_t id);

  // Refuses new batches, stops the running one (stored `interrupted` with its rows so far) and
  // joins the worker. Idempotent.
  void stop();

 private:
  void loop();
  void execute(const Job& job);

  storage::Store& store_;
  unsigned jobs_;
  std::size_t max_queue_;
  std::mutex mutex_;  // guards the fields below and orders cancel() with a batch's final state
  std::condition_variable cv_;
  std::deque<Job> queue_;
  bool stopping_ = false;
  std::int64_t running_id_ = 0;            // 0: none
  bool cancel_requested_ = false;          // of the running batch
  std::atomic<bool> stop_running_{false};  // the running batch's stop flag
  std::thread worker_;
};

// How a batch stopped short says it, in its stored state and, after a crash, in its document
// rebuilt from the rows: "N of M cases flown", and N / M (0 for none asked).
std::string cases_flown(std::size_t done, std::size_t total);
double flown_fraction(std::size_t done, std::size_t total);
// The rows a batch's Sink stored as they were flown (JSON text), the leading ones in index order
// up to the first gap: rows past it were flown out of order and are left out.
std::vector<std::string> leading_rows(storage::Store& store, std::int64_t id);

}  // namespace lass::server
