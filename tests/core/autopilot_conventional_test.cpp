// AUTOP2 + Z2, the conventional autopilot (5.8): gain table XX, error limits, gimbal stops, the
// thrust-through-CG bias, roll by differential pitch, and a closed pitch loop.
#include "core/autopilot_conventional.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "api/vehicle_json.h"
#include "core/constants.h"
#include "core/propulsion.h"

namespace lass {
namespace {

constexpr double kDeg = kDegToRad;

// Two engines side by side at y = +-7 ft on the thrust axis, CG on the axis 80 ft ahead, so the
// thrust-through-CG bias is zero.
Configuration pair(double thrust_vac = 500000) {
  Configuration c;
  c.name = "pair";
  c.engines.positions_ft = {Eigen::Vector3d(0, 7, 0), Eigen::Vector3d(0, -7, 0)};
  c.engines.thrust_vac_lbf = thrust_vac;
  c.engines.gimbal_limit_rad = 10 * kDeg;
  return c;
}

struct Rig {
  Configuration cfg = pair();
  AutopilotInput in;
  Rig() {
    in.mass.cg_ft = Eigen::Vector3d(80, 0, 0);
    in.mass.iyy = 4e7;
    in.engine_thrust_lbf = 500000.0;  // both engines
    in.engines_on = true;
  }
};

// The input gives each engine's thrust once, as ATENG * EPT and the factors P_E(i): the T_i
// are their products in engine order (all ATENG * EPT without factors; a factor a short span
// lacks counts as 0).
TEST(ConventionalAutopilot, EngineThrustsAreTheThrustTimesEachFactor) {
  const Rig rig;
  AutopilotInput in = rig.in;
  const EngineThrusts all = engine_thrusts(rig.cfg.engines, in);
  ASSERT_EQ(all.span().size(), 2u);
  EXPECT_EQ(all.lbf[0], 500000.0);
  EXPECT_EQ(all.lbf[1], 500000.0);
  const std::vector<double> factors = {0.0, 0.5};
  in.engine_factor = factors;
  const EngineThrusts one_out = engine_thrusts(rig.cfg.engines, in);
  EXPECT_EQ(one_out.lbf[0], 0.0);
  EXPECT_EQ(one_out.lbf[1], 250000.0);
  in.engine_factor = std::span<const double>(factors).first(1);
  EXPECT_EQ(engine_thrusts(rig.cfg.engines, in).lbf[1], 0.0);
}

TEST(ConventionalGains, TableXXAtItsRowsAndBetween) {
  const ConventionalGainTable g;
  const ConventionalGainRow r0 = g.at(0);
  EXPECT_DOUBLE_EQ(r0.pitch_attitude, 1.39);
  EXPECT_DOUBLE_EQ(r0.pitch_rate, 1.30);
  EXPECT_DOUBLE_EQ(r0.yaw_attitude, 1.35);
  EXPECT_DOUBLE_EQ(r0.yaw_rate, 1.26);
  EXPECT_DOUBLE_EQ(r0.roll_attitude, 1.67);
  EXPECT_DOUBLE_EQ(r0.roll_rate, 1.55);
  EXPECT_DOUBLE_EQ(g.at(74).pitch_attitude, .319);
  EXPECT_DOUBLE_EQ(g.at(300).yaw_rate, 1.18);
  EXPECT_DOUBLE_EQ(g.at(430).roll_attitude, 1.23);
  EXPECT_DOUBLE_EQ(g.at(520).roll_rate, .729);  // last row, time read as 520 s
  // Halfway between 74 and 200 s; between 215 and 216 s (separation jump).
  EXPECT_NEAR(g.at(137).pitch_attitude, (.319 + .922) / 2, 1e-12);
  EXPECT_NEAR(g.at(137).yaw_rate, (1.02 + .874) / 2, 1e-12);
  EXPECT_NEAR(g.at(215.25).roll_rate, 1.12 + 0.25 * (1.46 - 1.12), 1e-12);
  EXPECT_DOUBLE_EQ(g.at(217).pitch_rate, 1.05);
  // Held outside the table.
  EXPECT_DOUBLE_EQ(g.at(-3).pitch_attitude, 1.39);
  EXPECT_DOUBLE_EQ(g.at(900).yaw_attitude, .933);
}

TEST(ConventionalGains, CustomTableAndValidation) {
  const ConventionalGainTable g({{0, 1, 2, 3, 4, 5, 6}, {10, 2, 4, 6, 8, 10, 12}});
  const ConventionalGainRow r = g.at(2.5);
  EXPECT_DOUBLE_EQ(r.pitch_attitude, 1.25);
  EXPECT_DOUBLE_EQ(r.roll_rate, 7.5);
  EXPECT_THROW(ConventionalGainTable({{0, 1, 1, 1, 1, 1, 1}, {0, 1, 1, 1, 1, 1, 1}}),
               std::invalid_argument);
}

TEST(ConventionalAutopilot, PitchErrorLimitedToTwoDegrees) {
  // Nose 5 deg above the command at T = 0: theta_E = actual - desired = 5 deg, limited to 2.
  // delta_P = a0 + PAO theta_E with the first trim step delta_TRIM = 0.2 * 2 deg (theta_EL =
  // theta_E on the first pass), a0 = 0.2 delta_TRIM = 0.08 deg; PAO(0) = 1.39.
  Rig rig;
  rig.in.attitude.theta_rad = 5 * kDeg;
  ConventionalAutopilot ap;
  const AutopilotOutput out = ap.step(rig.cfg, rig.in);
  EXPECT_TRUE(out.error_limited[1]);
  EXPECT_FALSE(out.error_limited[0] || out.error_limited[2]);
  EXPECT_NEAR(out.attitude_error_rad.y(), -5 * kDeg, 1e-12);  // reported unlimited
  const double expected = 0.08 * kDeg + 1.39 * 2 * kDeg;
  EXPECT_NEAR(out.pitch_gimbal_rad[0], expected, 1e-12);
  EXPECT_NEAR(out.pitch_gimbal_rad[1], expected, 1e-12);
  EXPECT_NEAR(out.yaw_gimbal_rad[0], 0, 1e-12);
  // Restoring: a positive pitch gimbal pitches the nose down.
  EngineCommand c;
  c.pitch_gimbal_rad = out.pitch_gimbals();
  c.yaw_gimbal_rad = out.yaw_gimbals();
  EXPECT_LT(total_thrust(rig.cfg.engines, 0, rig.in.mass.cg_ft, c).moment_body_ftlbf.y(), 0);
  // 1.5 deg is inside the limit: PAO * 1.5 deg plus its own first trim step.
  ConventionalAutopilot ap2;
  rig.in.attitude.theta_rad = 1.5 * kDeg;
  const AutopilotOutput o2 = ap2.step(rig.cfg, rig.in);
  EXPECT_FALSE(o2.error_limited[1]);
  EXPECT_NEAR(o2.pitch_gimbal_rad[0], 0.04 * 1.5 * kDeg + 1.39 * 1.5 * kDeg, 1e-12);
}

TEST(ConventionalAutopilot, YawAndRollErrorsLimitedToTwoAndAHalfDegrees) {
  Rig rig;
  // Nose 5 deg right of the command: yaw theta_E limited to 2.5 deg, YAO(0) = 1.35.
  rig.in.attitude.psi_rad = 5 * kDeg;
  ConventionalAutopilot ap;
  AutopilotOutput out = ap.step(rig.cfg, rig.in);
  EXPECT_TRUE(out.error_limited[2]);
  EXPECT_NEAR(out.yaw_gimbal_rad[0], 1.35 * 2.5 * kDeg, 1e-12);
  EXPECT_NEAR(out.yaw_gimbal_rad[1], 1.35 * 2.5 * kDeg, 1e-12);
  EngineCommand c;
  c.pitch_gimbal_rad = out.pitch_gimbals();
  c.yaw_gimbal_rad = out.yaw_gimbals();
  EXPECT_LT(total_thrust(rig.cfg.engines, 0, rig.in.mass.cg_ft, c).moment_body_ftlbf.z(), 0);

  // Right wing 5 deg too far down: roll theta_E limited to 2.5 deg, RAO(0) = 1.67, added to the
  // pitch gimbal of engine 1 (y = +7) and subtracted from engine 2.
  rig.in.attitude = {};
  rig.in.attitude.phi_rad = 5 * kDeg;
  ConventionalAutopilot ap2;
  out = ap2.step(rig.cfg, rig.in);
  EXPECT_TRUE(out.error_limited[0]);
  EXPECT_NEAR(out.pitch_gimbal_rad[0], 1.67 * 2.5 * kDeg, 1e-12);
  EXPECT_NEAR(out.pitch_gimbal_rad[1], -1.67 * 2.5 * kDeg, 1e-12);
  c.pitch_gimbal_rad = out.pitch_gimbals();
  c.yaw_gimbal_rad = out.yaw_gimbals();
  EXPECT_LT(total_thrust(rig.cfg.engines, 0, rig.in.mass.cg_ft, c).moment_body_ftlbf.x(), 0);
}

TEST(ConventionalAutopilot, GimbalStopsAtTenDegrees) {
  Rig rig;
  rig.in.body_rates_rad_s = Eigen::Vector3d(0, 0.5, -0.5);  // large rate errors
  ConventionalAutopilot ap;
  AutopilotOutput out = ap.step(rig.cfg, rig.in);
  EXPECT_TRUE(out.pitch_gimbal_saturated);
  EXPECT_TRUE(out.yaw_gimbal_saturated);
  EXPECT_DOUBLE_EQ(out.pitch_gimbal_rad[0], 10 * kDeg);
  EXPECT_DOUBLE_EQ(out.yaw_gimbal_rad[1], -10 * kDeg);
  // A tighter hardware limit in the configuration wins.
  rig.cfg.engines.gimbal_limit_rad = 7 * kDeg;
  ConventionalAutopilot ap2;
  out = ap2.step(rig.cfg, rig.in);
  EXPECT_DOUBLE_EQ(out.pitch_gimbal_rad[1], 7 * kDeg);
  // Small rates: no stop.
  rig.in.body_rates_rad_s = Eigen::Vector3d(0, 0.01, 0);
  ConventionalAutopilot ap3;
  out = ap3.step(rig.cfg, rig.in);
  EXPECT_FALSE(out.pitch_gimbal_saturated);
  EXPECT_NEAR(out.pitch_gimbal_rad[0], 1.30 * 0.01, 1e-12);  // PA1(0) * rate error
}

TEST(ConventionalAutopilot, DesiredRateFromDifferencingTheGuidanceAttitude) {
  Rig rig;
  ConventionalAutopilot ap;
  rig.in.pass = 1;
  ap.step(rig.cfg, rig.in);  // first command, theta_G = 0
  EXPECT_EQ(ap.desired_body_rate_rad_s(), Eigen::Vector3d::Zero());
  for (int j = 2; j <= 5; ++j) {
    rig.in.pass = j;
    ap.step(rig.cfg, rig.in);
  }
  // Next major cycle: theta_G = 1 deg, the vehicle already there and pitching at 1 deg/s,
  // exactly the guidance rate: no attitude or rate error, so only the trim remains (zero).
  rig.in.pass = 1;
  rig.in.command.theta_rad = 1 * kDeg;
  rig.in.attitude.theta_rad = 1 * kDeg;
  rig.in.body_rates_rad_s = Eigen::Vector3d(0, 1 * kDeg, 0);
  const AutopilotOutput out = ap.step(rig.cfg, rig.in);
  EXPECT_NEAR(ap.desired_body_rate_rad_s().y(), 1 * kDeg, 1e-15);
  EXPECT_NEAR(out.pitch_gimbal_rad[0], 0, 1e-15);
}

TEST(ConventionalAutopilot, BiasPointsTheThrustThroughTheCg) {
  // Mated built-in vehicle, Z_CG = -5 ft: with no errors every engine is pitched by
  // atan(5 / X_CG) and the thrust moment vanishes.
  const Vehicle v = api::load_builtin_vehicle();
  const Configuration& c = v.mated;
  AutopilotInput in;
  in.mass = c.mass.at(120000);
  const double p = 1000;
  in.engine_thrust_lbf = engine_thrust_lbf(c.engines, p);  // 12 running engines
  in.engines_on = true;
  ConventionalAutopilot ap;
  const AutopilotOutput out = ap.step(c, in);
  ASSERT_EQ(out.engine_count, 12);
  const double bias = std::atan(5.0 / in.mass.cg_ft.x());
  for (double g : out.pitch_gimbals()) EXPECT_NEAR(g, bias, 1e-12);
  EngineCommand cmd;
  cmd.pitch_gimbal_rad = out.pitch_gimbals();
  cmd.yaw_gimbal_rad = out.yaw_gimbals();
  EXPECT_LT(total_thrust(c.engines, p, in.mass.cg_ft, cmd).moment_body_ftlbf.norm(), 1e-3);

  // Roll by differential pitch on all 12 engines, by the side of the X-Z plane: a roll error
  // gives +-delta_R about the bias and a restoring (negative) rolling moment.
  ConventionalAutopilot ap2;
  in.attitude.phi_rad = 1 * kDeg;
  const AutopilotOutput o2 = ap2.step(c, in);
  const double dr = 1.67 * 1 * kDeg;
  for (int i = 0; i < 12; ++i) {
    const double y = c.engines.positions_ft[static_cast<std::size_t>(i)].y();
    EXPECT_NEAR(o2.pitch_gimbal_rad[static_cast<std::size_t>(i)], bias + (y > 0 ? dr : -dr), 1e-12)
        << "engine " << i + 1;
  }
  cmd.pitch_gimbal_rad = o2.pitch_gimbals();
  cmd.yaw_gimbal_rad = o2.yaw_gimbals();
  EXPECT_LT(total_thrust(c.engines, p, in.mass.cg_ft, cmd).moment_body_ftlbf.x(), 0);
}

TEST(ConventionalAutopilot, EnginesOffCommandsNothing) {
  Rig rig;
  rig.in.engines_on = false;
  rig.in.attitude.theta_rad = 3 * kDeg;
  ConventionalAutopilot ap;
  const AutopilotOutput out = ap.step(rig.cfg, rig.in);
  EXPECT_FALSE(out.engines_on);
  EXPECT_EQ(out.rcs_torque_ftlbf, Eigen::Vector3d::Zero());
  EXPECT_EQ(out.pitch_gimbal_rad[0], 0);
  EXPECT_NEAR(out.attitude_error_rad.y(), -3 * kDeg, 1e-12);  // telemetry still filled in
  EXPECT_EQ(ap.trim_integral(), 0);
}

// A rigid body with C1 = 0 and C2 = T_total X_CG / I_YY = 2 /s^2 (1e6 lbf, 80 ft, 4e7 slug ft^2)
// flown by AUTOP2 with the 300 s gains (a1 = 1.13, a2 = 1.05). Table XX was computed for
// omega_n = 1.5 rad/s, zeta = 0.7 from a1 = (omega_n^2 - C1) / C2, a2 = 2 zeta omega_n / C2
// (5.8.2): here C2 a2 = 2.1 = 2 zeta omega_n and C2 a1 = 2.26 = omega_n^2. The plant also has a
// constant disturbance acceleration (an aerodynamic or CG-offset moment). Returns theta per pass.
std::vector<double> pitch_loop(double theta0_deg, double disturbance_deg_s2, double trim_gain,
                               double seconds, std::vector<double>* gimbal = nullptr) {
  Rig rig;
  ConventionalAutopilotParams p;
  p.trim_gain = trim_gain;
  ConventionalAutopilot ap(ConventionalGainTable(), p);
  double theta = theta0_deg * kDeg, q = 0;
  const double dt = 0.2;
  std::vector<double> out;
  for (int k = 0; k < static_cast<int>(seconds / dt + 0.5); ++k) {
    rig.in.pass = k % 5 + 1;
    rig.in.time_s = 300 + k * dt;
    rig.in.attitude.theta_rad = theta;
    rig.in.body_rates_rad_s = Eigen::Vector3d(0, q, 0);
    const AutopilotOutput o = ap.step(rig.cfg, rig.in);
    EngineCommand c;
    c.pitch_gimbal_rad = o.pitch_gimbals();
    c.yaw_gimbal_rad = o.yaw_gimbals();
    const double alpha =
        total_thrust(rig.cfg.engines, 0, rig.in.mass.cg_ft, c).moment_body_ftlbf.y() / 4e7 +
        disturbance_deg_s2 * kDeg;
    out.push_back(theta);
    if (gimbal) gimbal->push_back(o.pitch_gimbal_rad[0]);
    theta += q * dt + alpha * dt * dt / 2;
    q += alpha * dt;
  }
  return out;
}

TEST(ConventionalAutopilot, ClosedPitchLoopIsTheDesignedSecondOrderLoop) {
  // Without the trim integrator: zeta = 0.7 gives ~5 % overshoot of a 1 deg initial error
  // (continuous 4.6 %), settled inside 0.05 deg after 5 s.
  const std::vector<double> th = pitch_loop(1, 0, 0, 12);
  const double under = *std::min_element(th.begin(), th.end());
  EXPECT_LT(under, -0.02 * kDeg);
  EXPECT_GT(under, -0.10 * kDeg);
  for (std::size_t k = 25; k < th.size(); ++k) EXPECT_LT(std::abs(th[k]), 0.05 * kDeg);
  // With the seed's a0 = 0.2 delta_TRIM the integrator adds overshoot (it winds up on the
  // initial error) and a slow tail (pole near 0.2 / a1 rad/s), still converging.
  const std::vector<double> tr = pitch_loop(1, 0, 0.2, 30);
  EXPECT_GT(*std::min_element(tr.begin(), tr.end()), -0.3 * kDeg);
  EXPECT_LT(std::abs(tr[50]), 0.1 * kDeg);      // 10 s
  EXPECT_LT(std::abs(tr.back()), 0.01 * kDeg);  // 30 s
}

TEST(ConventionalAutopilot, TrimIntegratorRemovesTheSteadyErrorOfADisturbance) {
  // A constant 0.5 deg/s^2 disturbance. Without trim the steady error is the disturbance over
  // C2 a1: 0.5 / 2.26 = 0.22 deg. With trim it goes to zero and a0 becomes the trim deflection
  // 0.5 / C2 = 0.25 deg: "the engine gimbal deflection at the end of the present cycle" (5.8.1).
  const std::vector<double> no_trim = pitch_loop(0, 0.5, 0, 40);
  EXPECT_NEAR(no_trim.back(), 0.5 / 2.26 * kDeg, 0.01 * kDeg);
  std::vector<double> gimbal;
  const std::vector<double> trim = pitch_loop(0, 0.5, 0.2, 40, &gimbal);
  EXPECT_LT(std::abs(trim.back()), 0.002 * kDeg);
  EXPECT_NEAR(gimbal.back(), 0.25 * kDeg, 0.002 * kDeg);
}

}  // namespace
}  // namespace lass
