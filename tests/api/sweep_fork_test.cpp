// The shared-flight sweep (issue 8): Simulation::fork and run_sweep must give exactly what a run
// flown from liftoff gives, for abort times on and between guidance cycles, in the first cycle,
// and after the end of the launch.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "api/result_json.h"
#include "api/scenario_json.h"
#include "api/sweep.h"
#include "core/sequencer.h"

namespace lass::api {
namespace {

using nlohmann::json;

LoadedScenario with_abort_at(const char* name, double time_s) {
  json doc = builtin_scenario(name);
  doc["abort"]["time_s"] = time_s;
  return scenario_from_json(doc, "single");
}

// Bit-identical, NaN equal to NaN.
void expect_same(double a, double b, const char* what, double t) {
  if (std::isnan(a) && std::isnan(b)) return;
  EXPECT_EQ(a, b) << what << " at abort time " << t;
}

TEST(SweepFork, AForkEndsExactlyAsTheRunFromLiftoff) {
  const LoadedScenario base = scenario_from_json(builtin_scenario("abort-downrange"), "t");
  LaunchScenario shared_sc = base.scenario;
  shared_sc.abort.time_s = std::numeric_limits<double>::infinity();
  Simulation shared(base.vehicle, shared_sc);
  // Forked 1.7 s ahead of an abort between cycles (248.3 s) and 3 s ahead of one on a cycle.
  for (const double abort_t : {248.3, 263.0}) {
    while (shared.time_s() + 1.7 < abort_t) shared.step_major();
    ASSERT_FALSE(shared.abort_commanded());
    const LoadedScenario single = with_abort_at("abort-downrange", abort_t);
    const SimulationResult forked = shared.fork(single.scenario.abort)->run();
    const SimulationResult direct = simulate(single.vehicle, single.scenario);
    ASSERT_TRUE(forked.abort && direct.abort);
    EXPECT_EQ(result_to_json(forked, single).dump(), result_to_json(direct, single).dump())
        << abort_t;
  }
  EXPECT_FALSE(shared.done());  // the shared flight itself flies on without an abort
  shared.run();
  EXPECT_FALSE(shared.result().abort);
}

TEST(SweepFork, SweepRowsEqualTheRunsFromLiftoff) {
  // 0.45 s steps: cases in the first guidance cycle (flown from liftoff), between and on cycle
  // boundaries; the launch-site abort reverses, so its rows differ from case to case.
  const LoadedScenario base = scenario_from_json(builtin_scenario("abort-launch-site"), "t");
  for (const auto& [from, to] : {std::pair{0.3, 2.1}, std::pair{149.6, 151.4}}) {
    const SweepResult sweep = run_sweep(base, from, to, 0.45, 2);
    ASSERT_EQ(sweep.rows.size(), 5u);
    for (const SweepRow& row : sweep.rows) {
      const LoadedScenario single = with_abort_at("abort-launch-site", row.abort_time_s);
      const SweepRow again = sweep_row(row.abort_time_s, simulate(single.vehicle, single.scenario));
      EXPECT_EQ(again.outcome, row.outcome) << row.abort_time_s;
      EXPECT_EQ(again.outcome_reason, row.outcome_reason) << row.abort_time_s;
      expect_same(again.range_to_site_nmi, row.range_to_site_nmi, "range", row.abort_time_s);
      expect_same(again.terminal_altitude_ft, row.terminal_altitude_ft, "alt", row.abort_time_s);
      expect_same(again.max_accel_g, row.max_accel_g, "accel", row.abort_time_s);
      expect_same(again.max_q_psf, row.max_q_psf, "q", row.abort_time_s);
      expect_same(again.max_alpha_deg, row.max_alpha_deg, "alpha", row.abort_time_s);
    }
  }
}

TEST(SweepFork, CasesAfterTheLaunchEndedHaveNoAbort) {
  // The nominal ends 60 s after insertion (about 483 s); validation does not apply to sweeps'
  // times beyond the powered flight, which the rows report as "the run ended first".
  const LoadedScenario base = scenario_from_json(builtin_scenario("abort-downrange"), "t");
  const SweepResult sweep = run_sweep(base, 600, 601, 1, 2);
  ASSERT_EQ(sweep.rows.size(), 2u);
  for (const SweepRow& row : sweep.rows) {
    EXPECT_EQ(row.outcome, "loss");
    EXPECT_EQ(row.outcome_reason, "no abort: the run ended first (coast_complete)");
  }
}

}  // namespace
}  // namespace lass::api
