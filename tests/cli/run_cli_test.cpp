// The nominal-launch contract of `lass scenario` and `lass run`, checked from outside the binary:
// the insertion accuracy and timeline the seed's profile must meet (nominal-launch issue).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/run_command.h"

namespace {

using lass::testing_cli::CommandResult;
using lass::testing_cli::run_lass;
using nlohmann::json;
using ::testing::HasSubstr;

constexpr double kFtPerNmi = 1852.0 / 0.3048;

// Runs a scenario given as JSON text on standard input; caches by text (runs take ~30 ms).
const CommandResult& run_scenario(const std::string& text) {
  static std::map<std::string, CommandResult> cache;
  auto it = cache.find(text);
  if (it == cache.end()) it = cache.emplace(text, run_lass("run -", text)).first;
  return it->second;
}

json result_of(const std::string& text) {
  const CommandResult& r = run_scenario(text);
  EXPECT_EQ(r.status, 0) << r.err;
  return json::parse(r.out);
}

double event_time(const json& result, const std::string& kind) {
  for (const auto& e : result["events"])
    if (e["kind"] == kind) return e["t_s"];
  ADD_FAILURE() << "no event " << kind;
  return NAN;
}

TEST(ScenarioCli, NominalIsCompleteWithTheContractFields) {
  const auto r = run_lass("scenario nominal");
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = json::parse(r.out);
  EXPECT_EQ(s["autopilot"], "ideal");
  EXPECT_EQ(s["integrator"], "lass");
  EXPECT_DOUBLE_EQ(s["minor_step_s"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(s["launch"]["pad_lat_deg"].get<double>(), 28.5);
  EXPECT_DOUBLE_EQ(s["launch"]["pad_lon_deg"].get<double>(), -80.6);
  EXPECT_DOUBLE_EQ(s["launch"]["beta_deg"].get<double>(), -17.0);
  EXPECT_DOUBLE_EQ(s["orbit"]["inclination_deg"].get<double>(), 55.0);
  EXPECT_DOUBLE_EQ(s["orbit"]["perigee_alt_nmi"].get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(s["orbit"]["apogee_alt_nmi"].get<double>(), 100.0);
  EXPECT_DOUBLE_EQ(s["orbit"]["theta_pa_deg"].get<double>(), 0.0);
  EXPECT_EQ(s["guidance"]["pitch_profile"]["time_s"].size(), 13u);  // Table V + t = 0
  EXPECT_DOUBLE_EQ(s["guidance"]["pitch_profile_cutoff_s"].get<double>(), 212.0);
  // The printed scenario runs as it is, and an empty one means the same scenario.
  EXPECT_EQ(result_of(r.out)["scenario_hash"], result_of("{}")["scenario_hash"]);
  EXPECT_EQ(run_lass("scenario no-such").status, 2);
}

TEST(ScenarioCli, ListNamesEveryBuiltInAndEachPrints) {
  const auto r = run_lass("scenario --list");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::vector<std::string> names;
  for (std::string n; std::getline(lines, n);) names.push_back(n);
  ASSERT_GE(names.size(), 16u);
  EXPECT_EQ(names.front(), "nominal");
  for (const auto& n : {"nominal-dispersed", "abort-auto", "nesc-08"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  for (const auto& n : names) EXPECT_EQ(run_lass("scenario " + n).status, 0) << n;
  EXPECT_EQ(run_lass("scenario").status, 2);  // neither a name nor --list
  EXPECT_NE(run_lass("scenario --list nominal").status, 0);
}

class NominalLaunch : public ::testing::TestWithParam<std::string> {};

TEST_P(NominalLaunch, ReachesTheTargetOrbitOnTheSeedsTimeline) {
  const json r = result_of(GetParam());
  ASSERT_EQ(r["status"], "completed");
  EXPECT_EQ(r["termination_reason"], "coast_complete");
  const json& ins = r["insertion"];
  const json& tg = r["target"];
  ASSERT_TRUE(ins.is_object());
  const double mean_radius = r["constants"]["earth_mean_radius_ft"];
  // Insertion accuracy, computed here from the insertion state vector (ECI, Z north).
  const double mu = r["constants"]["mu_ft3_s2"];
  const double rx = ins["r_eci_ft"][0], ry = ins["r_eci_ft"][1], rz = ins["r_eci_ft"][2];
  const double vx = ins["v_eci_fps"][0], vy = ins["v_eci_fps"][1], vz = ins["v_eci_fps"][2];
  const double rad = std::sqrt(rx * rx + ry * ry + rz * rz);
  const double vel = std::sqrt(vx * vx + vy * vy + vz * vz);
  const double hx = ry * vz - rz * vy, hy = rz * vx - rx * vz, hz = rx * vy - ry * vx;
  const double h = std::sqrt(hx * hx + hy * hy + hz * hz);
  const double fpa_deg = std::asin((rx * vx + ry * vy + rz * vz) / (rad * vel)) * 180 / M_PI;
  const double inc_deg = std::acos(hz / h) * 180 / M_PI;
  const double a = 1 / (2 / rad - vel * vel / mu);
  const double e = std::sqrt(std::max(0.0, 1 - h * h / (mu * a)));
  const double perigee = a * (1 - e) - mean_radius, apogee = a * (1 + e) - mean_radius;
  EXPECT_NEAR(rad, tg["r_d_ft"].get<double>(), 1000.0);
  EXPECT_NEAR(fpa_deg, tg["flight_path_deg"].get<double>(), 0.05);
  EXPECT_NEAR(inc_deg, 55.0, 0.05);
  EXPECT_NEAR(perigee, tg["perigee_alt_ft"].get<double>(), 1000.0);
  EXPECT_NEAR(apogee, tg["apogee_alt_ft"].get<double>(), 2 * kFtPerNmi);
  EXPECT_NEAR(ins["perigee_alt_ft"].get<double>(), perigee, 1.0);  // the document agrees
  // Cut-off inside the minor cycle: |V| within 3 ft/s of the target.
  EXPECT_LT(std::abs(vel - tg["inertial_velocity_fps"].get<double>()), 3.0);

  // Timeline.
  const double limit = event_time(r, "thrust_limit_start");
  const double sep = event_time(r, "separation");
  const double t_ins = event_time(r, "insertion");
  EXPECT_LT(limit, 212.0);
  EXPECT_GE(sep, 205.0);
  EXPECT_LE(sep, 225.0);
  EXPECT_GE(t_ins, 400.0);
  EXPECT_LE(t_ins, 560.0);
  double last = -1;
  for (const auto& ev : r["events"]) {  // in time order, liftoff first and end last
    EXPECT_GE(ev["t_s"].get<double>(), last);
    last = ev["t_s"];
  }
  EXPECT_EQ(r["events"].front()["kind"], "liftoff");
  EXPECT_EQ(r["events"].back()["kind"], "end");
  for (const char* kind : {"pitch_profile_cutoff", "booster_cutoff", "orbiter_ignition"})
    EXPECT_FALSE(std::isnan(event_time(r, kind)));

  // Propellant margin: at least 1 % of the orbiter's propellant (860,000 lb) left.
  EXPECT_GT(ins["propellant_remaining_lb"].get<double>(), 0.01 * 860000.0);
  const json& pk = r["peaks"];
  EXPECT_LE(pk["max_accel_mated_g"].get<double>(), 2.5 + 0.05);
  EXPECT_LE(pk["max_accel_orbiter_g"].get<double>(), 3.0 + 0.05);
  EXPECT_GT(pk["max_accel_orbiter_g"].get<double>(), 2.9);  // the limit is reached and held
  EXPECT_GE(pk["max_q_psf"].get<double>(), 450.0);
  EXPECT_LE(pk["max_q_psf"].get<double>(), 850.0);
  EXPECT_LT(pk["max_attitude_error_after_eguidance_deg"].get<double>(), 5.0);

  // Samples every 2 s with t_s first.
  const json& samples = r["samples"];
  ASSERT_GT(samples.size(), 200u);
  EXPECT_DOUBLE_EQ(samples[1]["t_s"].get<double>() - samples[0]["t_s"].get<double>(), 2.0);
}

// Readable names in ctest (the parameters are JSON texts).
std::string nominal_case_name(const ::testing::TestParamInfo<std::string>& info) {
  const char* const names[] = {"IdealAutopilot", "ConventionalAutopilot", "Rk4"};
  return names[info.index];
}

INSTANTIATE_TEST_SUITE_P(Autopilots, NominalLaunch,
                         ::testing::Values(std::string("{}"),
                                           std::string(R"({"autopilot": "conventional"})"),
                                           std::string(R"({"integrator": "rk4"})")),
                         nominal_case_name);

TEST(RunCli, TwoRunsAreByteIdentical) {
  const auto a = run_lass("run -", "{}");
  const auto b = run_lass("run -", "{}");
  ASSERT_EQ(a.status, 0);
  EXPECT_EQ(a.out, b.out);
  const json r = json::parse(a.out);
  EXPECT_EQ(r["scenario_hash"].get<std::string>().size(), 16u);
  EXPECT_FALSE(r["code_version"].get<std::string>().empty());
}

TEST(RunCli, WritesTheTimeHistoryAsCsv) {
  const std::string csv = ::testing::TempDir() + "/nominal_" + std::to_string(::getpid()) + ".csv";
  const auto r = run_lass("run - --csv " + csv, "{}");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(csv);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_THAT(header, HasSubstr("altitude_ft"));
  EXPECT_THAT(header, HasSubstr("q_psf"));
  EXPECT_EQ(std::count(header.begin(), header.end(), ','),
            std::count(first.begin(), first.end(), ','));
  const json doc = json::parse(r.out);
  std::size_t rows = 1;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, doc["samples"].size());
}

struct BadScenario {
  std::string body, path, rule;
};
// What gtest (and ctest's test names) print for a case: its field path, not the object's bytes.
void PrintTo(const BadScenario& b, std::ostream* os) {
  *os << b.path;
}

class RunCliRejects : public ::testing::TestWithParam<BadScenario> {};

TEST_P(RunCliRejects, NamesTheFieldTheValueAndTheRule) {
  const auto r = run_lass("run -", GetParam().body);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_THAT(r.err, HasSubstr(GetParam().path));
  EXPECT_THAT(r.err, HasSubstr(GetParam().rule));
}

// Readable names in ctest: the case's index and its field path, e.g. 3__minor_step_s.
std::string bad_case_name(const ::testing::TestParamInfo<BadScenario>& info) {
  std::string name = std::to_string(info.index);
  for (const char c : info.param.path)
    name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, RunCliRejects,
    ::testing::Values(
        BadScenario{R"({"orbit": {"inclination_deg": 20}})", "/orbit/inclination_deg",
                    "unreachable"},
        BadScenario{R"({"orbit": {"perigee_alt_nmi": 120}})", "/orbit/apogee_alt_nmi",
                    "below perigee"},
        BadScenario{R"({"orbit": {"apogee_alt_nmi": 40}})", "/orbit/apogee_alt_nmi",
                    "40.0: must be between 50 and 2000"},
        BadScenario{R"({"minor_step_s": 0.001})", "/minor_step_s",
                    "1500000 minor cycles: at most 200000 per run"},
        BadScenario{
            R"({"guidance": {"pitch_profile": {"time_s": [0, 20, 10], "pitch_deg": [0, -5, -10]}}})",
            "/guidance/pitch_profile/time_s/2", "strictly increasing"},
        BadScenario{R"({"minor_step_s": -0.2})", "/minor_step_s", "must be in (0, 1]"},
        BadScenario{R"({"sample_interval_s": "two"})", "/sample_interval_s", "finite number"},
        BadScenario{R"({"autopilot": "magic"})", "/autopilot", "one of ideal, conventional"},
        BadScenario{R"({"launch": {"pad_lat_deg": 95}})", "/launch/pad_lat_deg",
                    "between -90 and 90"},
        BadScenario{R"({"orbit": {"perigee": 50}})", "/orbit/perigee", "unknown field"},
        BadScenario{R"({"minor_step_s": 0.3})", "/minor_step_s", "whole number of minor cycles"},
        BadScenario{"{\"orbit\": ", "<stdin>", "malformed JSON"}),
    bad_case_name);

}  // namespace

namespace {

TEST(RunCli, DeeplyNestedInputIsAnErrorNotACrash) {
  const std::string deep =
      "{\"bogus\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
  const auto r = lass::testing_cli::run_lass("run -", deep);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("<stdin>"));
  EXPECT_THAT(r.err, ::testing::HasSubstr("nested more than 64 levels deep"));
}

}  // namespace
