// Google Benchmarks of aborts: one whole abort run (the built-in downrange abort, flown from
// liftoff to its terminal state), a 1,000-case abort sweep on every hardware thread through
// api::run_sweep, the code path of `lass sweep`, and the determinator's 5-s coverage sweep.
#include <benchmark/benchmark.h>

#include "api/scenario_json.h"
#include "api/sweep.h"
#include "core/sequencer.h"

namespace {

const lass::api::LoadedScenario& abort_downrange() {
  static const lass::api::LoadedScenario sc = lass::api::scenario_from_json(
      lass::api::builtin_scenario("abort-downrange"), "abort-downrange");
  return sc;
}

void BM_AbortRun(benchmark::State& state) {
  const auto& sc = abort_downrange();
  for (auto _ : state) {
    lass::SimulationResult r = lass::simulate(sc.vehicle, sc.scenario);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_AbortRun)->Unit(benchmark::kMillisecond);

// 1,000 abort times from 5 s every 0.415 s (to 419.585 s): the range of docs/aborts.md's
// coverage sweep, 12 times denser. Wall time (UseRealTime): the cases run on other threads.
constexpr int kSweepCases = 1000;
constexpr double kSweepFrom = 5.0, kSweepStep = 0.415;

void BM_Sweep1000(benchmark::State& state) {
  const auto& sc = abort_downrange();
  const double to = kSweepFrom + (kSweepCases - 1) * kSweepStep;
  for (auto _ : state) {
    lass::api::SweepResult s = lass::api::run_sweep(sc, kSweepFrom, to, kSweepStep, 0);
    if (s.rows.size() != kSweepCases) {
      state.SkipWithError("the sweep did not produce 1000 rows");
      break;
    }
    benchmark::DoNotOptimize(s);
  }
  state.counters["cases"] = kSweepCases;
  state.counters["runs_per_s"] =
      benchmark::Counter(kSweepCases, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Sweep1000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// The abort-mode determinator's coverage study of docs/aborts.md: mode auto (every candidate
// flown in fast time at each abort time) every 5 s over the whole ascent, 10 s to 420 s (83
// cases), a booster shutdown, on every hardware thread. Target: within 10 s on 2 cores.
void BM_AutoCoverageSweep(benchmark::State& state) {
  static const lass::api::LoadedScenario sc =
      lass::api::scenario_from_json(lass::api::builtin_scenario("abort-auto"), "abort-auto");
  std::size_t flights = 0;
  for (auto _ : state) {
    lass::api::SweepResult s = lass::api::run_sweep(sc, 10.0, 420.0, 5.0, 0);
    if (s.rows.size() != 83) {
      state.SkipWithError("the sweep did not produce 83 rows");
      break;
    }
    benchmark::DoNotOptimize(s);
  }
  // Fast-time flights of one sweep: each case's candidates plus the pick flown.
  {
    lass::LaunchScenario one = sc.scenario;
    one.abort.time_s = 120.0;
    const lass::SimulationResult r = lass::simulate(sc.vehicle, one);
    flights = r.abort && r.abort->decision ? r.abort->decision->candidates.size() : 0;
  }
  state.counters["cases"] = 83;
  state.counters["candidates_at_120_s"] = static_cast<double>(flights);
}
BENCHMARK(BM_AutoCoverageSweep)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace
