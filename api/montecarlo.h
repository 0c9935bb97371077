#pragma once
// Monte Carlo studies (`lass montecarlo`, POST /api/studies): a scenario with a `dispersions`
// block flown `cases` times, each case with its parameters drawn from a random stream of
// (seed, case index, parameter index) alone, so a case draws the same numbers whatever the
// thread count, the process count (MPI ranks) or the order the cases are flown in. With abort
// times, each dispersed launch is flown once and forked at every abort time (api/sweep.h).
// Probabilities come with two-sided 90 % Clopper-Pearson bounds (NASA/TP-2010-216447 sizes
// launch-vehicle Monte Carlo runs by these order statistics).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api/scenario_json.h"

namespace lass::api {

// One dispersed parameter. `path` is a JSON pointer into the scenario ("/scenario/...") or into
// the vehicle document the scenario flies ("/vehicle/..."); it must exist and hold a number.
struct DispersedParameter {
  enum class Distribution { kNormal, kUniform, kChoice };
  std::string path;
  Distribution distribution = Distribution::kNormal;
  double nominal = 0;                  // the value at `path` in the undispersed documents
  double sigma = 0;                    // normal: absolute, or sigma_fraction x |nominal|
  double truncate_sigma = 0;           // normal: redraw beyond this many sigma (0: none)
  double low = 0, high = 0;            // uniform
  std::vector<double> choices;         // choice: one of these, equally likely
};

// A study: the undispersed scenario and vehicle documents, the parameters, the case count and
// seed, the abort times (empty: launches only).
struct MonteCarloStudy {
  nlohmann::json scenario;  // canonical, without its dispersions block
  nlohmann::json vehicle;   // the vehicle document the scenario flies
  std::uint64_t seed = 0;
  std::size_t cases = 0;
  std::vector<DispersedParameter> parameters;
  std::vector<double> abort_times_s;
  std::string hash;  // of the study document (scenario with dispersions, abort times)
};

// Reads a scenario document with a `dispersions` block; `cases`/`seed` (when given) replace the
// block's, abort times come from --abort-times T0:T1:DT (empty: none). Every parameter's path
// must exist and be numeric, and the nominal scenario must load: otherwise ValidationError naming
// `source` and the field (/dispersions/parameters/3/path, --abort-times, ...).
struct StudyOverrides {
  std::optional<std::size_t> cases;
  std::optional<std::uint64_t> seed;
  std::string abort_times;  // "T0:T1:DT" or ""
};
MonteCarloStudy study_from_json(const nlohmann::json& doc, const std::string& source,
                                const StudyOverrides& overrides = {});

// Case k's drawn value of every parameter, in parameter order.
std::vector<double> case_inputs(const MonteCarloStudy& study, std::size_t k);

// Case k as a self-contained scenario: the drawn values written into the scenario, the vehicle
// values as `vehicle_overrides`, no dispersions block. `lass run` flies it to exactly its row.
nlohmann::json case_scenario(const MonteCarloStudy& study, std::size_t k);

// One flight of a study: a dispersed launch, or one of its aborts.
struct MonteCarloRow {
  std::size_t case_index = 0;
  std::optional<double> abort_time_s;  // set in a study with abort times
  std::vector<double> inputs;          // in parameter order
  bool success = false;
  std::string status, termination_reason, outcome, outcome_reason;
  double insertion_t_s = 0;  // NaN: no insertion
  double max_q_psf = 0, max_q_alpha_psf_deg = 0, max_accel_g = 0;
  // Insertion minus target (NaN without insertion), and the abort's terminal range to its site
  // (NaN without a terminal state or for a launch).
  double velocity_error_fps = 0, altitude_error_ft = 0, flight_path_error_deg = 0;
  double inclination_error_deg = 0, range_to_site_nmi = 0;
  std::string mode_flown, site_name;  // aborts
};

struct MonteCarloResult {
  std::vector<MonteCarloRow> rows;  // case order, then abort-time order
  bool complete = true;
  std::size_t cases_done = 0;
};

// Optional hooks of a study run by a service; the same thread rules as SweepControl.
struct MonteCarloControl {
  std::function<void(std::size_t done, std::size_t total)> on_progress;  // cases
  std::function<void(const std::vector<MonteCarloRow>& case_rows)> on_case;
  const std::atomic<bool>* stop = nullptr;
};

// Flies the cases in [first, end) with index % stride == offset (the MPI ranks' cyclic shares;
// stride 1 offset 0: every case) on `jobs` threads (0: all hardware threads).
MonteCarloResult run_montecarlo(const MonteCarloStudy& study, unsigned jobs = 0,
                                const MonteCarloControl& control = {}, std::size_t stride = 1,
                                std::size_t offset = 0);

// {study: {...}, rows, summary, by_abort_time?}: the document `lass montecarlo` prints.
nlohmann::json montecarlo_to_json(const MonteCarloStudy& study, const MonteCarloResult& r);
nlohmann::json montecarlo_row_to_json(const MonteCarloStudy& study, const MonteCarloRow& r);
MonteCarloRow montecarlo_row_from_json(const MonteCarloStudy& study, const nlohmann::json& j);
std::string montecarlo_csv(const MonteCarloStudy& study, const MonteCarloResult& r);

// Two-sided Clopper-Pearson interval of `successes` in `n` at `confidence` (0.90: each tail
// 5 %); n = 0 gives [0, 1].
std::pair<double, double> clopper_pearson(std::size_t successes, std::size_t n,
                                          double confidence = 0.90);

}  // namespace lass::api
