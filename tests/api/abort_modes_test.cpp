// The abort-mode determinator (core/abort_modes.h) through the api: an auto abort flies exactly
// the fixed-mode abort its settings describe; its candidates are bounded and ordered; abort to
// orbit is judged from the state vector; an orbiter engine out halves the thrust and is flown
// on one engine; an abort commanded during the flight is the same as one at a preselected time;
// a sweep row equals the single run; the coverage targets of docs/aborts.md hold.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "api/abort_json.h"
#include "api/errors.h"
#include "api/result_json.h"
#include "api/scenario_json.h"
#include "api/sweep.h"
#include "core/abort_modes.h"
#include "core/abort_outcome.h"
#include "core/constants.h"
#include "core/sequencer.h"

namespace lass::api {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

LoadedScenario auto_at(double t_s, const char* failure = "booster_shutdown") {
  json doc = builtin_scenario("abort-auto");
  doc["abort"]["time_s"] = t_s;
  doc["abort"]["failure"] = failure;
  return scenario_from_json(doc, "auto");
}

// Everything a flight produces, as JSON, without the determinator's own record. Before the abort
// (up to the sample at the abort time) the READO range and range-heading are to the scenario's site
// (the pick is not yet known then): those two of the samples before the abort are left out too.
json flight_of(const SimulationResult& r, const LoadedScenario& sc) {
  json doc = result_to_json(r, sc);
  for (const char* k : {"candidates", "mode", "settings"}) doc["abort"].erase(k);
  for (const char* k : {"scenario_hash", "scenario_name"}) doc.erase(k);
  for (json& s : doc["samples"])
    if (r.abort && s["t_s"].get<double>() <= r.abort->commanded_t_s)
      for (const char* k : {"range_to_site_nmi", "range_heading_deg"}) s.erase(k);
  return doc;
}

// The first path where two documents differ ("" when equal), for a readable failure.
std::string first_difference(const json& a, const json& b) {
  const json patch = json::diff(a, b);
  return patch.empty() ? "" : patch[0]["path"].get<std::string>() + " " + patch[0].dump();
}

TEST(AbortModes, AnAutoAbortFliesItsSettingsBitForBit) {
  for (double t : {60.0, 190.0}) {
    const LoadedScenario sc = auto_at(t);
    const SimulationResult r = simulate(sc.vehicle, sc.scenario);
    ASSERT_TRUE(r.abort && r.abort->decision);
    const json settings = abort_settings(*r.abort);
    // The settings merged into the request's abort block: a fixed-mode scenario.
    json fixed_doc = builtin_scenario("abort-auto");
    fixed_doc["abort"]["time_s"] = t;
    fixed_doc["abort"].merge_patch(settings);
    ASSERT_NE(fixed_doc["abort"]["mode"], "auto");
    const LoadedScenario fixed = scenario_from_json(fixed_doc, "fixed");
    const SimulationResult f = simulate(fixed.vehicle, fixed.scenario);
    ASSERT_TRUE(f.abort && !f.abort->decision);
    EXPECT_EQ(first_difference(flight_of(r, sc), flight_of(f, fixed)), "") << "abort at " << t;
    EXPECT_EQ(r.abort->outcome, AbortOutcome::kSuccess) << t << ": " << r.abort->outcome_reason;
  }
}

TEST(AbortModes, CandidatesAreBoundedOrderedAndThePickIsTheMostPreferredSuccess) {
  const LoadedScenario sc = auto_at(120.0);
  const SimulationResult r = simulate(sc.vehicle, sc.scenario);
  const AbortDecision& d = *r.abort->decision;
  ASSERT_GE(d.candidates.size(), 3u);
  EXPECT_LE(d.candidates.size(), kMaxAbortCandidates);
  EXPECT_EQ(d.candidates.front().config.mode, AbortMode::kOrbit);
  bool any_success = false;
  for (const AbortCandidate& c : d.candidates) {
    EXPECT_NE(c.config.mode, AbortMode::kAuto);
    EXPECT_NE(c.outcome, AbortOutcome::kPending);
    // The margin's sign follows the outcome.
    if (c.outcome == AbortOutcome::kSuccess) {
      any_success = true;
      EXPECT_GT(c.margin, 0.0) << c.config.site_name;
    } else {
      EXPECT_LE(c.margin, 0.0) << c.config.site_name << ": " << c.outcome_reason;
    }
  }
  ASSERT_TRUE(any_success);
  const AbortCandidate& pick = d.candidates[d.chosen];
  EXPECT_EQ(pick.outcome, AbortOutcome::kSuccess);
  for (const AbortCandidate& c : d.candidates)
    if (c.outcome == AbortOutcome::kSuccess) {
      EXPECT_LE(mode_preference(c.config.mode), mode_preference(pick.config.mode));
      if (c.config.mode == pick.config.mode) {
        EXPECT_LE(c.margin, pick.margin + 1e-9);  // within 1e-9: a tie, the next criterion's
        // Each criterion's margin, smallest first: none beats the pick's before one falls short.
        for (std::size_t k = 0; k < std::min(c.margins.count, pick.margins.count); ++k) {
          const double mc = c.margins.smallest_first[k], mp = pick.margins.smallest_first[k];
          EXPECT_LE(mc, mp + 1e-9) << c.config.site_name << " criterion " << k;
          if (mc < mp - 1e-9) break;
        }
      }
    }
  EXPECT_EQ(r.abort->site_name, pick.config.site_name);
}

TEST(AbortModes, ChooseCandidatePrefersOrbitThenDownrangeThenLaunchSite) {
  auto cand = [](AbortMode m, AbortOutcome o, double margin) {
    AbortCandidate c;
    c.config.mode = m;
    c.outcome = o;
    c.margin = margin;
    c.margins.smallest_first[0] = margin;
    c.margins.count = 1;
    return c;
  };
  using M = AbortMode;
  using O = AbortOutcome;
  EXPECT_EQ(choose_candidate(
                {cand(M::kLaunchSite, O::kSuccess, 0.9), cand(M::kDownrange, O::kSuccess, 0.1)}),
            1u);
  EXPECT_EQ(
      choose_candidate({cand(M::kDownrange, O::kSuccess, 0.1), cand(M::kOrbit, O::kSuccess, 0.01)}),
      1u);
  EXPECT_EQ(choose_candidate({cand(M::kOrbit, O::kLoss, -0.5), cand(M::kDownrange, O::kMiss, -2),
                              cand(M::kLaunchSite, O::kLoss, -0.1)}),
            1u);  // no success: a miss before a loss
  EXPECT_EQ(
      choose_candidate({cand(M::kOrbit, O::kLoss, -0.5), cand(M::kDownrange, O::kLoss, -0.2)}),
      1u);  // then the larger margin
}

// Margins within 1e-9 tie (rounding in the last digits does not pick), and the next tightest
// criterion decides; all tied, the first.
TEST(AbortModes, ChooseCandidateBreaksTiesOnTheNextTightestCriterion) {
  auto cand = [](std::vector<double> smallest_first) {
    AbortCandidate c;
    c.config.mode = AbortMode::kDownrange;
    c.outcome = AbortOutcome::kSuccess;
    for (double m : smallest_first) c.margins.smallest_first[c.margins.count++] = m;
    c.margin = smallest_first.front();
    return c;
  };
  // The landing weight's 2/31 for both, to the last digits apart; the range then decides.
  EXPECT_EQ(choose_candidate(
                {cand({0.0645161290321948, 0.3, 0.9}), cand({0.0645161290321925, 0.5, 0.6})}),
            1u);
  EXPECT_EQ(choose_candidate(
                {cand({0.0645161290321925, 0.5, 0.6}), cand({0.0645161290321948, 0.3, 0.9})}),
            0u);
  EXPECT_EQ(choose_candidate({cand({0.0645, 0.2}), cand({0.0645 + 2e-9, 0.1})}), 1u);
  EXPECT_EQ(choose_candidate({cand({0.1, 0.2}), cand({0.1, 0.2 + 5e-10})}), 0u);
}

TEST(AbortModes, SitesAheadAndBehindFollowTheHeading) {
  AbortConfig request;
  request.sites = {{"north", 40.0, -80.0}, {"south", 10.0, -80.0}, {"east", 25.0, -60.0}};
  const GroundPoint here{25.0 * kDegToRad, -80.0 * kDegToRad, 0.0};  // heading north
  const std::vector<AbortCandidate> c = abort_candidates(request, here);
  std::vector<std::pair<AbortMode, std::string>> got;
  for (const auto& x : c) got.emplace_back(x.config.mode, x.config.site_name);
  // Orbit; north ahead (two downrange profiles); east (90 deg off) and south behind, nearest
  // first (south 15 deg, east ~18 deg away), two launch-site profiles each.
  ASSERT_EQ(c.size(), 1u + 2u + 4u);
  EXPECT_EQ(got[0].first, AbortMode::kOrbit);
  EXPECT_EQ(got[1], std::make_pair(AbortMode::kDownrange, std::string("north")));
  EXPECT_EQ(got[3], std::make_pair(AbortMode::kLaunchSite, std::string("south")));
  EXPECT_EQ(got[5], std::make_pair(AbortMode::kLaunchSite, std::string("east")));
  const GreatCircle g = great_circle(0, 0, 0, 90 * kDegToRad);
  EXPECT_NEAR(g.angle_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(g.bearing_rad, kPi / 2, 1e-12);
}

// An abort to orbit after an orbiter engine out at 300 s.
json engine_out_to_orbit() {
  json doc = builtin_scenario("abort-auto");
  doc["abort"]["mode"] = "orbit";
  doc["abort"]["failure"] = "orbiter_engine_out";
  doc["abort"]["time_s"] = 300.0;
  return doc;
}

TEST(AbortModes, AbortToOrbitIsJudgedFromTheStateVector) {
  json doc = engine_out_to_orbit();
  const LoadedScenario sc = scenario_from_json(doc, "ato");
  const SimulationResult r = simulate(sc.vehicle, sc.scenario);
  ASSERT_TRUE(r.abort && r.abort->orbit && r.insertion);
  EXPECT_EQ(r.abort->outcome, AbortOutcome::kSuccess) << r.abort->outcome_reason;
  // The orbit of the insertion state vector, recomputed here from r and v (two-body).
  const double mu = sc.scenario.earth.mu_ft3_s2;
  const Eigen::Vector3d rv = r.insertion->r_eci_ft, vv = r.insertion->v_eci_fps;
  const double a = 1.0 / (2.0 / rv.norm() - vv.squaredNorm() / mu);
  const double e = (vv.cross(rv.cross(vv)) / mu - rv.normalized()).norm();
  const double perigee_ft = a * (1 - e) - sc.scenario.earth.mean_radius_ft;
  EXPECT_NEAR(r.abort->orbit->perigee_alt_ft, perigee_ft, 1.0);
  EXPECT_GE(perigee_ft, sc.scenario.abort.orbit_perigee_altitude_ft - kOrbitPerigeeToleranceFt);
  // The lower target: apogee near 60 nmi, not the nominal 100.
  EXPECT_NEAR(r.abort->orbit->apogee_alt_ft / kFtPerNmi, 60.0, 2.0);
  // A target above what is left is lost, with its cause.
  doc["abort"]["orbit_target"] = {{"perigee_alt_nmi", 150.0}, {"apogee_alt_nmi", 150.0}};
  const LoadedScenario high = scenario_from_json(doc, "high");
  const SimulationResult h = simulate(high.vehicle, high.scenario);
  EXPECT_EQ(h.abort->outcome, AbortOutcome::kLoss);
  EXPECT_STREQ(h.abort->cause, "orbit_perigee_too_low");
}

TEST(AbortModes, AnOrbiterEngineOutHalvesTheThrustAndIsFlownOnOneEngine) {
  json doc = engine_out_to_orbit();
  const LoadedScenario sc = scenario_from_json(doc, "eo");
  const SimulationResult r = simulate(sc.vehicle, sc.scenario);
  const LoadedScenario nominal = scenario_from_json(builtin_scenario("nominal"), "n");
  const SimulationResult n = simulate(nominal.vehicle, nominal.scenario);
  auto at = [](const SimulationResult& x, double t) {
    for (const Sample& s : x.samples)
      if (std::abs(s.t_s - t) < 1e-9) return s;
    return Sample{};
  };
  // Same mass, one engine of two: half the thrust acceleration (unthrottled at 320 s).
  const Sample e = at(r, 320.0), b = at(n, 298.0);
  EXPECT_NEAR(at(r, 298.0).thrust_accel_g, b.thrust_accel_g, 1e-12);
  const double ratio = e.thrust_accel_g * e.weight_lb;
  const double both = at(n, 320.0).thrust_accel_g * at(n, 320.0).weight_lb;
  EXPECT_NEAR(ratio / both, 0.5, 0.01);
  // The failed engine's event, and attitude held: the errors stay small after the transient.
  bool engine_out = false;
  for (const Event& ev : r.events) engine_out |= ev.kind == "engine_out";
  EXPECT_TRUE(engine_out);
  for (const Sample& s : r.samples)
    if (s.t_s > 330 && s.phase == Phase::kOrbiterBurn && s.tgo_s > 10) {  // E-guidance's end aside
      EXPECT_LT(std::abs(s.pitch_error_rad), 2 * kDegToRad) << s.t_s;
      EXPECT_LT(std::abs(s.roll_error_rad), 2 * kDegToRad) << s.t_s;
      EXPECT_LT(std::abs(s.yaw_error_rad), 2 * kDegToRad) << s.t_s;
    }
  // Before the orbiter ignites an engine cannot fail: a validation error naming the time.
  doc["abort"]["time_s"] = 150.0;
  try {
    scenario_from_json(doc, "early");
    ADD_FAILURE() << "no error";
  } catch (const ValidationError& err) {
    ASSERT_FALSE(err.errors().empty());
    EXPECT_EQ(err.errors()[0].path, "/abort/time_s");
    EXPECT_THAT(err.errors()[0].message, HasSubstr("after the orbiter's ignition at"));
  }
}

TEST(AbortModes, AnAbortCommandedInFlightEqualsOneAtThatTime) {
  const LoadedScenario sc = auto_at(150.0);
  LaunchScenario unaborted = sc.scenario;
  unaborted.abort.enabled = false;
  Simulation live(sc.vehicle, unaborted);
  while (live.time_s() < 150.0 - 1e-9) live.step_major();
  AbortConfig call = sc.scenario.abort;
  EXPECT_EQ(live.command_abort_now(call), "");
  EXPECT_EQ(live.command_abort_now(call), "an abort is already commanded");
  const SimulationResult a = live.run();
  const SimulationResult b = simulate(sc.vehicle, sc.scenario);
  ASSERT_TRUE(a.abort && b.abort);
  EXPECT_EQ(a.abort->commanded_t_s, 150.0);
  EXPECT_EQ(first_difference(flight_of(a, sc), flight_of(b, sc)), "");
  // Once powered flight has ended, nothing is commanded.
  Simulation late(sc.vehicle, unaborted);
  late.run();
  EXPECT_EQ(late.command_abort_now(call), "powered flight has ended");
}

TEST(AbortModes, ASweepRowEqualsTheSingleRun) {
  const LoadedScenario sc = auto_at(120.0);
  const SweepResult s = run_sweep(sc, 110, 130, 10, 2);
  ASSERT_EQ(s.rows.size(), 3u);
  for (const SweepRow& row : s.rows) {
    const LoadedScenario one = auto_at(row.abort_time_s);
    const SweepRow single = sweep_row(row.abort_time_s, simulate(one.vehicle, one.scenario));
    EXPECT_EQ(sweep_row_to_json(row).dump(), sweep_row_to_json(single).dump());
  }
}

// The targets of docs/aborts.md, measured by the sweep: a booster shutdown over the booster
// phase (10 s to its cut-off) and an orbiter engine out from ignition + 5 s to insertion.
TEST(AbortModes, CoverageOfTheNominalAscent) {
  const LoadedScenario boost = auto_at(120.0);
  const SweepResult b = run_sweep(boost, 10, 210, 5);
  EXPECT_GE(b.intact_fraction, 0.90) << b.success << " of " << b.rows.size();
  for (const SweepGap& g : b.gaps) EXPECT_FALSE(g.reason.empty()) << g.from_s;
  const LoadedScenario eo = auto_at(300.0, "orbiter_engine_out");
  const SweepResult o = run_sweep(eo, 225, 420, 5);
  EXPECT_GE(o.intact_fraction, 0.70) << o.success << " of " << o.rows.size();
  // A boundary of each kind the chart names appears in time order.
  bool ordered = true;
  for (std::size_t i = 1; i < b.boundaries.size(); ++i)
    ordered &= b.boundaries[i - 1].t_s <= b.boundaries[i].t_s;
  EXPECT_TRUE(ordered);
}

}  // namespace
}  // namespace lass::api
