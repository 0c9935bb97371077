#include "api/sweep.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

#include "api/abort_json.h"
#include "api/csv_writer.h"
#include "api/errors.h"
#include "api/result_strings.h"
#include "api/worker_threads.h"
#include "core/constants.h"
#include "core/sequencer.h"

namespace lass::api {

using nlohmann::json;

std::vector<double> sweep_times(double from_s, double to_s, double step_s) {
  std::vector<double> times;
  const long n = static_cast<long>(std::floor((to_s - from_s) / step_s + 1e-9));
  for (long i = 0; i <= n; ++i) times.push_back(from_s + static_cast<double>(i) * step_s);
  return times;
}

SweepRow sweep_row(double abort_time_s, const SimulationResult& r) {
  SweepRow row;
  row.abort_time_s = abort_time_s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!r.abort) {  // the abort time came after the run ended
    row.outcome = "loss";
    row.outcome_reason = "no abort: the run ended first (" + termination_reason_string(r) + ")";
    row.range_to_site_nmi = row.terminal_altitude_ft = nan;
    row.cause = "no_abort";
    row.margin = -1;
    return row;
  }
  const AbortSummary& a = *r.abort;
  row.outcome = to_string(a.outcome);
  row.outcome_reason = a.outcome_reason;
  row.range_to_site_nmi = a.terminal_reached ? a.terminal_range_to_site_nmi : nan;
  row.terminal_altitude_ft = a.terminal_reached ? a.terminal_altitude_ft : nan;
  row.max_accel_g = a.max_accel_g;
  row.max_q_psf = a.max_q_psf;
  row.max_alpha_deg = a.max_alpha_rad * kRadToDeg;
  row.mode_flown = to_string(a.mode_flown);
  row.site_name = a.site_name;
  row.cause = a.cause;
  row.margin = a.margin;
  row.settings = abort_settings(a);
  if (a.decision)
    for (const AbortCandidate& c : a.decision->candidates) {
      if (c.outcome != AbortOutcome::kSuccess) continue;
      bool& available = c.config.mode == AbortMode::kOrbit       ? row.orbit_available
                        : c.config.mode == AbortMode::kDownrange ? row.downrange_available
                                                                 : row.launch_site_available;
      available = true;
    }
  return row;
}

void validate_sweep_range(double from_s, double to_s, double step_s) {
  std::vector<FieldError> errors;
  if (!(step_s > 0)) errors.push_back({"--step", std::to_string(step_s) + ": must be positive"});
  if (!(from_s > 0))
    errors.push_back({"--from", std::to_string(from_s) + ": must be after liftoff (> 0)"});
  if (!(to_s >= from_s))
    errors.push_back({"--to", std::to_string(to_s) + ": must not be before --from"});
  if (errors.empty() && (to_s - from_s) / step_s > 100000)
    errors.push_back({"--step", std::to_string(step_s) + ": more than 100,000 cases"});
  if (!errors.empty()) throw ValidationError("sweep", errors);
}

void validate_sweep(const LoadedScenario& base, double from_s, double to_s, double step_s) {
  validate_sweep_range(from_s, to_s, step_s);
  if (base.scenario.abort.failure != AbortFailure::kOrbiterEngineOut) return;
  const double ignition = orbiter_ignition_s(base);
  if (!(from_s > ignition))
    throw ValidationError("sweep", {{"--from", std::to_string(from_s) +
                                                   ": an orbiter engine can fail only after the "
                                                   "orbiter's ignition at " +
                                                   std::to_string(ignition) + " s"}});
}

