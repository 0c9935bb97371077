// NASA NESC 6-DOF check cases (NASA/TM-2015-218675; data and DAVE-ML models from
// nasa/simupy-flight, NESC_data/, copied into tests/data/nesc/ with PROVENANCE.md): LASS's free
// flight against the six tools. Acceptance (issue 4): at every 0.1 s sample of the 30 s, each
// quantity lies within the tools' spread (min..max) or within 0.5 ft (altitude), 0.05 ft/s (each
// NED velocity), 0.05 deg (each Euler angle), 0.01 deg/s (each body rate) of their median,
// whichever is wider.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "api/errors.h"
#include "api/free_flight_json.h"
#include "core/constants.h"
#include "core/free_flight.h"

namespace lass::api {
namespace {

namespace fs = std::filesystem;
using Columns = std::map<std::string, std::vector<double>>;
using nlohmann::json;

const fs::path kData = fs::path(LASS_NESC_DATA_DIR);

// One tool's CSV: the first column of each name (sim_05 repeats feVelocity_ft_s_Z).
Columns read_csv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
  Columns c;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string v;
    std::map<std::string, bool> seen;
    for (std::size_t i = 0; i < names.size() && std::getline(ls, v, ','); ++i)
      if (!seen[names[i]]) {
        seen[names[i]] = true;
        c[names[i]].push_back(std::stod(v));
      }
  }
  return c;
}

std::vector<Columns> read_tools(const std::string& folder) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kData / folder))
    if (e.path().extension() == ".csv") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<Columns> tools;
  for (const auto& f : files) tools.push_back(read_csv(f));
  return tools;
}

struct Quantity {
  const char* reference;  // column name in the tools' CSVs
  double FreeFlightSample::*lass;
  double tolerance;
  bool angle;        // compared modulo 360 deg
  bool translation;  // position or velocity (not attitude or rates)
};

const std::vector<Quantity> kQuantities = {
    {"altitudeMsl_ft", &FreeFlightSample::altitude_msl_ft, 0.5, false, true},
    {"feVelocity_ft_s_X", &FreeFlightSample::v_north_fps, 0.05, false, true},
    {"feVelocity_ft_s_Y", &FreeFlightSample::v_east_fps, 0.05, false, true},
    {"feVelocity_ft_s_Z", &FreeFlightSample::v_down_fps, 0.05, false, true},
    {"eulerAngle_deg_Yaw", &FreeFlightSample::yaw_deg, 0.05, true, false},
    {"eulerAngle_deg_Pitch", &FreeFlightSample::pitch_deg, 0.05, true, false},
    {"eulerAngle_deg_Roll", &FreeFlightSample::roll_deg, 0.05, true, false},
    {"bodyAngularRateWrtEi_deg_s_Roll", &FreeFlightSample::p_deg_s, 0.01, false, false},
    {"bodyAngularRateWrtEi_deg_s_Pitch", &FreeFlightSample::q_deg_s, 0.01, false, false},
    {"bodyAngularRateWrtEi_deg_s_Yaw", &FreeFlightSample::r_deg_s, 0.01, false, false},
};

// The paths of a document's errors (none: accepted).
std::set<std::string> error_paths(const json& doc) {
  std::set<std::string> paths;
  try {
    free_flight_from_json(doc, "t");
  } catch (const ValidationError& e) {
    for (const auto& f : e.errors()) paths.insert(f.path);
  }
  return paths;
}

FreeFlightResult run(const std::string& name) {
  const LoadedFreeFlight sc = free_flight_from_json(nesc_scenario(name), name);
  return simulate_free_flight(sc.scenario);
}

