#pragma once
// The service's metrics, served at GET /metrics in the Prometheus text exposition format 0.0.4
// (docs/operations.md, "Metrics"): a registry of counter, gauge and histogram families with
// labels, and its rendering. Thread-safe (a mutex per family); a family's series are made on
// first use, a family without labels has its one series from the start (it renders 0). Counters
// move at the single points where the work happens (the HTTP session's log, the run manager's
// final states, the batch runner's, the archive's writer); gauges of state are set when a scrape
// renders them (Routes' /metrics handler).

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace lass::server::metrics {

enum class Type { kCounter, kGauge, kHistogram };

class Family {
 public:
  Family(std::string name, std::string help, Type type, std::vector<std::string> labels,
         std::vector<double> buckets = {});
  // `values`: one per label name, in the family's order (a mismatch throws std::logic_error).
  void inc(const std::vector<std::string>& values, double by = 1);
  void inc(double by = 1) { inc(std::vector<std::string>{}, by); }
  void set(const std::vector<std::string>& values, double v);  // gauges
  void set(double v) { set(std::vector<std::string>{}, v); }
  void observe(const std::vector<std::string>& values, double x);  // histograms
  void observe(double x) { observe(std::vector<std::string>{}, x); }
  // Makes the series (at 0) so that it renders before its first event.
  void touch(const std::vector<std::string>& values);
  // HELP, TYPE and every series, in label order.
  void render(std::string& out) const;

 private:
  struct Series {
    double value = 0;                    // counters and gauges
    std::vector<std::uint64_t> buckets;  // histograms: per bucket, not cumulative
    double sum = 0;
    std::uint64_t count = 0;
  };
  Series& series(const std::vector<std::string>& values);  // under mutex_

  const std::string name_, help_;
  const Type type_;
  const std::vector<std::string> labels_;
  const std::vector<double> buckets_;  // upper bounds, ascending; +Inf implied
  mutable std::mutex mutex_;
  std::map<std::vector<std::string>, Series> series_;
};

class Registry {
 public:
  Family& counter(std::string name, std::string help, std::vector<std::string> labels = {});
  Family& gauge(std::string name, std::string help, std::vector<std::string> labels = {});
  Family& histogram(std::string name, std::string help, std::vector<std::string> labels,
                    std::vector<double> buckets);
  // Every family in registration order.
  std::string render() const;

 private:
  Family& add(std::string name, std::string help, Type type, std::vector<std::string> labels,
              std::vector<double> buckets);
  std::vector<std::unique_ptr<Family>> families_;  // registered before any use: not guarded
};

// The exposition's spelling of a sample value (shortest round trip; +Inf, -Inf, NaN).
std::string format_value(double v);
// A label value between its quotes: `\`, `"` and newline escaped.
std::string escape_label(std::string_view v);
// Prometheus' default buckets for durations in seconds, 5 ms .. 10 s.
const std::vector<double>& seconds_buckets();

// The process' own gauges read from /proc/self (Linux): resident memory in bytes, open file
// descriptors, CPU seconds and the start time in Unix seconds; 0 where it cannot be read.
struct ProcessStats {
  double resident_memory_bytes = 0, open_fds = 0, cpu_seconds = 0, start_time_seconds = 0;
};
ProcessStats process_stats();

// The service's families (docs/operations.md lists them); one per process.
struct Service {
  Registry registry;
  Family& http_requests;  // method, route, code
  Family& http_duration;  // method, route
  Family& runs;           // status
  Family& runs_running;
  Family& runs_queued;
  Family& runs_queue_limit;
  Family& workers;
  Family& run_duration;
  Family& sweeps;  // kind, status
  Family& telemetry_clients;
  Family& frames_dropped;
  Family& clients_dropped;
  Family& storage_write;
  Family& storage_queue_depth;
  Family& storage_errors;
  Family& build_info;  // version
  Family& resident_memory;
  Family& open_fds;
  Family& cpu_seconds;
  Family& start_time;
  Service();
  // Reads the process' gauges, then renders every family.
  std::string render();
};
Service& service();

}  // namespace lass::server::metrics