SweepResult run_sweep(const LoadedScenario& base, double from_s, double to_s, double step_s,
                      unsigned jobs, const SweepControl& control) {
  validate_sweep(base, from_s, to_s, step_s);
  const std::vector<double> times = sweep_times(from_s, to_s, step_s);
  SweepResult out;
  out.rows.resize(times.size());
  out.cases_total = times.size();
  if (jobs == 0) jobs = std::max(1u, std::thread::hardware_concurrency());

  // Every case flies the same launch up to its abort time. That shared flight (the abort block
  // with no abort time) is flown once, advanced under `mutex` in case order (the times
  // increase), and each case is forked from it at the last major-cycle boundary that is at least
  // one guidance interval (plus 1 us) before its abort time: before the abort can be commanded,
  // whatever the cycle it falls in, so the fork ends exactly as the case flown from liftoff
  // (Simulation::fork). A case that cannot be forked that way (abort within the first cycle)
  // is flown from liftoff.
  LaunchScenario shared_sc = base.scenario;
  shared_sc.abort.enabled = true;
  shared_sc.abort.time_s = std::numeric_limits<double>::infinity();
  Simulation shared(base.vehicle, shared_sc);
  shared.keep_samples = false;  // a row needs no samples (and a fork would copy them)
  const double lead_s = base.scenario.guidance_interval_s + 1e-6;
  std::mutex mutex;
  std::size_t next = 0;              // the next case to start (under `mutex`)
  std::atomic<std::size_t> done{0};  // cases finished, for on_progress only
  auto work = [&](const std::atomic<bool>& failed) {
    for (;;) {
      std::size_t i;
      std::unique_ptr<Simulation> sim;
      LaunchScenario sc = base.scenario;
      {
        const std::lock_guard<std::mutex> lock(mutex);
        if (next >= times.size() || failed) return;
        if (control.stop && control.stop->load(std::memory_order_relaxed)) return;
        i = next++;
        sc.abort.enabled = true;
        sc.abort.time_s = times[i];
        while (!shared.done() && shared.time_s() + lead_s < times[i]) shared.step_major();
        if (shared.time_s() > 0 && shared.time_s() + 1e-6 < times[i] && !shared.abort_commanded())
          sim = shared.fork(sc.abort);
      }
      if (!sim) sim = std::make_unique<Simulation>(base.vehicle, sc);
      sim->keep_samples = false;
      const SimulationResult result = sim->run();
      out.rows[i] = sweep_row(times[i], result);
      if (control.on_result) control.on_result(i, result);
      if (control.on_row) control.on_row(i, out.rows[i]);
      if (control.on_progress)
        control.on_progress(done.fetch_add(1, std::memory_order_relaxed) + 1, times.size());
    }
  };
  run_on_threads(std::min<std::size_t>(jobs, times.size()), work);
  // Stopped: cases 0..next-1 were started (in order) and all of them have finished.
  if (next < times.size()) {
    out.rows.resize(next);
    out.complete = false;
  }
  summarize(out);
  return out;
}

namespace {

// The boundaries of a mode auto sweep (rows in time order; none when no row has a decision).
std::vector<SweepBoundary> boundaries_of(const std::vector<SweepRow>& rows) {
  std::vector<SweepBoundary> out;
  const SweepRow* last_return = nullptr;
  const SweepRow *first_dr = nullptr, *last_dr = nullptr, *press = nullptr;
  for (const SweepRow& r : rows) {
    if (r.launch_site_available) last_return = &r;
    if (r.downrange_available) {
      if (!first_dr) first_dr = &r;
      last_dr = &r;
    }
    if (!r.orbit_available)
      press = nullptr;
    else if (!press)
      press = &r;
  }
  if (last_return) out.push_back({"negative_return", last_return->abort_time_s});
  if (first_dr) out.push_back({"first_downrange", first_dr->abort_time_s});
  if (last_dr) out.push_back({"last_downrange", last_dr->abort_time_s});
  if (press) out.push_back({"press_to_orbit", press->abort_time_s});
  std::stable_sort(out.begin(), out.end(),
                   [](const SweepBoundary& a, const SweepBoundary& b) { return a.t_s < b.t_s; });
  return out;
}

// Runs of consecutive rows that are not a success; the reason the most common cause among them
// (the earliest on a tie), the margin the best.
std::vector<SweepGap> gaps_of(const std::vector<SweepRow>& rows) {
  std::vector<SweepGap> out;
  std::size_t i = 0;
  while (i < rows.size()) {
    if (rows[i].outcome == "success") {
      ++i;
      continue;
    }
    std::size_t j = i;
    std::vector<std::pair<std::string, int>> counts;
    double margin = -std::numeric_limits<double>::infinity();
    for (; j < rows.size() && rows[j].outcome != "success"; ++j) {
      margin = std::max(margin, rows[j].margin);
      auto it = std::find_if(counts.begin(), counts.end(),
                             [&](const auto& c) { return c.first == rows[j].cause; });
      if (it == counts.end())
        counts.emplace_back(rows[j].cause, 1);
      else
        ++it->second;
    }
    const auto most =
        std::max_element(counts.begin(), counts.end(),
                         [](const auto& a, const auto& b) { return a.second < b.second; });
    out.push_back({rows[i].abort_time_s, rows[j - 1].abort_time_s, most->first, margin});
    i = j;
  }
  return out;
}

}  // namespace