// Compares every reference time (only positions and velocities when `translation_only`); returns
// the number of samples compared.
int expect_agreement(const std::string& name, const std::string& folder,
                     bool translation_only = false) {
  const FreeFlightResult r = run(name);
  EXPECT_EQ(r.status, "completed");
  const std::vector<Columns> tools = read_tools(folder);
  EXPECT_GE(tools.size(), 5u);
  std::map<long, const FreeFlightSample*> by_time;  // centiseconds
  for (const auto& s : r.samples) by_time[std::lround(s.t_s * 100)] = &s;
  const std::vector<double>& times = tools.front().at("time");
  EXPECT_NEAR(times.back(), 30.0, 1e-6);
  int compared = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const auto it = by_time.find(std::lround(times[k] * 100));
    EXPECT_NE(it, by_time.end()) << "no LASS sample at " << times[k];
    if (it == by_time.end()) continue;
    for (const Quantity& q : kQuantities) {
      if (translation_only && !q.translation) continue;
      const double x = it->second->*q.lass;
      std::vector<double> v;
      for (const Columns& c : tools) {
        const auto col = c.find(q.reference);
        if (col == c.end()) continue;
        EXPECT_EQ(col->second.size(), times.size());
        if (col->second.size() != times.size()) continue;
        double y = col->second[k];
        if (q.angle) y = x + std::remainder(y - x, 360.0);  // same branch as LASS
        v.push_back(y);
      }
      if (v.size() < 3) continue;
      std::sort(v.begin(), v.end());
      const std::size_t n = v.size();
      const double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
      const bool inside = (x >= v.front() && x <= v.back()) || std::abs(x - median) <= q.tolerance;
      EXPECT_TRUE(inside) << name << " t = " << times[k] << " " << q.reference << ": LASS " << x
                          << ", tools " << v.front() << " .. " << v.back() << ", median " << median;
      ++compared;
    }
  }
  return compared;
}

TEST(NescCheckCases, Case01DraglessSphere) {
  EXPECT_GT(expect_agreement("nesc-01", "Atmos_01_DroppedSphere"), 301 * 9);
}
TEST(NescCheckCases, Case02TumblingBrickNoDamping) {
  EXPECT_GT(expect_agreement("nesc-02", "Atmos_02_TumblingBrickNoDamping"), 301 * 9);
}
// Case 3 as the tools flew it: the damping moments and no drag, so its translation is case 2's
// (no file of case 3's results is kept: tests/data/nesc/PROVENANCE.md). With CD 0.01 the brick
// ends ~510 ft high at 30 s and fails this. The rotation: damping only takes energy out (the
// gyroscopic terms exchange it between axes), so the rotational energy falls at every sample.
TEST(NescCheckCases, Case03TumblingBrickDampingFliesCase2sTranslation) {
  EXPECT_GT(expect_agreement("nesc-03", "Atmos_02_TumblingBrickNoDamping", true), 301 * 4 - 1);
  const FreeFlightResult r = run("nesc-03");
  const double ixx = 0.00189422, iyy = 0.006211019, izz = 0.007194665;  // brick_inertia.dml
  auto energy = [&](const FreeFlightSample& s) {
    const double p = s.p_deg_s * kDegToRad, q = s.q_deg_s * kDegToRad, r = s.r_deg_s * kDegToRad;
    return 0.5 * (ixx * p * p + iyy * q * q + izz * r * r);
  };
  ASSERT_GT(r.samples.size(), 300u);
  for (std::size_t k = 1; k < r.samples.size(); ++k)
    EXPECT_LT(energy(r.samples[k]), energy(r.samples[k - 1])) << "t = " << r.samples[k].t_s;
  // The tools end at rest to within 2e-5 deg/s (p, q of order 1e-23): the damping has taken the
  // tumble out.
  const FreeFlightSample& last = r.samples.back();
  EXPECT_LT(std::abs(last.p_deg_s) + std::abs(last.q_deg_s) + std::abs(last.r_deg_s), 1e-3);
  EXPECT_NEAR(r.samples.back().altitude_msl_ft, 15598.9, 0.5);  // the tools' altitude at 30 s
}
TEST(NescCheckCases, Case06DroppedSphereEllipsoidalEarth) {
  EXPECT_GT(expect_agreement("nesc-06", "Atmos_06_DroppedSphereEllipsoidalNoWind"), 301 * 9);
}
TEST(NescCheckCases, Case09EastwardCannonball) {
  EXPECT_GT(expect_agreement("nesc-09", "Atmos_09_EastwardCannonball"), 301 * 9);
}

TEST(NescCheckCases, InitialEnvironmentMatchesTheTools) {
  // Case 1 first row, sims 04-06: gravity 32.1065360 ft/s^2 (GM and J2 of the README, no
  // centrifugal term), US 1976 at 30,000 ft: 8.90687e-4 slug/ft^3, 629.67 psf, 411.8389 R,
  // 994.849 ft/s.
  const FreeFlightSample s0 = run("nesc-01").samples.front();
  EXPECT_NEAR(s0.gravity_fps2, 32.1065360, 1e-5);
  EXPECT_NEAR(s0.density_slug_ft3, 8.90687e-4, 1e-8);
  EXPECT_NEAR(s0.pressure_psf, 629.67, 0.01);
  EXPECT_NEAR(s0.temperature_R, 411.8389, 1e-3);
  EXPECT_NEAR(s0.speed_of_sound_fps, 994.849, 2e-3);
}

