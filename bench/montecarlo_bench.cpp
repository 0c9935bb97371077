// Monte Carlo studies (api/montecarlo.h): 1,000 dispersed nominal launches (nominal-dispersed:
// 33 parameters, the design wind) on every hardware thread. Target: <= 1.5 s on 2 cores (goal
// 0.5 s). Each case is read from its documents (scenario and vehicle, with its drawn values) and
// flown without samples, as `lass montecarlo` does.
#include <benchmark/benchmark.h>

#include "api/montecarlo.h"

namespace {

void BM_MonteCarlo1000(benchmark::State& state) {
  nlohmann::json doc = lass::api::builtin_scenario("nominal-dispersed");
  doc["dispersions"]["cases"] = 1000;
  static const lass::api::MonteCarloStudy study = lass::api::study_from_json(doc, "bench");
  std::size_t cases = 0;
  for (auto _ : state) {
    const lass::api::MonteCarloResult r = lass::api::run_montecarlo(study, 0);
    if (r.rows.size() != 1000) {
      state.SkipWithError("the study did not produce 1,000 rows");
      break;
    }
    cases += r.rows.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["cases_per_s"] =
      benchmark::Counter(static_cast<double>(cases), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MonteCarlo1000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
