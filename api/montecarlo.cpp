#include "api/montecarlo.h"

#include <algorithm>
#include <atomic>
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

#include "api/csv_writer.h"
#include "api/errors.h"
#include "api/result_json.h"
#include "api/result_strings.h"
#include "api/sweep.h"
#include "api/vehicle_json.h"
#include "api/worker_threads.h"
#include "core/abort_outcome.h"
#include "core/constants.h"
#include "core/sequencer.h"

namespace lass::api {

using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const char* distribution_name(DispersedParameter::Distribution d) {
  switch (d) {
    case DispersedParameter::Distribution::kNormal:
      return "normal";
    case DispersedParameter::Distribution::kUniform:
      return "uniform";
    case DispersedParameter::Distribution::kChoice:
      return "choice";
  }
  return "";
}

// "T0:T1:DT" as three numbers, or a ValidationError naming --abort-times.
void parse_abort_times(const std::string& text, MonteCarloStudy& s) {
  double v[3];
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  in >> v[0] >> c1 >> v[1] >> c2 >> v[2];
  if (!in || c1 != ':' || c2 != ':' || in.peek() != std::char_traits<char>::eof())
    throw ValidationError("montecarlo",
                          {{"--abort-times", "\"" + text + "\": must be T0:T1:DT (seconds)"}});
  try {
    validate_sweep(s.base, v[0], v[1], v[2]);
  } catch (const ValidationError& e) {
    std::vector<FieldError> errors;
    for (const auto& fe : e.errors())
      errors.push_back({"--abort-times", fe.path + " " + fe.message});
    throw ValidationError("montecarlo", errors);
  }
  s.with_aborts = true;
  s.abort_from_s = v[0];
  s.abort_to_s = v[1];
  s.abort_step_s = v[2];
  s.abort_times_s = sweep_times(v[0], v[1], v[2]);
}

// Case k's documents: the scenario with its drawn scenario values and the vehicle source with
// the drawn vehicle values appended to vehicle_overrides.
json case_document(const MonteCarloStudy& study, std::size_t k) {
  json sc = study.base.canonical;
  sc.erase("dispersions");
  sc["name"] = study.base.scenario.name + " case " + std::to_string(k);
  const Dispersions& d = study.base.dispersions;
  for (std::size_t p = 0; p < d.parameters.size(); ++p) {
    const std::string& path = d.parameters[p].path;
    const double value = draw(d, k, p);
    if (path.rfind("/scenario/", 0) == 0)
      sc[json::json_pointer(path.substr(9))] = value;
    else
      sc["vehicle_overrides"].push_back({{"path", path.substr(8)}, {"value", value}});
  }
  return sc;
}

double percentile(std::vector<double> v, double p) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1) * p / 100.0;  // linear (type 7)
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

json number_or_null(double v) {
  return std::isnan(v) ? json(nullptr) : json(v);
}

double null_as_nan(const json& j) {
  return j.is_null() ? kNaN : j.get<double>();
}

// The figures of a row, by name: the summary's percentiles and the CSV's columns.
struct Figure {
  const char* name;
  double MonteCarloRow::*value;
};
constexpr Figure kFigures[] = {
    {"max_q_psf", &MonteCarloRow::max_q_psf},
    {"max_q_alpha_psf_deg", &MonteCarloRow::max_q_alpha_psf_deg},
    {"max_accel_g", &MonteCarloRow::max_accel_g},
    {"velocity_error_fps", &MonteCarloRow::velocity_error_fps},
    {"altitude_error_ft", &MonteCarloRow::altitude_error_ft},
    {"flight_path_error_deg", &MonteCarloRow::flight_path_error_deg},
    {"inclination_error_deg", &MonteCarloRow::inclination_error_deg},
    {"range_to_site_nmi", &MonteCarloRow::range_to_site_nmi},
};

