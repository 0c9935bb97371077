#include "server/run_manager.h"

#include <chrono>
#include <exception>
#include <stdexcept>

#include "api/result_json.h"
#include "core/sequencer.h"
#include "server/abort_region.h"
#include "server/metrics.h"

namespace lass::server {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// How often a run's progress is written (the final progress is always written).
constexpr auto kProgressEvery = std::chrono::milliseconds(20);

RunManager::RunManager(storage::Store& store, Hub& hub, int workers, std::size_t max_queue,
                       FaultInjection faults, int client_runs)
    : store_(store),
      hub_(hub),
      max_queue_(max_queue),
      faults_(faults),
      client_runs_(client_runs > 0 ? client_runs : std::max(1, std::max(1, workers) - 1)) {
  for (int i = 0; i < std::max(1, workers); ++i) threads_.emplace_back([this] { worker_loop(); });
}

RunManager::~RunManager() {
  stop();
}

std::optional<std::int64_t> RunManager::submit(RunRequest req) {
  std::lock_guard lock(mutex_);  // one submission at a time: capacity check and insert agree
  if (stopping_ || queue_.size() >= max_queue_) return std::nullopt;
  const std::int64_t id =
      store_.create_run(req.label, req.scenario.canonical.dump(), req.scenario.hash,
                        api::code_version(), req.idempotency_key, req.body_hash);
  hub_.create(id);
  auto control = std::make_shared<RunControl>();
  control->abort_block = req.scenario.scenario.abort;
  active_[id] = control;
  queue_.push_back({id, std::move(req), control});
  cv_.notify_one();
  return id;
}

RunManager::Cancel RunManager::cancel(std::int64_t id) {
  std::unique_lock lock(mutex_);
  auto it = active_.find(id);
  if (it == active_.end()) return Cancel::kNotActive;
  it->second->cancel.store(true);
  for (auto q = queue_.begin(); q != queue_.end(); ++q) {
    if (q->id != id) continue;  // still queued: finish it here
    queue_.erase(q);
    active_.erase(id);
    lock.unlock();
    finish(id, "cancelled", "", "cancelled before it started");
    return Cancel::kCancelled;
  }
  return Cancel::kCancelled;  // running: the worker stops at the next major cycle
}

bool RunManager::active(std::int64_t id) const {
  std::lock_guard lock(mutex_);
  return active_.count(id) > 0;
}

std::optional<AbortConfig> RunManager::abort_block(std::int64_t id) const {
  std::lock_guard lock(mutex_);
  const auto it = active_.find(id);
  if (it == active_.end()) return std::nullopt;
  return it->second->abort_block;
}

RunManager::AbortReply RunManager::command_abort(std::int64_t id, const AbortConfig& abort,
                                                 std::chrono::milliseconds wait) {
  std::shared_ptr<RunControl> c;
  {
    std::lock_guard lock(mutex_);
    const auto it = active_.find(id);
    if (it == active_.end()) return {Abort::kNotActive, "", 0};
    c = it->second;
  }
  std::future<RunControl::Answer> answer;
  {
    std::lock_guard lock(c->mutex);
    if (c->closed) return {Abort::kRefused, "the run has ended", 0};
    if (!c->running) return {Abort::kNotRunning, "", 0};
    if (c->pending)
      return {Abort::kRefused, "an abort command is already waiting for the worker", 0};
    c->pending.emplace(RunControl::Command{abort, {}});
    answer = c->pending->answer.get_future();
  }
  if (answer.wait_for(wait) != std::future_status::ready) {
    std::lock_guard lock(c->mutex);  // still pending: withdrawn, so nothing was commanded
    if (c->pending) {
      c->pending.reset();
      return {Abort::kNoAnswer, "", 0};
    }  // taken meanwhile: the worker answered under this lock
  }
  const RunControl::Answer a = answer.get();
  if (!a.refusal.empty()) return {Abort::kRefused, a.refusal, 0};
  return {Abort::kAccepted, "", a.t_s};
}

int RunManager::queued() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(queue_.size());
}

void RunManager::stop() {
  std::deque<Job> dropped;
  {
    std::lock_guard lock(mutex_);
    if (stopping_.exchange(true) && threads_.empty()) return;
    dropped.swap(queue_);
    for (auto& [id, control] : active_) control->cancel.store(true);
  }
  cv_.notify_all();
  for (auto& j : dropped)
    finish(j.id, "interrupted", "", "the server stopped before the run started");
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

std::deque<RunManager::Job>::iterator RunManager::next_job() {
  const int limit = per_client_limit();
  return std::find_if(queue_.begin(), queue_.end(), [&](const Job& j) {
    const auto it = running_by_client_.find(j.req.client);
    return it == running_by_client_.end() || it->second < limit;
  });
}

void RunManager::worker_loop() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [this] { return stopping_ || next_job() != queue_.end(); });
      if (stopping_) return;
      const auto it = next_job();
      job = std::move(*it);
      queue_.erase(it);
      ++running_by_client_[job.req.client];
    }
    ++running_;
    const auto started = Clock::now();
    try {
      execute(job, started);
    } catch (...) {  // whatever escapes a run ends that run, never the worker (nor the server)
      finish(job.id, "failed", "", "internal error in the worker", started);
    }
    close_commands(*job.control);
    --running_;
    {
      std::lock_guard lock(mutex_);
      active_.erase(job.id);
      if (--running_by_client_[job.req.client] == 0) running_by_client_.erase(job.req.client);
    }
    cv_.notify_all();  // a run of this client may now be taken by any idle worker
  }
}

