#pragma once
// Abort coverage sweeps (study objective 2.2 d): the scenario's abort flown at every abort time
// of a range, in parallel, one row per case. A row is built from the same simulate() call a
// single `lass run` makes, so it is identical to that run's abort summary.

#include <atomic>
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api/scenario_json.h"
#include "core/simulation_result.h"

namespace lass::api {

struct SweepRow {
  double abort_time_s = 0;
  std::string outcome, outcome_reason;
  double range_to_site_nmi = 0, terminal_altitude_ft = 0;  // NaN when no terminal state
  double max_accel_g = 0, max_q_psf = 0, max_alpha_deg = 0;
  // The abort flown (for mode auto the determinator's pick), its physical cause of a miss or
  // loss (abort_outcome.h's vocabulary, "" for a success), its margin, its settings.
  std::string mode_flown, site_name, cause;
  double margin = 0;
  nlohmann::json settings = nlohmann::json::object();
  // Mode auto: whether any candidate of each mode succeeded (the boundaries' inputs).
  bool launch_site_available = false, downrange_available = false, orbit_available = false;
};

// A named abort boundary of a coverage study, as the Shuttle's abort mode boundary charts name
// them (docs/aborts.md): negative_return (the last abort time a return succeeds), first_downrange
// and last_downrange (the first and last a downrange abort does), press_to_orbit (from here on an
// abort to orbit succeeds at every later time of the sweep).
struct SweepBoundary {
  std::string name;
  double t_s = 0;
};

// Consecutive abort times with no intact abort, with the physical cause of the flown (best)
// candidate's loss that is most common over them and the best margin among them.
struct SweepGap {
  double from_s = 0, to_s = 0;
  std::string reason;
  double margin = 0;
};

struct SweepResult {
  std::vector<SweepRow> rows;  // by abort time; the first rows of the range when not complete
  int success = 0, miss = 0, loss = 0;                       // over `rows`
  std::vector<std::pair<double, double>> success_intervals;  // [t0, t1] of consecutive successes
  double intact_fraction = 0;                                // success / rows
  std::vector<SweepBoundary> boundaries;                     // in time order (mode auto)
  std::vector<SweepGap> gaps;                                // every abort time lost, in order
  bool complete = true;         // false: stopped before every case of the range was flown
  std::size_t cases_total = 0;  // cases of the range (rows.size() when complete)
};

// Optional hooks of a sweep run by a service (the CLI passes none).
struct SweepControl {
  // After each finished case: cases done so far and the range's case count. Called from the
  // worker threads, concurrently and not necessarily in `done` order: it must be thread-safe and
  // cheap (it delays the next case of its thread).
  std::function<void(std::size_t done, std::size_t total)> on_progress;
  // After each finished case, before on_progress: its index in the range and its row. Same
  // threads and rules as on_progress (a service stores the rows as they are flown).
  std::function<void(std::size_t index, const SweepRow& row)> on_row;
  // After each finished case, before on_row: its index and the whole result its row came from
  // (a Monte Carlo study's rows read more of it than a sweep row holds).
  std::function<void(std::size_t index, const SimulationResult& result)> on_result;
  // Checked before each case is started: once true, no case is started; those in flight finish
  // and run_sweep returns the rows so far (complete = false when any case was left).
  const std::atomic<bool>* stop = nullptr;
};

// Abort times from..to (inclusive, within 1e-9) every step.
std::vector<double> sweep_times(double from_s, double to_s, double step_s);

// The row of one finished abort run.
SweepRow sweep_row(double abort_time_s, const SimulationResult& r);

// The range rules (positive step, from after liftoff, to not before from, at most 100,000
// cases); throws ValidationError naming --from, --to or --step.
void validate_sweep_range(double from_s, double to_s, double step_s);

// The range rules and those of the scenario's abort: an orbiter engine out (failure) only after
// the orbiter's ignition (--from). Throws ValidationError naming --from, --to or --step.
void validate_sweep(const LoadedScenario& base, double from_s, double to_s, double step_s);

// Runs every case on `jobs` threads (0: all hardware threads). Throws ValidationError for a bad
// range (field names --from, --to, --step) before running anything. The cases are started in
// abort-time order, so a stopped sweep's rows are the first rows of the range, each identical to
// that row of the complete sweep.
SweepResult run_sweep(const LoadedScenario& base, double from_s, double to_s, double step_s,
                      unsigned jobs = 0, const SweepControl& control = {});

// Fills s's success/miss/loss counts and success_intervals from s.rows.
void summarize(SweepResult& s);

// One row of sweep_to_json's `rows`, and back (null: NaN).
nlohmann::json sweep_row_to_json(const SweepRow& r);
SweepRow sweep_row_from_json(const nlohmann::json& j);

// {rows, summary: {cases, success, miss, loss, success_intervals}}; a result that is not complete
// adds summary.complete = false and summary.cases_total (so `lass sweep` output is unchanged).
nlohmann::json sweep_to_json(const SweepResult& s);
std::string sweep_csv(const SweepResult& s);

}  // namespace lass::api
