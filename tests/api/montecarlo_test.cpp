// Winds and Monte Carlo studies (api/montecarlo.h): a calm profile is the windless flight bit
// for bit and the design wind raises q-alpha; every dispersion path must name a number and each
// one of nominal-dispersed really moves the flight; a case draws the same values whatever the
// case count, the parameter list after it, the thread count or the shard; a row is the single
// run of its case scenario; Clopper-Pearson against published values.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "api/errors.h"
#include "api/montecarlo.h"
#include "api/result_json.h"
#include "api/scenario_json.h"
#include "core/sequencer.h"
#include "core/wind.h"

namespace lass::api {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

json launch_of(const LoadedScenario& sc) {
  json doc = result_to_json(simulate(sc.vehicle, sc.scenario), sc);
  for (const char* k : {"scenario_hash", "scenario_name"}) doc.erase(k);
  return doc;
}

json small_study(std::size_t cases) {
  return {{"name", "mc"},
          {"dispersions",
           {{"seed", 7},
            {"cases", cases},
            {"parameters",
             {{{"path", "/scenario/atmosphere/density_scale"},
               {"distribution", "normal"},
               {"sigma", 0.03},
               {"truncate_sigma", 3.0}},
              {{"path", "/vehicle/configurations/mated/engines/thrust_factors/0"},
               {"distribution", "normal"},
               {"sigma", 0.01}},
              {{"path", "/scenario/wind/speed_scale"},
               {"distribution", "uniform"},
               {"low", 0.0},
               {"high", 1.0}}}}}},
          {"wind", builtin_scenario("nominal-windy")["wind"]}};
}

TEST(Wind, CalmProfileIsTheWindlessFlightBitForBit) {
  json calm = builtin_scenario("nominal");
  calm["wind"] = {
      {"altitude_ft", {0.0, 50000.0}}, {"speed_fps", {0.0, 0.0}}, {"from_deg", {90.0, 90.0}}};
  EXPECT_EQ(launch_of(scenario_from_json(calm, "calm")),
            launch_of(scenario_from_json(builtin_scenario("nominal"), "nominal")));
  json scaled = builtin_scenario("nominal-windy");
  scaled["wind"]["speed_scale"] = 0.0;
  EXPECT_EQ(launch_of(scenario_from_json(scaled, "scaled")),
            launch_of(scenario_from_json(builtin_scenario("nominal"), "nominal")));
}

TEST(Wind, FromTheWestBlowsEastAndIsInterpolatedInAltitude) {
  WindProfile w;
  w.altitude_ft = {0, 10000};
  w.speed_fps = {0, 100};
  w.from_rad = {270 * kDegToRad, 270 * kDegToRad};
  // Up along X, the pole along Z: east = Z x X = Y, north = X x Y = Z.
  const Eigen::Vector3d r(2.09e7, 0, 0), pole(0, 0, 1);
  const Eigen::Vector3d v = wind_platform_fps(w, 5000, r, pole);
  EXPECT_NEAR(v.y(), 50.0, 1e-9);  // half-way up: half the speed, toward the east
  EXPECT_NEAR(v.x(), 0.0, 1e-9);
  EXPECT_NEAR(v.z(), 0.0, 1e-9);
  EXPECT_NEAR(wind_platform_fps(w, 20000, r, pole).y(), 100.0, 1e-9);  // held above the top
  w.from_offset_rad = 90 * kDegToRad;                                  // from the north: south
  EXPECT_NEAR(wind_platform_fps(w, 10000, r, pole).z(), -100.0, 1e-9);
}

TEST(Wind, DesignWindRaisesQAlphaAndACrosswindBreaksTheStack) {
  const json calm = launch_of(scenario_from_json(builtin_scenario("nominal"), "n"));
  const json windy = launch_of(scenario_from_json(builtin_scenario("nominal-windy"), "w"));
  const double qa_calm = calm["peaks"]["max_q_alpha_psf_deg"].get<double>();
  const double qa_windy = windy["peaks"]["max_q_alpha_psf_deg"].get<double>();
  EXPECT_GT(qa_calm, 500.0);
  EXPECT_GT(qa_windy, 3.0 * qa_calm);
  EXPECT_TRUE(windy["structural_breach"].is_null());
  ASSERT_FALSE(windy["insertion"].is_null());
  // The same profile straight across the track (launch azimuth 37.8 deg, wind from 127.8 deg)
  // exceeds the mated stack's 3,200 psf deg: a structural breach, and a loss in a study's row.
  json cross = builtin_scenario("nominal-windy");
  cross["wind"]["from_offset_deg"] = 127.8 - 270.0;
  const json r = launch_of(scenario_from_json(cross, "cross"));
  ASSERT_FALSE(r["structural_breach"].is_null());
  EXPECT_EQ(r["structural_breach"]["limit_value"], 3200.0);
  EXPECT_THAT(r["structural_breach"]["reason"].get<std::string>(), HasSubstr("q-alpha"));
  bool event = false;
  for (const auto& e : r["events"]) event = event || e["kind"] == "q_alpha_over_limit";
  EXPECT_TRUE(event);
}

TEST(Dispersions, EveryPathMustNameANumber) {
  for (const char* path : {"/scenario/launch/no_such_field", "/scenario/name",
                           "/vehicle/configurations/mated/engines/thrust_factors/12",
                           "/vehicle/stages", "/wind/speed_scale", "scenario/launch/pad_lat_deg"}) {
    json doc = small_study(4);
    doc["dispersions"]["parameters"][1]["path"] = path;
    try {
      study_from_json(doc, "bad");
      ADD_FAILURE() << path << " accepted";
    } catch (const ValidationError& e) {
      ASSERT_EQ(e.errors().size(), 1u) << path;
      EXPECT_EQ(e.errors()[0].path, "/dispersions/parameters/1/path");
      EXPECT_THAT(e.errors()[0].message, HasSubstr(path));
    }
  }
  json doc = small_study(4);
  doc["dispersions"]["parameters"][0].erase("sigma");
  EXPECT_THROW(study_from_json(doc, "no sigma"), ValidationError);
}

// Each parameter of nominal-dispersed moved to its 3-sigma value (a uniform one to the end away
// from its nominal) changes the flight: none is silently dropped on the way into the vehicle or
// the scenario.
TEST(Dispersions, EachParameterOfTheDispersedNominalMovesTheFlight) {
  const MonteCarloStudy study = study_from_json(builtin_scenario("nominal-dispersed"), "d");
  json base = study.base.canonical;
  base.erase("dispersions");
  const json nominal = launch_of(scenario_from_documents(base, study.vehicle_source, "n", false));
  ASSERT_GE(study.base.dispersions.parameters.size(), 25u);
  for (const DispersedParameter& p : study.base.dispersions.parameters) {
    double v = p.nominal + 3 * p.sigma;
    if (p.distribution == DispersedParameter::Distribution::kUniform)
      v = p.nominal == p.low ? p.high : p.low;
    json doc = base;
    if (p.path.rfind("/scenario/", 0) == 0)
      doc[json::json_pointer(p.path.substr(9))] = v;
    else
      doc["vehicle_overrides"].push_back({{"path", p.path.substr(8)}, {"value", v}});
    const json moved = launch_of(scenario_from_documents(doc, study.vehicle_source, p.path, false));
    EXPECT_NE(moved["peaks"], nominal["peaks"]) << p.path;
    EXPECT_NE(moved["insertion"], nominal["insertion"]) << p.path;
  }
}

TEST(MonteCarlo, ACaseDrawsFromItsOwnStreamOnly) {
  const MonteCarloStudy a = study_from_json(small_study(10), "a");
  const MonteCarloStudy b = study_from_json(small_study(40), "b");
  json more = small_study(10);
  more["dispersions"]["parameters"].push_back({{"path", "/scenario/launch/pad_height_ft"},
                                               {"distribution", "uniform"},
                                               {"low", 0.0},
                                               {"high", 5.0}});
  const MonteCarloStudy c = study_from_json(more, "c");
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_EQ(case_inputs(a, k), case_inputs(b, k));
    const auto with_more = case_inputs(c, k);
    EXPECT_EQ(std::vector<double>(with_more.begin(), with_more.begin() + 3), case_inputs(a, k));
  }
  json reseeded = small_study(10);
  reseeded["dispersions"]["seed"] = 8;
  EXPECT_NE(case_inputs(study_from_json(reseeded, "s"), 0), case_inputs(a, 0));
}

