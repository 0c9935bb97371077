#pragma once
// The work one run may ask for, in one place: the scenario readers check a document against
// these at validation (422 naming the field and the limit), the server's run reader checks the
// pacing, and docs/api.md ("Limits: work per run") and docs/scenario.md list the numbers. The
// ranges of the single fields are in the field tables (api/document_fields.h).

#include <string>

#include "api/json_reader.h"

namespace lass::api {

struct WorkLimits {
  // Samples a run may produce: max_time_s / sample_interval_s of a launch, duration_s /
  // sample_interval_s of a free flight. The nominal writes 243, a NESC case 301; 100,000 samples
  // are ~20 MB of `lass run` JSON and of the archive's rows.
  double samples = 100'000;
  // Integration steps a run may fly: max_time_s / minor_step_s, duration_s / step_s. The nominal
  // flies 2,400 (7,500 allowed by its max_time_s), the finest step of the step study (0.025 s)
  // 60,000 allowed; 200,000 are ~0.2 s of one core (RK4), which also bounds what validating an
  // abort (flying its launch) costs.
  double steps = 200'000;
  // realtime_factor: 0 flies as fast as it can; otherwise simulated seconds per wall-clock
  // second within [min, max]. Below 0.01 a full-length run would hold a worker for months.
  double min_realtime_factor = 0.01, max_realtime_factor = 1000;
  // Flights a Monte Carlo study of the service may ask for: cases x abort times (cases alone
  // without abort times), as many as a sweep's cases. 1,000 nominal launches take about a second
  // of both cores; an abort case of mode auto flies its candidates within one flight's budget.
  double study_flights = 100'000;
};
inline constexpr WorkLimits kWorkLimits{};

// Records an error at `key` of `r` when span_s / step_s exceeds `limit` `what`s ("minor
// cycles", "samples"): "<step>: max_time_s / minor_step_s = 1500000 minor cycles: at most
// 200000 per run". `span_key` names span_s in the message.
void check_work(JsonReader& r, const std::string& key, double step, const std::string& span_key,
                double span_s, double limit, const std::string& what);

}  // namespace lass::api
