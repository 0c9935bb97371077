// Bounded work for every request (issue 14): every number of a scenario has a physical range,
// a run's samples and steps are within the work budget (api/limits.h), the pacing is bounded, a
// partial launch block takes the defaults, and validating aborts of one launch flies it once
// (api/powered_flight_cache.h).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

#include "api/document_fields.h"
#include "api/errors.h"
#include "api/free_flight_json.h"
#include "api/limits.h"
#include "api/powered_flight_cache.h"
#include "api/request_json.h"
#include "api/scenario_json.h"
#include "core/sequencer.h"

namespace lass::api {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

std::vector<FieldError> launch_errors(const json& doc) {
  try {
    scenario_from_json(doc, "t");
  } catch (const ValidationError& e) {
    return e.errors();
  }
  return {};
}

std::vector<FieldError> free_flight_errors(const json& doc) {
  try {
    free_flight_from_json(doc, "t");
  } catch (const ValidationError& e) {
    return e.errors();
  }
  return {};
}

// The one error of a document, which must be at `path`.
FieldError only_error(const std::vector<FieldError>& errors, const std::string& path) {
  EXPECT_EQ(errors.size(), 1u);
  for (const auto& e : errors) EXPECT_EQ(e.path, path) << e.message;
  return errors.empty() ? FieldError{} : errors[0];
}

json with(json doc, const std::string& pointer, const json& v) {
  doc[json::json_pointer(pointer)] = v;
  return doc;
}

TEST(ScenarioRanges, EveryNumberOfBothScenarioTablesHasAFiniteRange) {
  for (const auto* table : {&launch_scenario_fields(), &free_flight_scenario_fields()})
    for (const auto& f : *table)
      if (f.type == FieldType::kNumber || f.type == FieldType::kNumbers) {
        EXPECT_TRUE(std::isfinite(f.lo) && std::isfinite(f.hi)) << f.path << ": " << rule_text(f);
      }
}

// The numbers of array rows are held to the row's range one by one (the table's probe covers
// the single numbers: tests/api/field_table_test.cpp).
TEST(ScenarioRanges, TheReadersHoldEachNumberOfAnArrayToItsRange) {
  // nominal-windy: the nominal with a wind profile (the nominal's arrays of it are empty). The
  // dispersed parameters' values are held by the block's reader (MonteCarlo tests).
  const json nominal = builtin_scenario("nominal-windy");
  for (const auto& f : launch_scenario_fields()) {
    if (f.type != FieldType::kNumbers || f.path.rfind("dispersions/parameters/", 0) == 0) continue;
    json doc = nominal;
    json& items = doc[json::json_pointer("/" + f.path)];
    items.back() = f.hi + 1;  // the last: a time beyond the range is still increasing
    const FieldError e =
        only_error(launch_errors(doc), "/" + f.path + "/" + std::to_string(items.size() - 1));
    EXPECT_THAT(e.message, HasSubstr(range_message(f))) << f.path;
  }
  // nesc-08: the sphere in a wind shear (a profile of four break points).
  const json sphere = nesc_scenario("nesc-08");
  for (const auto& f : free_flight_scenario_fields()) {
    if (f.type != FieldType::kNumbers) continue;
    // A wind profile's last break point beyond the range (still increasing), a vector's second.
    const bool wind = f.path.rfind("wind/", 0) == 0;
    const std::string item =
        "/" + f.path + "/" +
        std::to_string(wind ? sphere[json::json_pointer("/" + f.path)].size() - 1 : 1);
    const FieldError e =
        only_error(free_flight_errors(with(sphere, item, wind ? f.hi + 1 : f.lo - 1)), item);
    EXPECT_THAT(e.message, HasSubstr(range_message(f))) << f.path;
  }
}

// The values the probe found accepted (issue 14), each now a 422 naming field, value and rule.
TEST(ScenarioRanges, TheUnboundedValuesOfTheProbeAreRefused) {
  const std::vector<std::pair<std::string, json>> cases = {
      {"/sequence/separation_delay_s", 1e308},
      {"/sequence/ignition_delay_s", 1e308},
      {"/sequence/loss_of_control_persist_s", 1e308},
      {"/guidance/tgo_init_lead_s", 1e308},
      {"/guidance/pitch_profile_cutoff_s", 1e308},
      {"/orbit/apogee_alt_nmi", 1e300},
      {"/orbit/perigee_alt_nmi", 1e6},
      {"/abort/burnout_fit/a0", 1e308},
      {"/abort/burnout_fit/a1", -1e308},
      {"/abort/burnout_fit/a2", -1e308},
      {"/abort/time_s", 1e308},
      {"/abort/success/min_altitude_ft", -1e308},
      {"/abort/terminal_energy/velocity_fps", 1e308},
  };
  for (const auto& [path, v] : cases) {
    const FieldError e = only_error(launch_errors(with(json::object(), path, v)), path);
    EXPECT_THAT(e.message, HasSubstr(short_value(v) + ": must be")) << path;
  }
  // Apogee not below perigee still holds within the range.
  const json low = {{"orbit", {{"perigee_alt_nmi", 150.0}, {"apogee_alt_nmi", 120.0}}}};
  EXPECT_THAT(only_error(launch_errors(low), "/orbit/apogee_alt_nmi").message,
              HasSubstr("must not be below perigee_alt_nmi"));
  EXPECT_TRUE(
      launch_errors({{"orbit", {{"perigee_alt_nmi", 50.0}, {"apogee_alt_nmi", 2000.0}}}}).empty());
}

TEST(ScenarioRanges, EveryBuiltInScenarioValidates) {
  for (const auto& name : builtin_scenario_names()) {
    const json doc = builtin_scenario(name);
    if (doc.value("kind", "launch") == "free_flight")
      EXPECT_TRUE(free_flight_errors(doc).empty()) << name;
    else
      EXPECT_TRUE(launch_errors(doc).empty()) << name;
  }
}

// -- the work budget ----------------------------------------------------------------------------

TEST(WorkBudget, MinorCyclesOfALaunchAreBounded) {
  // 1000 s / 0.005 s = 200,000 cycles: at the limit; 1500 s / 0.001 s = 1.5 million is not.
  EXPECT_TRUE(
      launch_errors({{"minor_step_s", 0.005}, {"sequence", {{"max_time_s", 1000}}}}).empty());
  const FieldError e = only_error(launch_errors({{"minor_step_s", 0.001}}), "/minor_step_s");
  EXPECT_EQ(e.message,
            "0.001: max_time_s / minor_step_s = 1500000 minor cycles: at most 200000 per run "
            "(docs/api.md, Limits)");
  // The 1e-6 s step, and a step that makes the quotient overflow.
  only_error(launch_errors({{"minor_step_s", 1e-6}}), "/minor_step_s");
  const auto tiny = launch_errors({{"minor_step_s", 4.9e-324}});
  EXPECT_TRUE(std::any_of(tiny.begin(), tiny.end(), [](const FieldError& e) {
    return e.path == "/minor_step_s" && e.message.find("= inf minor cycles") != std::string::npos;
  }));
}

TEST(WorkBudget, SamplesOfALaunchAreBounded) {
  EXPECT_TRUE(
      launch_errors({{"sample_interval_s", 0.01}, {"sequence", {{"max_time_s", 1000}}}}).empty());
  const FieldError e =
      only_error(launch_errors({{"sample_interval_s", 1e-6}}), "/sample_interval_s");
  EXPECT_THAT(e.message, HasSubstr("1e-06: max_time_s / sample_interval_s = 1500000000 samples: "
                                   "at most 100000 per run"));
  // The 80-byte request: both limits.
  const auto both = launch_errors({{"sample_interval_s", 1e-6}, {"minor_step_s", 0.001}});
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0].path, "/minor_step_s");
  EXPECT_EQ(both[1].path, "/sample_interval_s");
}