TEST(NescCheckCases, SeedSchemeAtPointTwoSecondsLosesTheTumblingAttitude) {
  // The seed's scheme (Euler step of the rates, trapezoid of the 2-3-1 Euler-angle rates) at its
  // 0.2 s minor cycle: first-order in the rates, so the free tumble of case 2 drifts by tens of
  // degrees in 30 s (docs/verification.md), while RK4 at the same step stays within 0.001 deg.
  json doc = nesc_scenario("nesc-02");
  doc["step_s"] = 0.2;
  doc["sample_interval_s"] = 0.2;
  auto last = [&](const char* integrator) {
    doc["integrator"] = integrator;
    return simulate_free_flight(free_flight_from_json(doc, "t").scenario).samples.back();
  };
  const FreeFlightSample seed = last("lass"), rk4 = last("rk4");
  const FreeFlightSample fine = run("nesc-02").samples.back();
  EXPECT_LT(std::abs(rk4.r_deg_s - fine.r_deg_s), 1e-3);
  EXPECT_GT(std::abs(seed.r_deg_s - fine.r_deg_s) + std::abs(seed.p_deg_s - fine.p_deg_s), 1.0);
  // Translation is unaffected by the attitude (no aerodynamics): the seed's predictor holds it.
  EXPECT_NEAR(seed.altitude_msl_ft, fine.altitude_msl_ft, 0.01);
}

TEST(NescCheckCases, OtherCasesRunAndBehave) {
  // Case 3: the damping derivatives slow the tumble; case 4 (round, fixed) has no Coriolis drift:
  // its longitude stays 0; case 10 heads north.
  const FreeFlightSample b2 = run("nesc-02").samples.back(), b3 = run("nesc-03").samples.back();
  EXPECT_LT(std::abs(b3.p_deg_s) + std::abs(b3.q_deg_s) + std::abs(b3.r_deg_s),
            std::abs(b2.p_deg_s) + std::abs(b2.q_deg_s) + std::abs(b2.r_deg_s));
  const FreeFlightResult c4 = run("nesc-04");
  EXPECT_EQ(c4.termination_reason, "duration");
  EXPECT_NEAR(c4.samples.back().lon_deg, 0.0, 1e-12);
  EXPECT_NEAR(c4.samples.back().v_east_fps, 0.0, 1e-9);
  EXPECT_GT(std::abs(run("nesc-05").samples.back().v_east_fps), 0.5);  // Coriolis
  const FreeFlightSample c10 = run("nesc-10").samples.back();
  EXPECT_GT(c10.lat_deg, 0.05);
  EXPECT_GT(c10.altitude_msl_ft, 9000.0);
}

// Cases 7 and 8 (case 6's sphere in a steady wind of 20 ft/s toward the east, and in a shear
// from -20 ft/s east at sea level to +70 at 30,000 ft): no tools' results are kept for them, so
// the wind is checked by its physics. q and Mach come from the air-relative velocity; the east
// velocity's drift from case 6 is what the drag of the wind makes it, sample by sample.
double east_wind_fps(const std::string& name, double h_ft) {
  if (name == "nesc-07") return 20.0;
  return std::clamp(-20.0 + 90.0 * h_ft / 30000.0, -20.0, 70.0);
}