// The row of one finished flight of case k: a launch (judged against the insertion tolerance
// and the structural limit) or an abort (its outcome).
MonteCarloRow row_of(const LoadedScenario& sc, std::size_t k, std::optional<double> abort_time_s,
                     const std::vector<double>& inputs, const SimulationResult& r) {
  MonteCarloRow row;
  row.case_index = k;
  row.abort_time_s = abort_time_s;
  row.inputs = inputs;
  row.status = to_string(r.status);
  row.termination_reason = termination_reason_string(r);
  row.max_q_psf = r.peaks.max_q_psf;
  row.max_q_alpha_psf_deg = r.peaks.max_q_alpha_psf_deg;
  row.max_accel_g = r.peaks.max_accel_g;
  row.insertion_t_s = row.velocity_error_fps = row.altitude_error_ft = kNaN;
  row.flight_path_error_deg = row.inclination_error_deg = row.range_to_site_nmi = kNaN;
  if (r.insertion) {
    const InsertionSummary& in = *r.insertion;
    const LaunchTargets& tg = r.targets;
    row.insertion_t_s = in.t_s;
    row.velocity_error_fps = in.velocity_error_fps;
    row.altitude_error_ft = in.orbit.altitude_ft - (tg.r_d_ft - sc.scenario.earth.mean_radius_ft);
    row.flight_path_error_deg =
        (in.orbit.flight_path_rad - std::atan2(tg.rdot_d_fps, tg.zdot_d_fps)) * kRadToDeg;
    row.inclination_error_deg = (in.orbit.inclination_rad - r.target_inclination_rad) * kRadToDeg;
  }
  if (abort_time_s) {
    const SweepRow s = sweep_row(*abort_time_s, r);
    row.outcome = s.outcome;
    row.outcome_reason = s.outcome_reason;
    row.success = s.outcome == "success";
    row.range_to_site_nmi = s.range_to_site_nmi;
    row.mode_flown = r.abort ? s.mode_flown : "";
    row.site_name = s.site_name;
    return row;
  }
  // A launch: lost to the structure or without insertion, a miss outside the tolerance.
  const InsertionTolerance& tol = sc.tolerance;
  row.outcome = "loss";
  if (r.structural_breach) {
    row.outcome_reason = limit_breach_text(*r.structural_breach);
    return row;
  }
  if (!r.insertion) {
    row.outcome_reason = "no insertion (" + row.termination_reason + ")";
    return row;
  }
  std::string off;
  auto check = [&](const char* what, double error, double limit, const char* unit) {
    if (std::abs(error) <= limit) return;
    off += (off.empty() ? "" : ", ") + std::string(what) + " " + fmt1(error) + " " + unit +
           " (tolerance " + fmt1(limit) + ")";
  };
  check("velocity error", row.velocity_error_fps, tol.velocity_fps, "ft/s");
  check("altitude error", row.altitude_error_ft, tol.altitude_ft, "ft");
  check("flight-path error", row.flight_path_error_deg, tol.flight_path_deg, "deg");
  check("inclination error", row.inclination_error_deg, tol.inclination_deg, "deg");
  row.success = off.empty();
  row.outcome = row.success ? "success" : "miss";
  row.outcome_reason = row.success ? "insertion within the tolerance" : "insertion off: " + off;
  return row;
}

// One case: its launch, or its aborts (a sweep of the case's launch on this thread).
std::vector<MonteCarloRow> fly_case(const MonteCarloStudy& study, std::size_t k) {
  const std::vector<double> inputs = case_inputs(study, k);
  std::vector<MonteCarloRow> rows;
  std::optional<LoadedScenario> loaded;
  try {
    loaded = scenario_from_documents(case_document(study, k), study.vehicle_source,
                                     "case " + std::to_string(k), false);
  } catch (const ValidationError& e) {
    // A draw outside a field's rule (a tail the study did not truncate): not flown, a failure.
    MonteCarloRow row;
    row.case_index = k;
    row.inputs = inputs;
    row.status = row.outcome = "invalid";
    row.outcome_reason = describe(e);
    while (!row.outcome_reason.empty() && row.outcome_reason.back() == '\n')
      row.outcome_reason.pop_back();
    row.insertion_t_s = row.velocity_error_fps = row.altitude_error_ft = kNaN;
    row.flight_path_error_deg = row.inclination_error_deg = row.range_to_site_nmi = kNaN;
    row.max_q_psf = row.max_q_alpha_psf_deg = row.max_accel_g = kNaN;
    if (!study.with_aborts) return {row};
    for (const double t : study.abort_times_s) {
      row.abort_time_s = t;
      rows.push_back(row);
    }
    return rows;
  }
  const LoadedScenario& sc = *loaded;
  if (!study.with_aborts) {
    Simulation sim(sc.vehicle, sc.scenario);
    sim.keep_samples = false;
    rows.push_back(row_of(sc, k, std::nullopt, inputs, sim.run()));
    return rows;
  }
  rows.resize(study.abort_times_s.size());
  SweepControl control;
  control.on_result = [&](std::size_t i, const SimulationResult& r) {
    rows[i] = row_of(sc, k, study.abort_times_s[i], inputs, r);
  };
  run_sweep(sc, study.abort_from_s, study.abort_to_s, study.abort_step_s, 1, control);
  return rows;
}