TEST(WorkBudget, StepsAndSamplesOfAFreeFlightAreBounded) {
  const json sphere = nesc_scenario("nesc-06");
  // 20 s / 1e-4 s = 200,000 steps and 100,000 samples: at the limits.
  json ok = sphere;
  ok["duration_s"] = 20;
  ok["step_s"] = 1e-4;
  ok["sample_interval_s"] = 2e-4;
  EXPECT_TRUE(free_flight_errors(ok).empty());
  json fine = sphere;  // 30 s: 300,000 steps
  fine["step_s"] = 1e-4;
  EXPECT_THAT(only_error(free_flight_errors(fine), "/step_s").message,
              HasSubstr("duration_s / step_s = 300000 steps: at most 200000 per run"));
  json dense = sphere;  // 86,400 s sampled every 0.5 s: 172,800 samples (and as many steps)
  dense["duration_s"] = 86400;
  dense["step_s"] = 0.5;
  dense["sample_interval_s"] = 0.5;
  EXPECT_THAT(only_error(free_flight_errors(dense), "/sample_interval_s").message,
              HasSubstr("= 172800 samples: at most 100000"));
}

// -- pacing -------------------------------------------------------------------------------------

TEST(Pacing, TheRealtimeFactorIsZeroOrWithinItsRange) {
  auto read = [](const json& body, double* rf = nullptr) {
    std::vector<FieldError> errors;
    JsonReader r(body, "", errors);
    const double v = read_realtime_factor(r);
    if (rf) *rf = v;
    return errors;
  };
  double rf = -1;
  EXPECT_TRUE(read(json::object(), &rf).empty());
  EXPECT_EQ(rf, 0);
  for (const double ok : {0.0, 0.01, 1.0, 1000.0}) {
    EXPECT_TRUE(read({{"realtime_factor", ok}}, &rf).empty()) << ok;
    EXPECT_EQ(rf, ok);
  }
  for (const double bad : {1e-300, 1e-6, 0.0099, 1000.5, 1e4, -1.0}) {
    const auto errors = read({{"realtime_factor", bad}});
    ASSERT_EQ(errors.size(), 1u) << bad;
    EXPECT_EQ(errors[0].path, "/realtime_factor");
    EXPECT_THAT(
        errors[0].message,
        HasSubstr(short_value(bad) + ": must be 0 (as fast as it can) or between 0.01 and 1000"));
  }
  EXPECT_EQ(read({{"realtime_factor", "fast"}})[0].path, "/realtime_factor");
}

