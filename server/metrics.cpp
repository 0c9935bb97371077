#include "server/metrics.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "api/result_json.h"

namespace lass::server::metrics {

namespace {

const char* type_name(Type t) {
  switch (t) {
    case Type::kCounter:
      return "counter";
    case Type::kGauge:
      return "gauge";
    case Type::kHistogram:
      return "histogram";
  }
  return "untyped";
}

// `\` and newline escaped, and `"` too in a label value (HELP text keeps its quotes).
std::string escape(std::string_view v, bool quotes) {
  std::string out;
  for (const char c : v) {
    if (c == '\\')
      out += "\\\\";
    else if (c == '\n')
      out += "\\n";
    else if (c == '"' && quotes)
      out += "\\\"";
    else
      out += c;
  }
  return out;
}

// `{a="x",b="y"}` of the family's names and the series' values, with `extra` (le) last; empty
// when there are no labels at all.
std::string label_set(const std::vector<std::string>& names, const std::vector<std::string>& values,
                      std::string_view extra_name = {}, std::string_view extra_value = {}) {
  std::string out;
  auto add = [&out](std::string_view name, std::string_view value) {
    out += out.empty() ? '{' : ',';
    out += name;
    out += "=\"";
    out += escape_label(value);
    out += '"';
  };
  for (std::size_t i = 0; i < names.size(); ++i) add(names[i], values[i]);
  if (!extra_name.empty()) add(extra_name, extra_value);
  if (!out.empty()) out += '}';
  return out;
}

}  // namespace

std::string format_value(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string escape_label(std::string_view v) {
  return escape(v, true);
}

const std::vector<double>& seconds_buckets() {
  static const std::vector<double> b = {0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10};
  return b;
}

Family::Family(std::string name, std::string help, Type type, std::vector<std::string> labels,
               std::vector<double> buckets)
    : name_(std::move(name)),
      help_(std::move(help)),
      type_(type),
      labels_(std::move(labels)),
      buckets_(std::move(buckets)) {
  if (labels_.empty()) touch({});
}

Family::Series& Family::series(const std::vector<std::string>& values) {
  if (values.size() != labels_.size())
    throw std::logic_error("metric " + name_ + ": " + std::to_string(values.size()) +
                           " label value(s) for " + std::to_string(labels_.size()) + " label(s)");
  auto it = series_.find(values);
  if (it == series_.end()) {
    it = series_.emplace(values, Series{}).first;
    it->second.buckets.assign(buckets_.size(), 0);
  }
  return it->second;
}

void Family::touch(const std::vector<std::string>& values) {
  std::lock_guard lock(mutex_);
  series(values);
}

void Family::inc(const std::vector<std::string>& values, double by) {
  std::lock_guard lock(mutex_);
  series(values).value += by;
}

void Family::set(const std::vector<std::string>& values, double v) {
  std::lock_guard lock(mutex_);
  series(values).value = v;
}

void Family::observe(const std::vector<std::string>& values, double x) {
  std::lock_guard lock(mutex_);
  Series& s = series(values);
  // The first bucket whose upper bound holds x (le: less or equal); beyond all: +Inf only.
  const auto b = std::lower_bound(buckets_.begin(), buckets_.end(), x);
  if (b != buckets_.end()) ++s.buckets[static_cast<std::size_t>(b - buckets_.begin())];
  s.sum += x;
  ++s.count;
}

void Family::render(std::string& out) const {
  out += "# HELP " + name_ + " " + escape(help_, false) + "\n";
  out += "# TYPE " + name_ + " " + type_name(type_) + "\n";
  std::lock_guard lock(mutex_);
  for (const auto& [values, s] : series_) {
    if (type_ != Type::kHistogram) {
      out += name_ + label_set(labels_, values) + " " + format_value(s.value) + "\n";
      continue;
    }
    std::uint64_t cumulative = 0;
    for (std::size_t i = 0; i < buckets_.size(); ++i) {
      cumulative += s.buckets[i];
      out += name_ + "_bucket" + label_set(labels_, values, "le", format_value(buckets_[i])) + " " +
             std::to_string(cumulative) + "\n";
    }
    out += name_ + "_bucket" + label_set(labels_, values, "le", "+Inf") + " " +
           std::to_string(s.count) + "\n";
    out += name_ + "_sum" + label_set(labels_, values) + " " + format_value(s.sum) + "\n";
    out += name_ + "_count" + label_set(labels_, values) + " " + std::to_string(s.count) + "\n";
  }
}

Family& Registry::add(std::string name, std::string help, Type type,
                      std::vector<std::string> labels, std::vector<double> buckets) {
  return *families_.emplace_back(std::make_unique<Family>(std::move(name), std::move(help), type,
                                                          std::move(labels), std::move(buckets)));
}

Family& Registry::counter(std::string name, std::string help, std::vector<std::string> labels) {
  return add(std::move(name), std::move(help), Type::kCounter, std::move(labels), {});
}

Family& Registry::gauge(std::string name, std::string help, std::vector<std::string> labels) {
  return add(std::move(name), std::move(help), Type::kGauge, std::move(labels), {});
}

Family& Registry::histogram(std::string name, std::string help, std::vector<std::string> labels,
                            std::vector<double> buckets) {
  return add(std::move(name), std::move(help), Type::kHistogram, std::move(labels),
             std::move(buckets));
}

std::string Registry::render() const {
  std::string out;
  for (const auto& f : families_) f->render(out);
  return out;
}

ProcessStats process_stats() {
  ProcessStats p;
  const double page = static_cast<double>(sysconf(_SC_PAGESIZE));
  const double ticks = static_cast<double>(sysconf(_SC_CLK_TCK));
  if (std::ifstream statm("/proc/self/statm"); statm) {
    double size = 0, resident = 0;
    if (statm >> size >> resident) p.resident_memory_bytes = resident * page;
  }
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator("/proc/self/fd", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
    ++p.open_fds;
  if (p.open_fds > 0) --p.open_fds;  // the iterator's own descriptor of /proc/self/fd
  // /proc/self/stat: fields after the command (which may hold spaces) in parentheses; utime and
  // stime are fields 14 and 15, starttime (ticks after boot) field 22; boot time is in /proc/stat.
  std::ifstream stat_file("/proc/self/stat");
  std::string stat((std::istreambuf_iterator<char>(stat_file)), std::istreambuf_iterator<char>());
  if (const auto close = stat.rfind(')'); close != std::string::npos) {
    std::istringstream rest(stat.substr(close + 2));
    std::vector<std::string> f((std::istream_iterator<std::string>(rest)),
                               std::istream_iterator<std::string>());
    // rest starts at field 3 (state): field n is f[n - 3].
    if (f.size() > 19 && ticks > 0) {
      p.cpu_seconds = (std::stod(f[11]) + std::stod(f[12])) / ticks;
      std::ifstream proc_stat("/proc/stat");
      for (std::string key; proc_stat >> key;) {
        if (key != "btime") continue;
        double btime = 0;
        if (proc_stat >> btime) p.start_time_seconds = btime + std::stod(f[19]) / ticks;
        break;
      }
    }
  }
  return p;
}

Service::Service()
    : http_requests(registry.counter("lass_http_requests_total",
                                     "HTTP requests answered, by method, route pattern and status "
                                     "code (WebSocket upgrades: 101)",
                                     {"method", "route", "code"})),
      http_duration(registry.histogram(
          "lass_http_request_duration_seconds",
          "Time from a request read whole to its response written, by method and route pattern",
          {"method", "route"}, seconds_buckets())),
      runs(registry.counter("lass_runs_total", "Runs that reached a final state, by that state",
                            {"status"})),
      runs_running(registry.gauge("lass_runs_running", "Runs being flown now")),
      runs_queued(registry.gauge("lass_runs_queued", "Runs waiting for a worker")),
      runs_queue_limit(registry.gauge("lass_runs_queue_limit",
                                      "Runs that may wait for a worker (--queue); beyond, POST "
                                      "/api/runs answers 503")),
      workers(registry.gauge("lass_runs_workers", "Simulations flown at once at most (--workers)")),
      run_duration(registry.histogram(
          "lass_run_duration_seconds",
          "Wall time of runs from their start to their final state "
          "(runs cancelled before they started are not observed)",
          {},
          {0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 60, 120, 300, 600, 1800, 3600})),
      sweeps(registry.counter("lass_sweeps_total",
                              "Abort sweeps and Monte Carlo studies that reached a final state, by "
                              "kind (sweep, study) and that state",
                              {"kind", "status"})),
      telemetry_clients(registry.gauge("lass_telemetry_clients", "Telemetry WebSockets open now")),
      frames_dropped(registry.counter("lass_telemetry_frames_dropped_total",
                                      "Telemetry frames never sent to a WebSocket client that "
                                      "was closed for falling behind (--ws-max-lag)")),
      clients_dropped(registry.counter("lass_telemetry_clients_dropped_total",
                                       "Telemetry WebSockets closed with 1013 for falling behind "
                                       "(--ws-max-lag)")),
      storage_write(registry.histogram("lass_storage_write_seconds",
                                       "Time of one archive transaction (a batch of queued "
                                       "writes), commit or failure",
                                       {}, seconds_buckets())),
      storage_queue_depth(registry.gauge("lass_storage_queue_depth",
                                         "Archive writes queued, not yet taken by the writer")),
      storage_errors(registry.counter("lass_storage_errors_total",
                                      "Archive writes that failed (each attempt; final states "
                                      "are retried)")),
      build_info(registry.gauge("lass_build_info", "The code version of this build (value 1)",
                                {"version"})),
      resident_memory(
          registry.gauge("process_resident_memory_bytes", "Resident memory size in bytes")),
      open_fds(registry.gauge("process_open_fds", "Open file descriptors")),
      cpu_seconds(registry.counter("process_cpu_seconds_total",
                                   "User and system CPU time spent in seconds")),
      start_time(registry.gauge("process_start_time_seconds",
                                "Start time of the process since the Unix epoch in seconds")) {
  for (const char* s : {"completed", "failed", "cancelled", "interrupted"}) {
    runs.touch({s});
    for (const char* kind : {"sweep", "study"}) sweeps.touch({kind, s});
  }
  build_info.set({api::code_version()}, 1);
}

std::string Service::render() {
  const ProcessStats p = process_stats();
  resident_memory.set(p.resident_memory_bytes);
  open_fds.set(p.open_fds);
  cpu_seconds.set(p.cpu_seconds);
  start_time.set(p.start_time_seconds);
  return registry.render();
}

Service& service() {
  static Service s;
  return s;
}

}  // namespace lass::server::metrics