json probability_json(std::size_t successes, std::size_t n) {
  const auto [lo, hi] = clopper_pearson(successes, n);
  return {{"successes", successes},
          {"p_success", n ? static_cast<double>(successes) / static_cast<double>(n) : 0.0},
          {"p_success_lower_90", lo},
          {"p_success_upper_90", hi}};
}

}  // namespace

std::pair<double, double> clopper_pearson(std::size_t successes, std::size_t n, double confidence) {
  if (n == 0) return {0.0, 1.0};
  const double alpha = 1.0 - confidence;
  const auto x = static_cast<double>(successes), m = static_cast<double>(n);
  // In double throughout: Boost.Math's default promotes to long double, whose initialisers
  // fail under valgrind (it computes long double as double), so no profile of lass could run.
  using InDouble = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
  const double lo =
      successes == 0 ? 0.0 : boost::math::ibeta_inv(x, m - x + 1, alpha / 2, InDouble{});
  const double hi =
      successes == n ? 1.0 : boost::math::ibeta_inv(x + 1, m - x, 1 - alpha / 2, InDouble{});
  return {lo, hi};
}

MonteCarloStudy study_from_json(const json& doc, const std::string& source,
                                const StudyOverrides& overrides) {
  MonteCarloStudy s;
  json d = doc;
  if (d.is_object() && (overrides.cases || overrides.seed)) {
    if (!d.contains("dispersions") || !d["dispersions"].is_object())
      d["dispersions"] = json::object();
    if (overrides.cases) {
      if (*overrides.cases < 1 || *overrides.cases > 100000)
        throw ValidationError(
            source, {{"--cases", std::to_string(*overrides.cases) + ": must be in [1, 100000]"}});
      d["dispersions"]["cases"] = *overrides.cases;
    }
    if (overrides.seed) d["dispersions"]["seed"] = *overrides.seed;
  }
  s.base = scenario_from_json(d, source);
  const std::string vehicle_file = s.base.canonical.value("vehicle_file", std::string());
  s.vehicle_source =
      vehicle_file.empty() ? builtin_vehicle_document() : load_vehicle_document(vehicle_file);
  if (!overrides.abort_times.empty()) parse_abort_times(overrides.abort_times, s);
  json key = s.base.canonical;
  key["abort_times_s"] = s.abort_times_s;
  s.hash = fnv1a_hex(key.dump());
  return s;
}

std::vector<double> case_inputs(const MonteCarloStudy& study, std::size_t k) {
  std::vector<double> v;
  for (std::size_t p = 0; p < study.base.dispersions.parameters.size(); ++p)
    v.push_back(draw(study.base.dispersions, k, p));
  return v;
}

json case_scenario(const MonteCarloStudy& study, std::size_t k,
                   std::optional<double> abort_time_s) {
  json sc = case_document(study, k);
  if (abort_time_s) {
    sc["abort"]["enabled"] = true;
    sc["abort"]["time_s"] = *abort_time_s;
  }
  return sc;
}