TEST(MonteCarlo, DrawsFollowTheirDistributions) {
  const MonteCarloStudy s = study_from_json(small_study(4000), "s");
  double sum = 0, sum2 = 0, lo = 1e9, hi = -1e9, umin = 1e9, umax = -1e9;
  for (std::size_t k = 0; k < 4000; ++k) {
    const auto x = case_inputs(s, k);
    sum += x[0] - 1.0;
    sum2 += (x[0] - 1.0) * (x[0] - 1.0);
    lo = std::min(lo, x[0]);
    hi = std::max(hi, x[0]);
    umin = std::min(umin, x[2]);
    umax = std::max(umax, x[2]);
  }
  const double mean = sum / 4000, sd = std::sqrt(sum2 / 4000 - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.03 / std::sqrt(4000.0));
  EXPECT_NEAR(sd, 0.03, 0.03 * 0.06);  // truncation at 3 sigma takes ~1.5 % off sigma
  EXPECT_GE(lo, 1.0 - 3 * 0.03);
  EXPECT_LE(hi, 1.0 + 3 * 0.03);
  EXPECT_GE(umin, 0.0);
  EXPECT_LT(umax, 1.0);
  EXPECT_GT(umax - umin, 0.99);
}

TEST(MonteCarlo, SameDocumentForAnyThreadCountAndAnyShards) {
  const MonteCarloStudy s = study_from_json(small_study(9), "s");
  const MonteCarloResult one = run_montecarlo(s, 1);
  const std::string expected = montecarlo_to_json(s, one).dump();
  EXPECT_EQ(montecarlo_to_json(s, run_montecarlo(s, 2)).dump(), expected);
  // Three cyclic shares, their rows through JSON and back, merged in case order.
  MonteCarloResult merged;
  merged.cases_done = 0;
  for (std::size_t r = 0; r < 3; ++r) {
    const MonteCarloResult part = run_montecarlo(s, 1, {}, 3, r);
    merged.cases_done += part.cases_done;
    for (const auto& row : part.rows)
      merged.rows.push_back(
          montecarlo_row_from_json(s, json::parse(montecarlo_row_to_json(s, row).dump())));
  }
  std::stable_sort(
      merged.rows.begin(), merged.rows.end(),
      [](const MonteCarloRow& a, const MonteCarloRow& b) { return a.case_index < b.case_index; });
  EXPECT_EQ(montecarlo_to_json(s, merged).dump(), expected);
}

