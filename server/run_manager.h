#pragma once
// The worker pool: at most N simulations at once, a bounded queue of runs beyond them. Fair
// between clients (RunRequest::client, the remote address): one client runs at most
// `client_runs` at once (by default N - 1, at least 1: one worker is left for the others); a
// worker takes the oldest queued run whose client is under that limit. Each
// worker steps lass::Simulation one major cycle at a time, checking the run's cancel flag
// between cycles and pacing at realtime_factor (0 = as fast as it can). Samples and events go
// to the store (batched) and to the run's hub channel; workers never touch sockets.
//
// A running run takes commands from HTTP handlers between major cycles (the worker alone touches
// its Simulation): an abort commanded now waits in the run's RunControl until the worker takes it
// and answers whether the core accepted it. A paced run also streams the live Abort Region
// Determinator (server/abort_region.h), polled between its cycles.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "api/scenario_json.h"
#include "server/hub.h"
#include "storage/store.h"

namespace lass::server {

// Deliberate faults for the robustness tests (tests/server/test_faults.py), set only by the hidden
// `lass serve --inject-fault` option, never through the HTTP API.
struct FaultInjection {
  // A worker throws from inside the simulation once a run's simulated time reaches this
  // (negative: never): `--inject-fault worker-throw-at-t=SECONDS`.
  double worker_throw_at_t_s = -1;
};

// What HTTP handlers may ask of a queued or running run, shared with its worker.
struct RunControl {
  std::atomic<bool> cancel{false};
  AbortConfig abort_block;  // the scenario's (settings and candidate sites), never changed
  // The worker's answer to a command: empty refusal = accepted at flight time t_s.
  struct Answer {
    std::string refusal;
    double t_s = 0;
  };
  struct Command {
    AbortConfig abort;
    std::promise<Answer> answer;
  };
  std::mutex mutex;                // guards the three below
  bool running = false;            // the worker has started it
  bool closed = false;             // the worker takes no more commands (the run has ended)
  std::optional<Command> pending;  // handed to the worker, taken between major cycles
};

struct RunRequest {
  api::LoadedScenario scenario;
  double realtime_factor = 0;
  std::string label, idempotency_key, body_hash;
  std::string client;  // who submitted it (the fair queue's key; empty: one anonymous client)
};

class RunManager {
 public:
  // client_runs: runs one client may have running at once (0: workers - 1, at least 1).
  RunManager(storage::Store& store, Hub& hub, int workers, std::size_t max_queue,
             FaultInjection faults = {}, int client_runs = 0);
  ~RunManager();  // stop()

  enum class Cancel { kCancelled, kNotActive };
  // Stores a queued run and queues it; nullopt when the queue is full or the pool is stopping.
  // Throws storage::WriteFailed when the archive cannot store it (nothing is queued then).
  std::optional<std::int64_t> submit(RunRequest req);
  Cancel cancel(std::int64_t id);
  bool active(std::int64_t id) const;  // queued or running in this process
  // The abort block of a run queued or running in this process (nullopt: neither).
  std::optional<AbortConfig> abort_block(std::int64_t id) const;

  // Commands `abort` now in a running run: handed to its worker, which answers between two
  // major cycles (Simulation::command_abort_now); waits for that answer at most `wait`.
  enum class Abort { kAccepted, kRefused, kNotRunning, kNotActive, kNoAnswer };
  struct AbortReply {
    Abort status = Abort::kNotActive;
    std::string reason;  // kRefused: why (the core's text)
    double t_s = 0;      // kAccepted: the flight time it is commanded at
  };
  AbortReply command_abort(std::int64_t id, const AbortConfig& abort,
                           std::chrono::milliseconds wait);

  int workers() const { return static_cast<int>(threads_.size()); }
  int running() const { return running_.load(); }
  int queued() const;
  // Runs one client may have running at once.
  int per_client_limit() const { return client_runs_; }
  bool stopping() const { return stopping_.load(); }

  // Refuses new runs, marks queued ones interrupted, interrupts running ones (between major
  // cycles) and joins the workers.
  void stop();

 private:
  struct Job {
    std::int64_t id = 0;
    RunRequest req;
    std::shared_ptr<RunControl> control;
  };
  void worker_loop();
  // The oldest queued job whose client is under per_client_limit() (queue_.end(): none).
  std::deque<Job>::iterator next_job();
  void execute(Job& job, std::chrono::steady_clock::time_point started);
  // The run has ended: no more commands; one still waiting is refused.
  static void close_commands(RunControl& c);
  // The run's final state: closes its channel, counts it (server/metrics.h; `started`: when a
  // worker took it, nullopt for one that never ran) and stores it.
  void finish(std::int64_t id, const std::string& status, const std::string& result_json,
              const std::string& error,
              std::optional<std::chrono::steady_clock::time_point> started = std::nullopt);

  storage::Store& store_;
  Hub& hub_;
  std::size_t max_queue_;
  FaultInjection faults_;
  int client_runs_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  std::map<std::int64_t, std::shared_ptr<RunControl>> active_;  // queued + running
  std::map<std::string, int> running_by_client_;                // under mutex_
  std::atomic<bool> stopping_{false};
  std::atomic<int> running_{0};
  std::vector<std::thread> threads_;
};

}  // namespace lass::server
