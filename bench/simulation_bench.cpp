// Google Benchmarks of the simulation core: one major cycle (guidance + 5 minor cycles of AERO,
// EOM and the autopilot; reported per minor cycle too) and one whole nominal run.
#include <benchmark/benchmark.h>

#include "api/scenario_json.h"
#include "core/sequencer.h"

namespace {

const lass::api::LoadedScenario& nominal() {
  static const lass::api::LoadedScenario sc =
      lass::api::scenario_from_json(nlohmann::json::object(), "bench");
  return sc;
}

// Major cycles of the nominal flight, a new flight whenever one ends. keep_samples: as a run
// for the archive or a watcher (READO's display parameters every 2 s), or as a sweep's or a
// study's flight, which forms none (the cycle's physics alone).
void major_cycles(benchmark::State& state, bool keep_samples) {
  const auto& sc = nominal();
  const auto fresh = [&] {
    auto sim = std::make_unique<lass::Simulation>(sc.vehicle, sc.scenario);
    sim->keep_samples = keep_samples;
    return sim;
  };
  auto sim = fresh();
  for (auto _ : state) {
    if (sim->done()) {
      state.PauseTiming();
      sim = fresh();
      state.ResumeTiming();
    }
    sim->step_major();
  }
  // Seconds per minor cycle (5 per major cycle), guidance included.
  state.counters["per_minor_cycle"] = benchmark::Counter(
      5, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_MajorCycle(benchmark::State& state) {
  major_cycles(state, true);
}
BENCHMARK(BM_MajorCycle);

void BM_MajorCycleNoSamples(benchmark::State& state) {
  major_cycles(state, false);
}
BENCHMARK(BM_MajorCycleNoSamples);

void BM_NominalRun(benchmark::State& state) {
  const auto& sc = nominal();
  for (auto _ : state) {
    lass::SimulationResult r = lass::simulate(sc.vehicle, sc.scenario);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_NominalRun)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