namespace {

// A command waiting for the worker, answered from the run's present state.
void take_command(RunControl& c, Simulation& sim) {
  std::lock_guard lock(c.mutex);
  if (!c.pending) return;
  c.pending->answer.set_value({sim.command_abort_now(c.pending->abort), sim.time_s()});
  c.pending.reset();
}

}  // namespace

void RunManager::close_commands(RunControl& c) {
  std::lock_guard lock(c.mutex);
  c.closed = true;
  if (!c.pending) return;
  c.pending->answer.set_value({"the run has ended", 0});
  c.pending.reset();
}

void RunManager::finish(std::int64_t id, const std::string& status, const std::string& result_json,
                        const std::string& error, std::optional<Clock::time_point> started) {
  // Counted before the store commits it: a client that reads the final state finds it counted.
  auto& m = metrics::service();
  m.runs.inc({status});
  if (started)
    m.run_duration.observe(std::chrono::duration<double>(Clock::now() - *started).count());
  if (auto ch = hub_.find(id)) ch->close(status);
  // The channel stays until the final state is committed: a client joining meanwhile reads the
  // channel, one joining later reads the store; neither misses a frame.
  store_.finish_run(id, status, result_json, error, [this, id] { hub_.erase(id); });
}

void RunManager::execute(Job& job, Clock::time_point started) {
  const std::int64_t id = job.id;
  auto channel = hub_.create(id);
  store_.mark_running(id);
  const auto& sc = job.req.scenario;
  RunControl& control = *job.control;
  try {
    Simulation sim(sc.vehicle, sc.scenario);
    sim.keep_samples = false;  // the store and the hub have them: memory stays flat
    std::int64_t sample_seq = 0, event_seq = 0;
    sim.on_sample = [&](const Sample& s) {
      if (faults_.worker_throw_at_t_s >= 0 && s.t_s >= faults_.worker_throw_at_t_s)
        throw std::runtime_error("injected fault: worker-throw-at-t=" +
                                 json(faults_.worker_throw_at_t_s).dump());
      channel->append(make_sample_frame(sample_seq, api::sample_to_json(s)));
      store_.add_sample(id, sample_seq, s);  // packed, not the JSON text
      ++sample_seq;
    };
    // The flight's events and the service's (the determinator's region changes) alike.
    auto record_event = [&](const Event& e) {
      json data = {{"t_s", e.t_s}, {"kind", e.kind}, {"detail", e.detail}};
      store_.add_event(id, event_seq++, e.t_s, data.dump());
      channel->append(make_event_frame(std::move(data)));
    };
    bool orbiter_burning = false;  // the failure the live determinator assumes changes then
    sim.on_event = [&](const Event& e) {
      if (e.kind == "orbiter_ignition") orbiter_burning = true;
      record_event(e);
    };
    // What the constructor produced before the callbacks existed (liftoff; the t = 0 sample
    // comes with the first major cycle).
    for (const Event& e : sim.result().events) sim.on_event(e);
    const double rf = job.req.realtime_factor;
    // The live Abort Region Determinator flies in paced runs only: an unpaced run is the same
    // flight at the same speed as before, and a paced one has the wall time for it.
    LiveAbortRegion abort_region(control.abort_block, rf);
    auto poll_abort_region = [&] {
      if (auto u = abort_region.poll(sim, orbiter_burning)) {
        channel->append(make_abort_modes_frame(std::move(u->frame)));
        for (const Event& e : u->events) record_event(e);  // not the flight's: not in the result
      }
    };
    {
      std::lock_guard lock(control.mutex);
      control.running = true;
    }
    const double max_t = sc.scenario.max_time_s > 0 ? sc.scenario.max_time_s : 1.0;
    const auto start = Clock::now();
    auto last_progress = Clock::time_point{};
    while (!sim.done()) {
      if (control.cancel.load()) {
        finish(id, stopping_ ? "interrupted" : "cancelled", "",
               stopping_ ? "the server stopped during the run" : "cancelled during the run",
               started);
        return;
      }
      if (auto lost = store_.run_write_failed(id)) {  // telemetry already lost: do not go on
        finish(id, "failed", "", "the run's telemetry could not be stored: " + *lost, started);
        return;
      }
      take_command(control, sim);
      sim.step_major();
      const double t = sim.time_s();
      poll_abort_region();
      // At most every kProgressEvery of wall time: a full-speed run flies ~480 major cycles in
      // about 2 ms, and one progress UPDATE each was twice as many writes as its samples.
      if (const auto now = Clock::now(); now - last_progress >= kProgressEvery) {
        store_.set_progress(id, t, std::min(1.0, t / max_t));
        last_progress = now;
      }
      if (rf > 0) {  // pace: simulated t at wall-clock t / rf; wake often to honour a cancel
        // t / rf is at most a day / 0.01 (api/limits.h); capped in double seconds before the
        // cast anyway, since a double beyond the clock's range does not convert (UB).
        constexpr double kMaxWaitS = 1e8;  // three years; steady_clock reaches 292 years
        const auto due = start + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(std::min(t / rf, kMaxWaitS)));
        while (Clock::now() < due && !control.cancel.load()) {
          std::this_thread::sleep_until(
              std::min(due, Clock::now() + std::chrono::milliseconds(50)));
          take_command(control, sim);  // answered within a wake-up, however slow the pace
          poll_abort_region();
        }
      }
    }
    const json result = api::result_to_json(sim.result(), sc, /*with_samples=*/false);
    store_.set_progress(id, sim.time_s(), 1.0);
    finish(id, result.value("status", "completed"), result.dump(), "", started);
  } catch (const std::exception& e) {
    finish(id, "failed", "", std::string("simulation error: ") + e.what(), started);
  } catch (...) {
    finish(id, "failed", "", "simulation error: an exception of unknown type", started);
  }
}

}  // namespace lass::server