void summarize(SweepResult& out) {
  out.success = out.miss = out.loss = 0;
  out.success_intervals.clear();
  bool open = false;
  for (const auto& row : out.rows) {
    if (row.outcome == "success") {
      ++out.success;
      if (!open) out.success_intervals.push_back({row.abort_time_s, row.abort_time_s});
      out.success_intervals.back().second = row.abort_time_s;
      open = true;
    } else {
      (row.outcome == "miss" ? out.miss : out.loss)++;
      open = false;
    }
  }
  out.intact_fraction =
      out.rows.empty() ? 0.0
                       : static_cast<double>(out.success) / static_cast<double>(out.rows.size());
  out.boundaries = boundaries_of(out.rows);
  out.gaps = gaps_of(out.rows);
}

json sweep_row_to_json(const SweepRow& r) {
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return {{"abort_time_s", r.abort_time_s},
          {"outcome", r.outcome},
          {"outcome_reason", r.outcome_reason},
          {"range_to_site_nmi", num(r.range_to_site_nmi)},
          {"terminal_altitude_ft", num(r.terminal_altitude_ft)},
          {"max_accel_g", r.max_accel_g},
          {"max_q_psf", r.max_q_psf},
          {"max_alpha_deg", r.max_alpha_deg},
          {"mode_flown", r.mode_flown},
          {"site_name", r.site_name.empty() ? json(nullptr) : json(r.site_name)},
          {"cause", r.cause},
          {"margin", r.margin},
          {"settings", r.settings},
          {"available",
           {{"launch_site", r.launch_site_available},
            {"downrange", r.downrange_available},
            {"orbit", r.orbit_available}}}};
}

SweepRow sweep_row_from_json(const json& j) {
  auto num = [&j](const char* k) {
    const auto it = j.find(k);
    return it != j.end() && it->is_number() ? it->get<double>()
                                            : std::numeric_limits<double>::quiet_NaN();
  };
  SweepRow r;
  r.abort_time_s = num("abort_time_s");
  r.outcome = j.value("outcome", "");
  r.outcome_reason = j.value("outcome_reason", "");
  r.range_to_site_nmi = num("range_to_site_nmi");
  r.terminal_altitude_ft = num("terminal_altitude_ft");
  r.max_accel_g = num("max_accel_g");
  r.max_q_psf = num("max_q_psf");
  r.max_alpha_deg = num("max_alpha_deg");
  r.mode_flown = j.value("mode_flown", "");
  const auto site = j.find("site_name");
  r.site_name = site != j.end() && site->is_string() ? site->get<std::string>() : "";
  r.cause = j.value("cause", "");
  r.margin = num("margin");
  r.settings = j.value("settings", json::object());
  const json available = j.value("available", json::object());
  r.launch_site_available = available.value("launch_site", false);
  r.downrange_available = available.value("downrange", false);
  r.orbit_available = available.value("orbit", false);
  return r;
}

json sweep_to_json(const SweepResult& s) {
  json rows = json::array();
  for (const auto& r : s.rows) rows.push_back(sweep_row_to_json(r));
  json intervals = json::array();
  for (const auto& [a, b] : s.success_intervals) intervals.push_back({a, b});
  json boundaries = json::array(), gaps = json::array();
  for (const auto& b : s.boundaries) boundaries.push_back({{"name", b.name}, {"t_s", b.t_s}});
  for (const auto& g : s.gaps)
    gaps.push_back(
        {{"from_s", g.from_s}, {"to_s", g.to_s}, {"reason", g.reason}, {"margin", g.margin}});
  json out{{"rows", rows},
           {"summary",
            {{"cases", s.rows.size()},
             {"success", s.success},
             {"miss", s.miss},
             {"loss", s.loss},
             {"success_intervals", intervals},
             {"intact_fraction", s.intact_fraction},
             {"boundaries", boundaries},
             {"gaps", gaps}}}};
  if (!s.complete) {
    out["summary"]["complete"] = false;
    out["summary"]["cases_total"] = s.cases_total;
  }
  return out;
}

std::string sweep_csv(const SweepResult& s) {
  std::string out;
  CsvWriter csv(out);
  for (const char* key : {"abort_time_s", "outcome", "range_to_site_nmi", "terminal_altitude_ft",
                          "max_accel_g", "max_q_psf", "max_alpha_deg", "mode_flown", "site_name",
                          "cause", "margin", "outcome_reason"})
    csv.text(key);
  csv.end_row();
  for (const auto& r : s.rows) {
    csv.number(r.abort_time_s).text(r.outcome).number(r.range_to_site_nmi);
    csv.number(r.terminal_altitude_ft).number(r.max_accel_g).number(r.max_q_psf);
    csv.number(r.max_alpha_deg).text(r.mode_flown).text(r.site_name).text(r.cause);
    csv.number(r.margin).text(r.outcome_reason).end_row();
  }
  return out;
}

}  // namespace lass::api
