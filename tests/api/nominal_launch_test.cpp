// The nominal launch through the library: the sequencer's coast after insertion against analytic
// two-body propagation, and the step-halving convergence of the insertion state.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "api/scenario_json.h"
#include "api/telemetry.h"
#include "core/earth.h"
#include "core/sequencer.h"

namespace lass {
namespace {

SimulationResult nominal_with(const nlohmann::json& overrides) {
  const api::LoadedScenario sc = api::scenario_from_json(overrides, "test");
  return simulate(sc.vehicle, sc.scenario);
}

// Kepler propagation of an elliptic orbit by the f and g functions (Vallado, Algorithm 8 form).
void kepler(const Eigen::Vector3d& r0, const Eigen::Vector3d& v0, double mu, double dt,
            Eigen::Vector3d* r, Eigen::Vector3d* v) {
  const double r0n = r0.norm();
  const double a = 1.0 / (2.0 / r0n - v0.squaredNorm() / mu);
  const double n = std::sqrt(mu / (a * a * a));
  const double sigma0 = r0.dot(v0) / std::sqrt(mu);
  // Solve for the change in eccentric anomaly dE: n dt = dE - (1 - r0/a) sin dE + sigma0/sqrt(a) (1
  // - cos dE)
  double de = n * dt;
  for (int i = 0; i < 50; ++i) {
    const double f =
        de - (1 - r0n / a) * std::sin(de) + sigma0 / std::sqrt(a) * (1 - std::cos(de)) - n * dt;
    const double fp = 1 - (1 - r0n / a) * std::cos(de) + sigma0 / std::sqrt(a) * std::sin(de);
    de -= f / fp;
  }
  const double fg_f = 1 - a / r0n * (1 - std::cos(de));
  const double fg_g = dt - std::sqrt(a * a * a / mu) * (de - std::sin(de));
  *r = fg_f * r0 + fg_g * v0;
  const double rn = r->norm();
  const double fdot = -std::sqrt(mu * a) / (rn * r0n) * std::sin(de);
  const double gdot = 1 - a / rn * (1 - std::cos(de));
  *v = fdot * r0 + gdot * v0;
}

TEST(NominalLaunch, SequencersCoastFromInsertionMatchesTwoBodyPropagation) {
  // The sequencer's own post-insertion coast (engines off, the autopilot's RCS, AERO) for a
  // fifth of an orbit, against Kepler from the insertion state (taken at the end of the step
  // that held the cut-off, where the coast starts). Into a 100 nmi circular orbit, where the
  // air no longer counts (q < 0.001 psf; at 50 nmi the drag takes ~9 ft/s a minute).
  const double coast_s = 1300.0;
  const double mu = EarthModel::lass_default().mu_ft3_s2;
  struct Case {
    const char* integrator;
    double dv_fps, dgamma_rad;
  };
  // RK4 to the Kepler orbit; the seed's second-order integrator to a few ft/s.
  for (const Case& c : {Case{"rk4", 0.5, 1e-5}, Case{"lass", 10.0, 1e-3}}) {
    const SimulationResult res =
        nominal_with({{"integrator", c.integrator},
                      {"orbit", {{"perigee_alt_nmi", 100.0}, {"apogee_alt_nmi", 100.0}}},
                      {"sequence", {{"post_insertion_coast_s", coast_s}, {"max_time_s", 3000.0}}}});
    ASSERT_EQ(res.termination_reason, TerminationReason::kCoastComplete) << c.integrator;
    ASSERT_TRUE(res.insertion);
    Eigen::Vector3d r, v;
    kepler(res.insertion->r_eci_ft, res.insertion->v_eci_fps, mu, coast_s, &r, &v);
    const Sample& end = res.samples.back();
    ASSERT_DOUBLE_EQ(end.t_s, res.end_t_s);
    EXPECT_LT(end.q_psf, 1e-3);
    EXPECT_NEAR(end.inertial_velocity_fps, v.norm(), c.dv_fps) << c.integrator;
    EXPECT_NEAR(end.inertial_flight_path_rad, std::asin(r.dot(v) / (r.norm() * v.norm())),
                c.dgamma_rad)
        << c.integrator;
  }
}

TEST(NominalLaunch, InsertionConvergesUnderStepHalving) {
  std::vector<SimulationResult> runs;
  for (double step : {0.2, 0.1, 0.05, 0.025})
    runs.push_back(nominal_with({{"integrator", "rk4"}, {"minor_step_s", step}}));
  for (const auto& r : runs) ASSERT_TRUE(r.insertion);
  const InsertionSummary& ref = *runs.back().insertion;
  std::vector<double> dr;
  for (std::size_t i = 0; i + 1 < runs.size(); ++i) {
    const InsertionSummary& in = *runs[i].insertion;
    dr.push_back((in.r_eci_ft - ref.r_eci_ft).norm());
    // The orbit itself is step independent to a few feet (the guidance closes the loop) ...
    EXPECT_NEAR(in.orbit.perigee_alt_ft, ref.orbit.perigee_alt_ft, 10.0);
    EXPECT_NEAR(in.orbit.apogee_alt_ft, ref.orbit.apogee_alt_ft, 10.0);
    EXPECT_NEAR(in.orbit.inclination_rad, ref.orbit.inclination_rad, 2e-5);
  }
  // ... and the cut-off point along the orbit converges as the step is halved.
  EXPECT_GT(dr[0], dr[1]);
  EXPECT_GT(dr[1], dr[2]);
  EXPECT_LT(dr[2], 200.0);
}

// The telemetry's q-alpha and the peak are one quantity (core/monitors.h): sampled every minor
// cycle, the windy launch's largest powered sample is the peak itself, to the last bit, and
// falls at the peak's time.
TEST(NominalLaunch, TelemetryQAlphaPeaksAtThePeakQAlpha) {
  nlohmann::json doc = api::builtin_scenario("nominal-windy");
  doc["sample_interval_s"] = doc["minor_step_s"];
  const api::LoadedScenario sc = api::scenario_from_json(doc, "test");
  const SimulationResult r = simulate(sc.vehicle, sc.scenario);
  double (*q_alpha)(const Sample&) = nullptr;
  for (const auto& p : api::telemetry_dictionary())
    if (p.key == "q_alpha_psf_deg") q_alpha = p.value;
  ASSERT_NE(q_alpha, nullptr);
  double largest = 0, at_s = -1;
  for (const Sample& x : r.samples) {
    if (x.phase != Phase::kBoost && x.phase != Phase::kOrbiterBurn) continue;  // engines on
    if (q_alpha(x) > largest) largest = q_alpha(x), at_s = x.t_s;
  }
  EXPECT_GT(r.peaks.max_q_alpha_psf_deg, 500.0);  // the wind raises it (docs/montecarlo.md: 2,905)
  EXPECT_EQ(largest, r.peaks.max_q_alpha_psf_deg);
  EXPECT_EQ(at_s, r.peaks.max_q_alpha_t_s);
}

}  // namespace
}  // namespace lass