TEST(NescCheckCases, Case07And08WindsFlyTheAirRelativeVelocity) {
  const FreeFlightResult calm = run("nesc-06");
  const FreeFlightBody sphere = free_flight_from_json(nesc_scenario("nesc-06"), "s").scenario.body;
  for (const std::string name : {"nesc-07", "nesc-08"}) {
    const FreeFlightResult r = run(name);
    ASSERT_EQ(r.status, "completed");
    ASSERT_EQ(r.samples.size(), calm.samples.size());
    double last_drift = 0;
    for (std::size_t k = 0; k < r.samples.size(); ++k) {
      const FreeFlightSample& s = r.samples[k];
      EXPECT_NEAR(s.lat_deg, 0.0, 1e-9);  // the NED and the local geocentric frame agree here
      const double ue = s.v_east_fps - east_wind_fps(name, s.altitude_msl_ft);
      const double v2 = s.v_north_fps * s.v_north_fps + ue * ue + s.v_down_fps * s.v_down_fps;
      EXPECT_NEAR(s.q_psf, 0.5 * s.density_slug_ft3 * v2, 1e-9 * s.q_psf) << name << " " << s.t_s;
      EXPECT_NEAR(s.mach, std::sqrt(v2) / s.speed_of_sound_fps, 1e-12) << name << " " << s.t_s;
      const double drift = s.v_east_fps - calm.samples[k].v_east_fps;
      if (k > 0) {
        EXPECT_GT(drift, last_drift) << name << " " << s.t_s;  // pushed east throughout
      }
      last_drift = drift;
    }
    // The drift's rate (central differences of the 0.1 s samples) is the difference of the two
    // flights' east drag accelerations, -(rho V S CD / 2m) u_east each.
    auto east_drag = [&](const FreeFlightSample& s, double wind) {
      const double v = std::sqrt(2 * s.q_psf / s.density_slug_ft3);
      return -s.density_slug_ft3 * v * sphere.area_ft2 * sphere.cd / (2 * sphere.mass_slug) *
             (s.v_east_fps - wind);
    };
    for (std::size_t k = 1; k + 1 < r.samples.size(); ++k) {
      const auto& a = r.samples;
      const auto& c = calm.samples;
      const double dt = a[k + 1].t_s - a[k - 1].t_s;
      const double rate = ((a[k + 1].v_east_fps - c[k + 1].v_east_fps) -
                           (a[k - 1].v_east_fps - c[k - 1].v_east_fps)) /
                          dt;
      const double model =
          east_drag(a[k], east_wind_fps(name, a[k].altitude_msl_ft)) - east_drag(c[k], 0.0);
      EXPECT_NEAR(rate, model, 5e-3 * std::abs(model) + 2e-5) << name << " " << a[k].t_s;
    }
    EXPECT_GT(last_drift, 1.0) << name;
    EXPECT_LT(last_drift, 20.0) << name;
  }
}

TEST(NescCheckCases, ACalmWindBlockFliesCase6BitForBit) {
  json doc = nesc_scenario("nesc-06");
  doc["wind"] = {{"altitude_ft", {0, 30000}}, {"speed_fps", {0, 0}}, {"from_deg", {270, 90}}};
  const FreeFlightResult a = run("nesc-06");
  const FreeFlightResult b = simulate_free_flight(free_flight_from_json(doc, "calm").scenario);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    EXPECT_EQ(a.samples[k].altitude_msl_ft, b.samples[k].altitude_msl_ft);
    EXPECT_EQ(a.samples[k].v_east_fps, b.samples[k].v_east_fps);
    EXPECT_EQ(a.samples[k].v_down_fps, b.samples[k].v_down_fps);
    EXPECT_EQ(a.samples[k].q_psf, b.samples[k].q_psf);
  }
  // The launch scenario's rules: a profile whose lengths differ is refused, naming the field.
  doc["wind"] = {{"altitude_ft", {0, 30000}}, {"speed_fps", {10}}, {"from_deg", {270, 90}}};
  EXPECT_EQ(error_paths(doc), std::set<std::string>{"/wind/speed_fps"});
  doc["wind"] = {{"altitude_ft", {0}}, {"speed_fps", {10}}, {"from_deg", {270}}, {"gust_fps", 3}};
  EXPECT_EQ(error_paths(doc), std::set<std::string>{"/wind/gust_fps"});
}

TEST(FreeFlightJson, CanonicalRoundTripsAndNamesEveryBadField) {
  const json doc = nesc_scenario("nesc-09");
  const LoadedFreeFlight a = free_flight_from_json(doc, "a");
  EXPECT_EQ(a.canonical, doc);
  EXPECT_EQ(free_flight_from_json(a.canonical, "b").hash, a.hash);
  const LoadedFreeFlight partial = free_flight_from_json(json{{"kind", "free_flight"}}, "p");
  EXPECT_EQ(partial.canonical["body"]["aero"]["cd"], 0.1);  // the case-6 sphere by default
  json bad = doc;
  bad["body"]["mass_slug"] = -1;
  bad["initial"]["v_ned_fps"] = json::array({1, 2});
  bad["earth"]["model"] = "flat";
  bad["integrator"] = "euler";
  bad["body"]["aero"]["cmalpha"] = 1;
  EXPECT_EQ(error_paths(bad),
            (std::set<std::string>{"/body/mass_slug", "/initial/v_ned_fps", "/earth/model",
                                   "/integrator", "/body/aero/cmalpha"}));
  json tensor = doc;
  tensor["body"]["inertia_slug_ft2"]["izz"] = 10.0;  // 10 > 3.6 + 3.6
  EXPECT_THROW(free_flight_from_json(tensor, "t"), ValidationError);
}

}  // namespace
}  // namespace lass::api