// The printed text spliced from row texts is dump(1) of the document, byte for byte: rows
// formatted here or handed in (as MPI ranks format theirs), with and without abort times, and
// with no rows at all; a row read back with its case's draws given takes them.
TEST(MonteCarlo, DocumentTextIsTheDocumentsDumpWithRowsFormattedAnywhere) {
  const MonteCarloStudy s = study_from_json(small_study(4), "s");
  MonteCarloResult r = run_montecarlo(s, 2);
  EXPECT_EQ(montecarlo_document_text(s, r), montecarlo_to_json(s, r).dump(1));
  std::vector<std::string> texts;
  for (const auto& row : r.rows) texts.push_back(montecarlo_row_text(s, row));
  EXPECT_EQ(montecarlo_document_text(s, r, &texts), montecarlo_to_json(s, r).dump(1));
  texts.pop_back();
  EXPECT_THROW(montecarlo_document_text(s, r, &texts), std::logic_error);
  json without = montecarlo_row_to_json(s, r.rows[3]);
  without.erase("inputs");
  const std::vector<double> drawn = case_inputs(s, r.rows[3].case_index);
  EXPECT_EQ(drawn, r.rows[3].inputs);
  EXPECT_EQ(montecarlo_row_from_json(s, without, &drawn).inputs, r.rows[3].inputs);
  r.rows.clear();
  r.complete = false;
  EXPECT_EQ(montecarlo_document_text(s, r), montecarlo_to_json(s, r).dump(1));

  json doc = small_study(2);
  doc["abort"] = builtin_scenario("abort-auto")["abort"];
  const MonteCarloStudy a = study_from_json(doc, "a", {std::nullopt, std::nullopt, "130:150:20"});
  const MonteCarloResult ra = run_montecarlo(a, 2);
  EXPECT_EQ(montecarlo_document_text(a, ra), montecarlo_to_json(a, ra).dump(1));
}

TEST(MonteCarlo, ARowIsTheSingleRunOfItsCaseScenario) {
  const MonteCarloStudy s = study_from_json(small_study(3), "s");
  const json doc = montecarlo_to_json(s, run_montecarlo(s, 2));
  for (std::size_t k = 0; k < 3; ++k) {
    const LoadedScenario sc = scenario_from_json(case_scenario(s, k), "case");
    const json r = result_to_json(simulate(sc.vehicle, sc.scenario), sc);
    const json& row = doc["rows"][k];
    EXPECT_EQ(row["case"], k);
    EXPECT_EQ(row["insertion_t_s"], r["insertion"]["t_s"]);
    EXPECT_EQ(row["velocity_error_fps"], r["insertion"]["velocity_error_fps"]);
    EXPECT_EQ(row["max_q_psf"], r["peaks"]["max_q_psf"]);
    EXPECT_EQ(row["max_q_alpha_psf_deg"], r["peaks"]["max_q_alpha_psf_deg"]);
    EXPECT_EQ(row["inputs"]["/scenario/atmosphere/density_scale"],
              case_scenario(s, k)["atmosphere"]["density_scale"]);
  }
}