// -- a partial launch block ---------------------------------------------------------------------

TEST(PartialLaunchBlock, AnyFieldMayBeOmitted) {
  const LoadedScenario sc = scenario_from_json({{"launch", {{"pad_lat_deg", 28.5}}}}, "t");
  EXPECT_EQ(sc.canonical, builtin_scenario("nominal"));
  ASSERT_TRUE(sc.scenario.launch_azimuth_rad);
  EXPECT_EQ(*sc.scenario.launch_azimuth_rad, 37.8 * kDegToRad);
  const json defaults = builtin_scenario("nominal")["launch"];
  for (const auto& [key, value] : defaults.items()) {
    EXPECT_TRUE(launch_errors({{"launch", {{key, value}}}}).empty()) << key << " alone";
    json others = defaults;
    others.erase(key);
    EXPECT_TRUE(launch_errors({{"launch", others}}).empty()) << "all but " << key;
  }
  // A bad launch field is the only error: no false "missing" one beside it.
  only_error(launch_errors({{"launch", {{"pad_lat_deg", 95}}}}), "/launch/pad_lat_deg");
}

// -- the powered-flight cache -------------------------------------------------------------------

TEST(PoweredFlightCache, FliesAKeyOnceAndKeepsTheMostRecentlyUsed) {
  PoweredFlightCache cache(2);
  int flown = 0;
  auto fly = [&](double end) {
    return [&flown, end] {
      ++flown;
      return end;
    };
  };
  EXPECT_EQ(cache.end_s("a", fly(1)), 1);
  EXPECT_EQ(cache.end_s("a", fly(99)), 1);  // kept: not flown again
  EXPECT_EQ(cache.end_s("b", fly(2)), 2);
  EXPECT_EQ(cache.end_s("a", fly(99)), 1);  // a is now the most recent
  EXPECT_EQ(cache.end_s("c", fly(3)), 3);   // drops b, the least recently used
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(cache.end_s("a", fly(99)), 1);
  EXPECT_EQ(cache.end_s("b", fly(4)), 4);  // flown again
  EXPECT_EQ(flown, 4);
  EXPECT_EQ(cache.flights(), 4u);
}

