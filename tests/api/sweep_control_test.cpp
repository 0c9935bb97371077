// run_sweep's control hooks (POST /api/sweeps/{id}/cancel, the sweep progress bar): a stopped
// sweep returns the first rows of the range, each bit-identical to that row of the sweep flown to
// the end, with the summary counted over them; the progress hook sees every case exactly once.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <set>

#include "api/scenario_json.h"
#include "api/sweep.h"

namespace lass::api {
namespace {

// Bit-identical, NaN equal to NaN.
void expect_same_row(const SweepRow& a, const SweepRow& b) {
  auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  EXPECT_EQ(a.abort_time_s, b.abort_time_s);
  EXPECT_EQ(a.outcome, b.outcome) << a.abort_time_s;
  EXPECT_EQ(a.outcome_reason, b.outcome_reason) << a.abort_time_s;
  EXPECT_TRUE(same(a.range_to_site_nmi, b.range_to_site_nmi)) << a.abort_time_s;
  EXPECT_TRUE(same(a.terminal_altitude_ft, b.terminal_altitude_ft)) << a.abort_time_s;
  EXPECT_EQ(a.max_accel_g, b.max_accel_g) << a.abort_time_s;
  EXPECT_EQ(a.max_q_psf, b.max_q_psf) << a.abort_time_s;
  EXPECT_EQ(a.max_alpha_deg, b.max_alpha_deg) << a.abort_time_s;
}

// The launch-site abort from 100 to 160 s every 2 s: 31 cases.
constexpr double kFrom = 100, kTo = 160, kStep = 2;
constexpr std::size_t kCases = 31;

TEST(SweepControl, StoppedAfterKCasesGivesTheFirstRowsOfTheFullSweep) {
  const LoadedScenario base = scenario_from_json(builtin_scenario("abort-launch-site"), "t");
  const SweepResult full = run_sweep(base, kFrom, kTo, kStep, 2);
  ASSERT_TRUE(full.complete);
  ASSERT_EQ(full.rows.size(), kCases);
  EXPECT_EQ(full.cases_total, kCases);

  // One thread: exactly k cases. Two threads: at least k, and the other thread stops after the
  // case it has in hand (a bound on that would be a bound on the scheduler, so only < all).
  constexpr std::size_t k = 6;
  SweepResult part;
  for (const unsigned jobs : {1u, 2u}) {
    std::atomic<bool> stop{false};
    SweepControl control;
    control.stop = &stop;
    control.on_progress = [&](std::size_t done, std::size_t) {
      if (done >= k) stop.store(true);
    };
    part = run_sweep(base, kFrom, kTo, kStep, jobs, control);
    EXPECT_FALSE(part.complete) << jobs;
    EXPECT_EQ(part.cases_total, kCases) << jobs;
    if (jobs == 1) {
      EXPECT_EQ(part.rows.size(), k);
    }
    EXPECT_GE(part.rows.size(), k) << jobs;
    EXPECT_LT(part.rows.size(), kCases) << jobs;
    int success = 0, miss = 0, loss = 0;
    for (std::size_t i = 0; i < part.rows.size(); ++i) {
      expect_same_row(part.rows[i], full.rows[i]);
      const std::string& o = full.rows[i].outcome;
      (o == "success" ? success : o == "miss" ? miss : loss)++;
    }
    EXPECT_EQ(part.success, success) << jobs;
    EXPECT_EQ(part.miss, miss) << jobs;
    EXPECT_EQ(part.loss, loss) << jobs;
  }

  const auto doc = sweep_to_json(part);
  EXPECT_EQ(doc["summary"]["cases"], part.rows.size());
  EXPECT_EQ(doc["summary"]["cases_total"], kCases);
  EXPECT_EQ(doc["summary"]["complete"], false);
  // A complete sweep's document (what `lass sweep` prints) has neither key.
  EXPECT_FALSE(sweep_to_json(full)["summary"].contains("complete"));
  EXPECT_FALSE(sweep_to_json(full)["summary"].contains("cases_total"));
}

TEST(SweepControl, StoppedBeforeTheStartFliesNothing) {
  const LoadedScenario base = scenario_from_json(builtin_scenario("abort-launch-site"), "t");
  const std::atomic<bool> stop{true};
  SweepControl control;
  control.stop = &stop;
  const SweepResult r = run_sweep(base, kFrom, kTo, kStep, 2, control);
  EXPECT_FALSE(r.complete);
  EXPECT_TRUE(r.rows.empty());
  EXPECT_EQ(r.cases_total, kCases);
  EXPECT_EQ(r.success + r.miss + r.loss, 0);
  EXPECT_TRUE(r.success_intervals.empty());
}

TEST(SweepControl, ProgressSeesEveryCaseOnceAndTheRowsAreUnchanged) {
  const LoadedScenario base = scenario_from_json(builtin_scenario("abort-launch-site"), "t");
  std::mutex mutex;
  std::multiset<std::size_t> seen;
  std::set<std::size_t> totals;
  SweepControl control;
  control.on_progress = [&](std::size_t done, std::size_t total) {
    const std::lock_guard lock(mutex);
    seen.insert(done);
    totals.insert(total);
  };
  const SweepResult r = run_sweep(base, kFrom, kTo, kStep, 2, control);
  EXPECT_TRUE(r.complete);
  ASSERT_EQ(seen.size(), kCases);
  std::size_t expected = 1;
  for (const std::size_t d : seen) EXPECT_EQ(d, expected++);  // 1..31, each once
  EXPECT_EQ(totals, std::set<std::size_t>{kCases});
  const SweepResult plain = run_sweep(base, kFrom, kTo, kStep, 1);
  ASSERT_EQ(r.rows.size(), plain.rows.size());
  for (std::size_t i = 0; i < r.rows.size(); ++i) expect_same_row(r.rows[i], plain.rows[i]);
}

}  // namespace
}  // namespace lass::api