TEST(MonteCarlo, AbortTimesForkEachCaseAndGiveAProbabilityPerTime) {
  json doc = small_study(3);
  doc["abort"] = builtin_scenario("abort-auto")["abort"];
  const MonteCarloStudy s = study_from_json(doc, "s", {std::nullopt, std::nullopt, "130:150:20"});
  const json out = montecarlo_to_json(s, run_montecarlo(s, 2));
  ASSERT_EQ(out["rows"].size(), 6u);
  ASSERT_EQ(out["by_abort_time"].size(), 2u);
  EXPECT_EQ(out["by_abort_time"][1]["abort_time_s"], 150.0);
  EXPECT_EQ(out["by_abort_time"][1]["cases"], 3);
  // Row (case 2, 150 s) is the single run of case 2 with its abort at 150 s.
  const json& row = out["rows"][5];
  EXPECT_EQ(row["case"], 2);
  EXPECT_EQ(row["abort_time_s"], 150.0);
  const LoadedScenario sc = scenario_from_json(case_scenario(s, 2, 150.0), "case");
  const json r = result_to_json(simulate(sc.vehicle, sc.scenario), sc);
  EXPECT_EQ(row["outcome"], r["abort"]["outcome"]);
  EXPECT_EQ(row["outcome_reason"], r["abort"]["outcome_reason"]);
  EXPECT_EQ(row["mode_flown"], r["abort"]["mode_flown"]);
  EXPECT_EQ(row["max_q_alpha_psf_deg"], r["peaks"]["max_q_alpha_psf_deg"]);
  EXPECT_THROW(study_from_json(doc, "s", {std::nullopt, std::nullopt, "130-150"}), ValidationError);
}

// An orbiter engine out after separation: the sweep of each case finds the case's orbiter
// ignition (from its powered flight) and flies it; every row is an abort of the orbiter.
TEST(MonteCarlo, AnOrbiterEngineOutStudyFliesEveryAbortTime) {
  json doc = small_study(2);
  doc["abort"] = builtin_scenario("abort-auto")["abort"];
  doc["abort"]["failure"] = "orbiter_engine_out";
  doc["abort"]["time_s"] = 300.0;
  const MonteCarloStudy s = study_from_json(doc, "s", {std::nullopt, std::nullopt, "300:400:100"});
  const json out = montecarlo_to_json(s, run_montecarlo(s, 2));
  ASSERT_EQ(out["rows"].size(), 4u);
  for (const json& row : out["rows"]) {
    EXPECT_EQ(row["status"], "completed") << row.dump();
    EXPECT_EQ(row["mode_flown"], "orbit") << row.dump();  // auto's choice with one engine left
    EXPECT_TRUE(row["outcome"].is_string()) << row.dump();
  }
  EXPECT_EQ(out["by_abort_time"][1]["cases"], 2);
}

// Published values: 0 failures in n gives the one-sided bound (alpha)^(1/n); NASA/TP-2010-216447's
// example, 2,000 cases with 2 failures show 99.73 % at 90 % confidence (one-sided: two-sided 80 %).
TEST(MonteCarlo, ClopperPearsonBounds) {
  const auto [lo10, hi10] = clopper_pearson(10, 10);
  EXPECT_NEAR(lo10, std::pow(0.05, 0.1), 1e-12);
  EXPECT_EQ(hi10, 1.0);
  const auto [lo0, hi0] = clopper_pearson(0, 10);
  EXPECT_EQ(lo0, 0.0);
  EXPECT_NEAR(hi0, 1 - std::pow(0.05, 0.1), 1e-12);
  EXPECT_NEAR(clopper_pearson(1998, 2000, 0.80).first, 0.9973, 0.00005);
  const auto [lo, hi] = clopper_pearson(50, 100);
  EXPECT_NEAR(lo + hi, 1.0, 1e-12);      // symmetric about one half
  EXPECT_NEAR(hi - 0.5, 0.0822, 0.005);  // near the normal approximation's 1.645 sqrt(pq/n)
  EXPECT_EQ(clopper_pearson(0, 0), std::make_pair(0.0, 1.0));
}

}  // namespace
}  // namespace lass::api