TEST(PoweredFlightCache, ThreadsShareIt) {
  PoweredFlightCache cache(8);
  std::vector<std::thread> threads;
  std::vector<double> got(16);
  for (std::size_t i = 0; i < got.size(); ++i)
    threads.emplace_back([&, i] {
      const std::string key(1, static_cast<char>('a' + i % 4));
      got[i] = cache.end_s(key, [i] { return double(i % 4); });
    });
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], double(i % 4));
  EXPECT_EQ(cache.size(), 4u);
  EXPECT_GE(cache.flights(), 4u);
  EXPECT_LE(cache.flights(), got.size());
}

// A launch no other test validates (its pad a few feet up), with the downrange abort.
json fresh_abort(double abort_time_s, double pad_height_ft = 1.25) {
  json doc = builtin_scenario("abort-downrange");
  doc["launch"]["pad_height_ft"] = pad_height_ft;
  doc["abort"]["time_s"] = abort_time_s;
  return doc;
}

TEST(PoweredFlightCache, AbortsOfOneLaunchFlyItOnceWithTheSameVerdict) {
  const std::size_t before = powered_flight_cache().flights();
  const auto first = launch_errors(fresh_abort(900));  // beyond the powered flight
  EXPECT_EQ(powered_flight_cache().flights(), before + 1);
  const auto again = launch_errors(fresh_abort(900));
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(first[0].path, "/abort/time_s");
  EXPECT_EQ(again[0].message, first[0].message);
  // The end it names is the flight's own.
  LoadedScenario ok = scenario_from_json(fresh_abort(245), "t");
  LaunchScenario flight = ok.scenario;
  flight.abort.enabled = false;
  flight.post_insertion_coast_s = 0;
  const SimulationResult r = simulate(ok.vehicle, flight);
  ASSERT_TRUE(r.insertion);
  std::ostringstream end;
  end << r.insertion->t_s;
  EXPECT_THAT(first[0].message, HasSubstr("(0, " + end.str() + ") s"));
  // Other abort blocks of the launch (a sweep's request names any abort time) fly nothing more;
  // another launch does.
  json other_abort = fresh_abort(120);
  other_abort["abort"]["mode"] = "launch_site";
  other_abort["name"] = "another label";
  EXPECT_TRUE(launch_errors(other_abort).empty());
  EXPECT_EQ(powered_flight_cache().flights(), before + 1);
  json other_launch = fresh_abort(245);
  other_launch["launch"]["pad_height_ft"] = 2.5;
  EXPECT_TRUE(launch_errors(other_launch).empty());
  EXPECT_EQ(powered_flight_cache().flights(), before + 2);
}

TEST(PoweredFlightCache, ASweepRequestValidatedTwiceFliesOnce) {
  const json body = {{"scenario", fresh_abort(300, 3.75)}, {"from_s", 200}, {"to_s", 300}};
  auto validate = [&] {
    std::vector<FieldError> errors;
    JsonReader r(body, "", errors);
    const json scenario = read_scenario(r);
    return scenario_from_json(scenario, "scenario").hash;
  };
  const std::size_t before = powered_flight_cache().flights();
  const std::string a = validate();
  const std::size_t once = powered_flight_cache().flights();
  EXPECT_EQ(once, before + 1);
  EXPECT_EQ(validate(), a);
  EXPECT_EQ(powered_flight_cache().flights(), once);
}

}  // namespace
}  // namespace lass::api