MonteCarloResult run_montecarlo(const MonteCarloStudy& study, unsigned jobs,
                                const MonteCarloControl& control, std::size_t stride,
                                std::size_t offset) {
  const std::size_t cases = study.base.dispersions.cases;
  stride = std::max<std::size_t>(stride, 1);
  std::size_t total = 0;  // of the share, for the progress
  for (std::size_t k = offset; k < cases; k += stride) ++total;
  std::size_t next_of_share = offset;
  auto take = [&]() -> std::optional<std::size_t> {
    if (control.next_case) return control.next_case();
    if (next_of_share >= cases) return std::nullopt;
    const std::size_t k = next_of_share;
    next_of_share += stride;
    return k;
  };
  if (jobs == 0) jobs = std::max(1u, std::thread::hardware_concurrency());
  std::mutex mutex;
  std::vector<std::pair<std::size_t, std::vector<MonteCarloRow>>> flown;  // (case, rows)
  std::size_t started = 0;
  bool exhausted = false;
  auto work = [&](const std::atomic<bool>& failed) {
    for (;;) {
      std::optional<std::size_t> k;
      {
        const std::lock_guard<std::mutex> lock(mutex);
        if (exhausted || failed) return;
        if (control.stop && control.stop->load(std::memory_order_relaxed)) return;
        k = take();
        if (!k) {
          exhausted = true;
          return;
        }
        ++started;
      }
      std::vector<MonteCarloRow> rows = fly_case(study, *k);
      if (control.on_case) control.on_case(*k, rows);
      std::size_t d;
      {
        const std::lock_guard<std::mutex> lock(mutex);
        flown.emplace_back(*k, std::move(rows));
        d = flown.size();
      }
      if (control.on_progress) control.on_progress(d, control.next_case ? cases : total);
    }
  };
  run_on_threads(control.next_case ? jobs : std::min<std::size_t>(jobs, total), work);
  // Every case started has finished; in case order.
  std::sort(flown.begin(), flown.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  MonteCarloResult out;
  out.cases_done = started;
  out.complete = exhausted || (!control.next_case && started == total);
  for (auto& [k, rows] : flown)
    for (MonteCarloRow& r : rows) out.rows.push_back(std::move(r));
  return out;
}

json montecarlo_row_to_json(const MonteCarloStudy& study, const MonteCarloRow& r) {
  json inputs = json::object();
  const auto& params = study.base.dispersions.parameters;
  for (std::size_t p = 0; p < params.size() && p < r.inputs.size(); ++p)
    inputs[params[p].path] = r.inputs[p];
  json j = {{"case", r.case_index},
            {"inputs", inputs},
            {"success", r.success},
            {"status", r.status},
            {"termination_reason", r.termination_reason},
            {"outcome", r.outcome},
            {"outcome_reason", r.outcome_reason},
            {"insertion_t_s", number_or_null(r.insertion_t_s)},
            {"mode_flown", r.mode_flown},
            {"site_name", r.site_name}};
  if (r.abort_time_s) j["abort_time_s"] = *r.abort_time_s;
  for (const Figure& f : kFigures) j[f.name] = number_or_null(r.*f.value);
  return j;
}

MonteCarloRow montecarlo_row_from_json(const MonteCarloStudy& study, const json& j,
                                       const std::vector<double>* inputs) {
  MonteCarloRow r;
  r.case_index = j.at("case").get<std::size_t>();
  if (j.contains("abort_time_s")) r.abort_time_s = j["abort_time_s"].get<double>();
  if (inputs)
    r.inputs = *inputs;
  else
    for (const auto& p : study.base.dispersions.parameters)
      r.inputs.push_back(j.at("inputs").at(p.path).get<double>());
  r.success = j.at("success").get<bool>();
  r.status = j.at("status").get<std::string>();
  r.termination_reason = j.at("termination_reason").get<std::string>();
  r.outcome = j.at("outcome").get<std::string>();
  r.outcome_reason = j.at("outcome_reason").get<std::string>();
  r.insertion_t_s = null_as_nan(j.at("insertion_t_s"));
  r.mode_flown = j.at("mode_flown").get<std::string>();
  r.site_name = j.at("site_name").get<std::string>();
  for (const Figure& f : kFigures) r.*f.value = null_as_nan(j.at(f.name));
  return r;
}

namespace {

// montecarlo_to_json's document with an empty `rows` array (its summary is of every row).
json document_without_rows(const MonteCarloStudy& study, const MonteCarloResult& r) {
  const Dispersions& d = study.base.dispersions;
  json params = json::array();
  for (const auto& p : d.parameters) {
    json x = {{"path", p.path},
              {"distribution", distribution_name(p.distribution)},
              {"nominal", p.nominal}};
    if (p.distribution == DispersedParameter::Distribution::kNormal) {
      x["sigma"] = p.sigma;
      x["truncate_sigma"] = p.truncate_sigma;
    } else if (p.distribution == DispersedParameter::Distribution::kUniform) {
      x["low"] = p.low;
      x["high"] = p.high;
    } else {
      x["values"] = p.choices;
    }
    params.push_back(x);
  }
  json doc;
  doc["study"] = {{"scenario_name", study.base.scenario.name},
                  {"scenario_hash", study.base.hash},
                  {"study_hash", study.hash},
                  {"code_version", code_version()},
                  {"seed", d.seed},
                  {"cases", d.cases},
                  {"parameters", params},
                  {"abort_times_s", study.abort_times_s}};
  std::size_t successes = 0;
  for (const MonteCarloRow& row : r.rows) successes += row.success ? 1 : 0;
  doc["rows"] = json::array();
  json summary = probability_json(successes, r.rows.size());
  summary["cases"] = r.cases_done;
  summary["flights"] = r.rows.size();
  json pct = json::object();
  for (const Figure& f : kFigures) {
    std::vector<double> v;
    for (const MonteCarloRow& row : r.rows) v.push_back(row.*f.value);
    pct[f.name] = {{"p1", number_or_null(percentile(v, 1))},
                   {"p50", number_or_null(percentile(v, 50))},
                   {"p99", number_or_null(percentile(v, 99))}};
  }
  summary["percentiles"] = pct;
  if (!r.complete) summary["complete"] = false;
  doc["summary"] = summary;
  if (study.with_aborts) {
    json by = json::array();
    for (std::size_t i = 0; i < study.abort_times_s.size(); ++i) {
      std::size_t n = 0, ok = 0;
      for (const MonteCarloRow& row : r.rows)
        if (row.abort_time_s && *row.abort_time_s == study.abort_times_s[i]) {
          ++n;
          ok += row.success ? 1 : 0;
        }
      json x = probability_json(ok, n);
      x["abort_time_s"] = study.abort_times_s[i];
      x["cases"] = n;
      by.push_back(x);
    }
    doc["by_abort_time"] = by;
  }
  return doc;
}

}  // namespace

json montecarlo_to_json(const MonteCarloStudy& study, const MonteCarloResult& r) {
  json doc = document_without_rows(study, r);
  json& rows = doc["rows"];
  for (const MonteCarloRow& row : r.rows) rows.push_back(montecarlo_row_to_json(study, row));
  return doc;
}

// The rows' depth in the printed document (dump(1)): document, `rows`, row.
constexpr std::size_t kRowIndent = 2;

// dump(1) indents by depth alone, and JSON strings carry no raw newline: a row's text at depth
// kRowIndent is its own dump(1) with every line indented kRowIndent more.
std::string montecarlo_row_text(const MonteCarloStudy& study, const MonteCarloRow& r) {
  const std::string own = montecarlo_row_to_json(study, r).dump(1);
  std::string out(kRowIndent, ' ');
  out.reserve(own.size() + own.size() / 8);
  for (char c : own) {
    out.push_back(c);
    if (c == '\n') out.append(kRowIndent, ' ');
  }
  return out;
}

std::string montecarlo_document_text(const MonteCarloStudy& study, const MonteCarloResult& r,
                                     const std::vector<std::string>* row_texts) {
  if (row_texts && row_texts->size() != r.rows.size())
    throw std::logic_error("montecarlo_document_text: one text per row");
  // The document with its rows' array empty, which dump(1) prints "[]" at depth 1 (a string's
  // quote inside it is escaped, so this text stands once); the rows go in between.
  const std::string head = document_without_rows(study, r).dump(1);
  const std::string empty = "\n \"rows\": []";
  const std::size_t at = head.find(empty);
  if (at == std::string::npos || r.rows.empty()) return head;
  std::string out = head.substr(0, at + empty.size() - 1);  // up to and with the '['
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    out += i ? ",\n" : "\n";
    out += row_texts ? (*row_texts)[i] : montecarlo_row_text(study, r.rows[i]);
  }
  out += "\n ]";
  out.append(head, at + empty.size(), std::string::npos);
  return out;
}

std::string montecarlo_csv(const MonteCarloStudy& study, const MonteCarloResult& r) {
  std::string out;
  CsvWriter csv(out);
  csv.text("case").text("abort_time_s");
  for (const auto& p : study.base.dispersions.parameters) csv.text(p.path);
  for (const char* h : {"success", "status", "termination_reason", "outcome", "outcome_reason",
                        "insertion_t_s", "mode_flown", "site_name"})
    csv.text(h);
  for (const Figure& f : kFigures) csv.text(f.name);
  csv.end_row();
  for (const MonteCarloRow& row : r.rows) {
    csv.number(static_cast<double>(row.case_index)).number(row.abort_time_s.value_or(kNaN));
    for (double v : row.inputs) csv.number(v);
    csv.text(row.success ? "true" : "false").text(row.status).text(row.termination_reason);
    csv.text(row.outcome).text(row.outcome_reason).number(row.insertion_t_s);
    csv.text(row.mode_flown).text(row.site_name);
    for (const Figure& f : kFigures) csv.number(row.*f.value);
    csv.end_row();
  }
  return out;
}

}  // namespace lass::api
