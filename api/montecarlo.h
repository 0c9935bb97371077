#pragma once
// Monte Carlo studies (`lass montecarlo`, POST /api/studies; docs/montecarlo.md): a scenario
// with a `dispersions` block (api/dispersions.h) flown `cases` times, each case with the values
// its own random stream draws, so a case is the same flight whatever the thread count, the
// process count (MPI ranks) or the order the cases are flown in. With abort times each dispersed
// launch is flown once and forked at every abort time (api/sweep.h's run_sweep, one thread per
// case). Probabilities come with two-sided 90 % Clopper-Pearson bounds, the order statistics
// NASA/TP-2010-216447 sizes launch-vehicle Monte Carlo runs by.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "api/scenario_json.h"

namespace lass::api {

// A study: the nominal scenario (its dispersions block read), the vehicle document before its
// overrides, the abort times (none: launches only).
struct MonteCarloStudy {
  LoadedScenario base;
  nlohmann::json vehicle_source;  // the vehicle file's (or the built-in) document as read
  bool with_aborts = false;
  double abort_from_s = 0, abort_to_s = 0, abort_step_s = 0;
  std::vector<double> abort_times_s;
  std::string hash;  // of the study: the canonical scenario with its cases, seed, abort times
};

// The command line's (or the request's) replacements of the block's cases and seed, and the
// abort times "T0:T1:DT" ("" none).
struct StudyOverrides {
  std::optional<std::size_t> cases;
  std::optional<std::uint64_t> seed;
  std::string abort_times;
};

// Reads a scenario with a `dispersions` block. ValidationError naming `source` and the field
// (/dispersions/parameters/3/path, --cases, --abort-times, ...) for anything wrong.
MonteCarloStudy study_from_json(const nlohmann::json& doc, const std::string& source,
                                const StudyOverrides& overrides = {});

// Case k's drawn values, in parameter order.
std::vector<double> case_inputs(const MonteCarloStudy& study, std::size_t k);

// Case k as a self-contained scenario (no dispersions block; the drawn vehicle values as
// `vehicle_overrides`), with the abort enabled at `abort_time_s` when given. `lass run` flies it
// to exactly its row.
nlohmann::json case_scenario(const MonteCarloStudy& study, std::size_t k,
                             std::optional<double> abort_time_s = std::nullopt);

// One flight of a study: a dispersed launch, or one of its aborts.
struct MonteCarloRow {
  std::size_t case_index = 0;
  std::optional<double> abort_time_s;  // in a study with abort times
  std::vector<double> inputs;          // in parameter order
  bool success = false;
  std::string status, termination_reason, outcome, outcome_reason;
  double insertion_t_s = 0;  // NaN: no insertion
  double max_q_psf = 0, max_q_alpha_psf_deg = 0, max_accel_g = 0;
  // Insertion minus INITIA's target (NaN without insertion); an abort's terminal range to its
  // site (NaN without a terminal state, or a launch).
  double velocity_error_fps = 0, altitude_error_ft = 0, flight_path_error_deg = 0;
  double inclination_error_deg = 0, range_to_site_nmi = 0;
  std::string mode_flown, site_name;  // aborts ("" for a launch)
};

struct MonteCarloResult {
  std::vector<MonteCarloRow> rows;  // case order, then abort-time order
  std::size_t cases_done = 0;
  bool complete = true;  // false: stopped before every case of the share was flown
};

// Optional hooks of a study run by a service, with SweepControl's thread rules.
struct MonteCarloControl {
  std::function<void(std::size_t done, std::size_t total)> on_progress;  // cases
  const std::atomic<bool>* stop = nullptr;  // checked before each case is started
  // Each case's rows as soon as it is flown (its launch, or its aborts in abort-time order), from
  // the thread that flew it: a service stores them so that a study cut by a crash keeps them.
  std::function<void(std::size_t case_index, const std::vector<MonteCarloRow>& rows)> on_case;
  // Where the cases come from, when set (a work queue shared with other processes, as MPI ranks
  // share one): the next case to fly, nullopt when there is none left; called under a lock, so
  // from one thread at a time. Unset: the share of `stride` and `offset`.
  std::function<std::optional<std::size_t>()> next_case;
};

// Flies the cases k with k % stride == offset (1, 0: every case), or those control.next_case
// hands out, on `jobs` threads (0: all hardware threads), each case on one thread. The rows come
// in case order; a stopped study's are those of the cases started.
MonteCarloResult run_montecarlo(const MonteCarloStudy& study, unsigned jobs = 0,
                                const MonteCarloControl& control = {}, std::size_t stride = 1,
                                std::size_t offset = 0);

// {study, rows, summary, by_abort_time (with abort times)}: what `lass montecarlo` prints.
nlohmann::json montecarlo_to_json(const MonteCarloStudy& study, const MonteCarloResult& r);
nlohmann::json montecarlo_row_to_json(const MonteCarloStudy& study, const MonteCarloRow& r);
// With `inputs`, the row's drawn values are those (case_inputs of its case: a function of the
// seed and the case, so an MPI rank need not send them) and j's `inputs` is not read.
MonteCarloRow montecarlo_row_from_json(const MonteCarloStudy& study, const nlohmann::json& j,
                                       const std::vector<double>* inputs = nullptr);

// The printed document, montecarlo_to_json(...).dump(1) byte for byte, with its rows' text
// spliced in: `row_texts` (one per row of `r`, montecarlo_row_text's) lets rows be formatted where
// they were flown, an MPI rank's on that rank; without it the rows are formatted here.
std::string montecarlo_row_text(const MonteCarloStudy& study, const MonteCarloRow& r);
std::string montecarlo_document_text(const MonteCarloStudy& study, const MonteCarloResult& r,
                                     const std::vector<std::string>* row_texts = nullptr);
std::string montecarlo_csv(const MonteCarloStudy& study, const MonteCarloResult& r);

// Two-sided Clopper-Pearson interval of `successes` in `n` at `confidence` (0.90: 5 % in each
// tail); n = 0 gives [0, 1].
std::pair<double, double> clopper_pearson(std::size_t successes, std::size_t n,
                                          double confidence = 0.90);

}  // namespace lass::api
