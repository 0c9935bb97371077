// AUTOPI + ACC, the ideal autopilot (5.7): ACC branches and gain logic, M = I alpha, the
// pseudo-RCS, and the closed-loop response of a rigid body to attitude steps.
#include "core/autopilot_ideal.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "api/vehicle_json.h"
#include "core/autopilot_conventional.h"
#include "core/constants.h"
#include "core/propulsion.h"

namespace lass {
namespace {

constexpr double kDeg = kDegToRad;

// Engines-off configuration with the seed's 10 deg/s^2 limit.
Configuration coasting(double accel_limit_deg_s2 = 10) {
  Configuration c;
  c.name = "rigid body";
  c.max_angular_accel_rad_s2 = accel_limit_deg_s2 * kDeg;
  return c;
}

MassPoint inertia(double ixx, double iyy, double izz, double ixz = 0) {
  MassPoint m;
  m.cg_ft = Eigen::Vector3d(80, 0, 0);
  m.ixx = ixx;
  m.iyy = iyy;
  m.izz = izz;
  m.ixz = ixz;
  return m;
}

AutopilotInput pitch_input(int pass, double theta, double q, double theta_cmd,
                           double pressure = kSeaLevelPressurePsf) {
  AutopilotInput in;
  in.pass = pass;
  in.attitude.theta_rad = theta;
  in.command.theta_rad = theta_cmd;
  in.body_rates_rad_s = Eigen::Vector3d(0, q, 0);
  in.mass = inertia(1e6, 2e6, 2e6);
  in.pressure_psf = pressure;
  return in;
}

// A single-axis rigid body (I_YY const, no aerodynamics) driven at 5 Hz by the pseudo-RCS
// torque, the torque held over each 0.2 s pass (exact integration).
struct StepResponse {
  std::vector<double> t, error, rate, accel;  // per pass: s, rad, rad/s, rad/s^2
  double max_rate = 0, max_accel = 0;
  // Last time |error| >= band (0 if never).
  double last_outside(double band) const {
    double last = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (std::abs(error[i]) >= band) last = t[i];
    return last;
  }
};

StepResponse pitch_step(double step_rad, double seconds, double pressure = kSeaLevelPressurePsf) {
  IdealAutopilot ap;
  const Configuration cfg = coasting();
  const double iyy = 2e6, dt = 0.2;
  double theta = 0, q = 0;
  StepResponse r;
  for (int k = 0; k < static_cast<int>(seconds / dt + 0.5); ++k) {
    AutopilotInput in = pitch_input(k % 5 + 1, theta, q, step_rad, pressure);
    in.mass.iyy = iyy;
    const AutopilotOutput out = ap.step(cfg, in);
    EXPECT_EQ(out.rcs_torque_ftlbf.x(), 0);
    EXPECT_EQ(out.rcs_torque_ftlbf.z(), 0);
    const double alpha = out.rcs_torque_ftlbf.y() / iyy;
    r.t.push_back(k * dt);
    r.error.push_back(step_rad - theta);
    r.rate.push_back(q);
    r.accel.push_back(alpha);
    r.max_accel = std::max(r.max_accel, std::abs(alpha));
    theta += q * dt + alpha * dt * dt / 2;
    q += alpha * dt;
    r.max_rate = std::max(r.max_rate, std::abs(q));
  }
  return r;
}

TEST(IdealAutopilot, TenDegreePitchStep) {
  const StepResponse r = pitch_step(10 * kDeg, 20);
  // ACC coasts at omega_LIM = 3 deg/s (5.7.2) and never commands more than 10 deg/s^2.
  EXPECT_LE(r.max_rate, 3.0 * kDeg * 1.02);
  EXPECT_GT(r.max_rate, 2.9 * kDeg);
  EXPECT_LE(r.max_accel, 10 * kDeg * (1 + 1e-12));
  // 10 deg at 3 deg/s plus the acceleration and stop: inside 0.5 deg before 6 s, and stays.
  EXPECT_LT(r.last_outside(0.5 * kDeg), 6.0);
  // No sustained oscillation: after 8 s the error stays inside the 0.1 deg deadband plus the
  // drift of one cycle, and the rate is near zero.
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    if (r.t[i] < 8) continue;
    EXPECT_LT(std::abs(r.error[i]), 0.15 * kDeg) << "t = " << r.t[i];
    EXPECT_LT(std::abs(r.rate[i]), 0.1 * kDeg) << "t = " << r.t[i];
  }
}

TEST(IdealAutopilot, OneDegreePitchStepSettlesInAboutTwoSeconds) {
  const StepResponse r = pitch_step(1 * kDeg, 10);
  // omega = Delta_D / T_MAX = 1 deg/s: ACC aims for 95-105 % of the change in one second.
  EXPECT_LE(r.max_rate, 1.2 * kDeg);
  EXPECT_LT(r.last_outside(0.15 * kDeg), 2.0);
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    if (r.t[i] >= 2.5) {
      EXPECT_LT(std::abs(r.rate[i]), 0.1 * kDeg) << "t = " << r.t[i];
    }
  }
}

TEST(IdealAutopilot, LowPressureLimitsTheAccelerationToSevenDegPerSecondSquared) {
  // 5.7.3.3: below 0.75 psf the limit is 7 deg/s^2.
  const StepResponse vac = pitch_step(10 * kDeg, 10, 0.5);
  EXPECT_LE(vac.max_accel, 7 * kDeg * (1 + 1e-12));
  EXPECT_GT(vac.max_accel, 6.9 * kDeg);
  EXPECT_LT(vac.last_outside(0.5 * kDeg), 6.0);
}

TEST(IdealAutopilot, FirstPassGainAndRateTarget) {
  // Delta_D = 0.5 deg from rest: omega = 0.5 deg/s, alpha = (omega - 0) / t_c = 2.5 deg/s^2,
  // divided by G1 = 0.9 (last command zero): 2.7778 deg/s^2.
  IdealAutopilot ap;
  const Configuration cfg = coasting();
  AutopilotOutput out = ap.step(cfg, pitch_input(1, 0, 0, 0.5 * kDeg));
  EXPECT_NEAR(ap.axis(1).omega, 0.5 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(ap.axis(1).gain, 0.9);
  EXPECT_NEAR(out.commanded_accel_rad_s2.y(), 2.5 / 0.9 * kDeg, 1e-12);
  EXPECT_NEAR(out.attitude_error_rad.y(), 0.5 * kDeg, 1e-15);
  EXPECT_NEAR(out.rcs_torque_ftlbf.y(), 2e6 * 2.5 / 0.9 * kDeg, 1e-6);
  EXPECT_EQ(out.commanded_accel_rad_s2.x(), 0);  // roll and yaw inside their deadbands
  EXPECT_EQ(out.commanded_accel_rad_s2.z(), 0);

  // Pass 2 with the rate the command gave (2.7778 deg/s^2 * 0.2 s): alpha_ACT equals the last
  // command, G = 1; the rate 0.5556 deg/s is above 99 % of omega: coast (alpha = 0).
  const double q = 2.5 / 0.9 * kDeg * 0.2;
  out = ap.step(cfg, pitch_input(2, q * 0.1, q, 0.5 * kDeg));
  EXPECT_NEAR(ap.axis(1).alpha_act[1], 2.5 / 0.9 * kDeg, 1e-12);
  EXPECT_NEAR(ap.axis(1).gain, 1.0, 1e-12);
  EXPECT_EQ(out.commanded_accel_rad_s2.y(), 0);
  // Delta_TOT = alpha_ACT t_c^2 / 2 = 0.05556 deg; Delta_END = Delta_TOT + t_c q / 2.
  EXPECT_NEAR(ap.axis(1).delta_total, 2.5 / 0.9 * kDeg * 0.02, 1e-14);
  EXPECT_NEAR(ap.axis(1).delta_end, 2.5 / 0.9 * kDeg * 0.02 + 0.1 * q, 1e-14);
}

// One ACC first pass at rest history (alpha_ACT = 0, last command 0, so G = G1 = 0.9) with a
// given desired change and body rate, generous acceleration limit: alpha_thetaCOM.
double first_pass_alpha(double delta_deg, double rate_deg_s) {
  IdealAutopilot ap;
  const Configuration cfg = coasting(1000);
  return ap.step(cfg, pitch_input(1, 0, rate_deg_s * kDeg, delta_deg * kDeg))
             .commanded_accel_rad_s2.y() /
         kDeg;
}

TEST(IdealAutopilot, AccBranchesOfSection5733_1) {
  const double g1 = 0.9, tc = 0.2;
  // Impending overshoot (Delta = D - 5 deg < 0, rate > 0), Delta_END = t_c rate / 2 = 0.5 deg.
  // D = 1: Delta_END < 95 % of D -> (omega - rate) / t_c, omega = 1 deg/s.
  EXPECT_NEAR(first_pass_alpha(1.0, 5), (1 - 5) / tc / g1, 1e-9);
  // D = 0.5: 95 % <= Delta_END <= 105 % -> stop, -rate / t_c.
  EXPECT_NEAR(first_pass_alpha(0.5, 5), -5 / tc / g1, 1e-9);
  // D = 0.3: Delta_END > 105 % -> -1.2 rate / t_c.
  EXPECT_NEAR(first_pass_alpha(0.3, 5), -1.2 * 5 / tc / g1, 1e-9);
  // No overshoot, like signs, Delta_END > 95 % of D (D = 0.5 deg, rate 0.5 deg/s, Delta = 0):
  // Delta_END = 0.05 deg: not > 95 %; rate 0.5 >= 99 % of omega 0.5: coast.
  EXPECT_NEAR(first_pass_alpha(0.5, 0.5), 0, 1e-12);
  // No overshoot, D = 10 deg, rate 4 deg/s above omega_LIM 3: back to the limit,
  // (3 - 4) / t_c.
  EXPECT_NEAR(first_pass_alpha(10, 4), (3 - 4) / tc / g1, 1e-9);
  // Rate of the wrong sign (Delta_END unlike D): (omega - rate) / t_c.
  EXPECT_NEAR(first_pass_alpha(2, -1), (2 - (-1)) / tc / g1, 1e-9);
  // Desired rate limited to omega_LIM = 3 deg/s.
  EXPECT_NEAR(first_pass_alpha(20, 0), 3 / tc / g1, 1e-9);
}

TEST(IdealAutopilot, DeadbandsAndResidualRate) {
  IdealAutopilot ap;
  const Configuration cfg = coasting(1000);
  // Inside both deadbands (0.1 deg, 0.05 deg/s): no command.
  AutopilotOutput out = ap.step(cfg, pitch_input(1, 0, 0.03 * kDeg, 0.05 * kDeg));
  EXPECT_EQ(out.commanded_accel_rad_s2.y(), 0);
  EXPECT_EQ(out.rcs_torque_ftlbf.y(), 0);
  // Angle inside, rate outside: the residual rate is cancelled, -rate / t_c / G1.
  IdealAutopilot ap2;
  out = ap2.step(cfg, pitch_input(1, 0, 0.2 * kDeg, 0.05 * kDeg));
  EXPECT_NEAR(out.commanded_accel_rad_s2.y(), -0.2 * kDeg / 0.2 / 0.9, 1e-12);
}

// A positive first command (0.5 deg from rest), then on pass 2 a rate of 4 deg/s: Delta_END =
// 0.8 deg > 95 % of 0.5 deg, stop: -4 / 0.2 = -20 deg/s^2. G: alpha_ACT = 20 deg/s^2 is more
// than 1.67 x the last command 2.78 -> G3 = 0.9. Unlike signs multiply, like signs divide.
double second_pass_alpha(bool separated) {
  IdealAutopilot ap;
  const Configuration cfg = coasting(1000);
  AutopilotInput in = pitch_input(1, 0, 0, 0.5 * kDeg);
  in.separated = separated;
  ap.step(cfg, in);
  in = pitch_input(2, 0.4 * kDeg, 4 * kDeg, 0.5 * kDeg);
  in.separated = separated;
  const double a = ap.step(cfg, in).commanded_accel_rad_s2.y() / kDeg;
  EXPECT_DOUBLE_EQ(ap.axis(1).gain, 0.9);
  return a;
}

TEST(IdealAutopilot, GainApplicationOfSection5733_2) {
  EXPECT_NEAR(second_pass_alpha(false), -20 * 0.9, 1e-9);  // signs differ: G alpha
  EXPECT_NEAR(second_pass_alpha(true), -20 / 0.9, 1e-9);   // I_SEP = 1: as like signs
}

TEST(IdealAutopilot, GainFromOpposingAndWeakResponse) {
  const Configuration cfg = coasting(1000);
  // Command +alpha, the vehicle decelerates instead (aerodynamics opposing): G = G2 = 0.7.
  IdealAutopilot ap;
  ap.step(cfg, pitch_input(1, 0, 0, 2 * kDeg));
  ap.step(cfg, pitch_input(2, 0, -0.1 * kDeg, 2 * kDeg));
  EXPECT_DOUBLE_EQ(ap.axis(1).gain, 0.7);
  // The response is 20 % of the command: G = 0.2 is raised to G_MIN = 0.35.
  IdealAutopilot weak;
  const double a1 = weak.step(cfg, pitch_input(1, 0, 0, 2 * kDeg)).commanded_accel_rad_s2.y();
  weak.step(cfg, pitch_input(2, 0, 0.2 * a1 * 0.2, 2 * kDeg));
  EXPECT_DOUBLE_EQ(weak.axis(1).gain, 0.35);
  // 60 % of the command: G = alpha_ACT / alpha_COM = 0.6.
  IdealAutopilot mid;
  const double a2 = mid.step(cfg, pitch_input(1, 0, 0, 2 * kDeg)).commanded_accel_rad_s2.y();
  mid.step(cfg, pitch_input(2, 0, 0.6 * a2 * 0.2, 2 * kDeg));
  EXPECT_NEAR(mid.axis(1).gain, 0.6, 1e-12);
}

TEST(IdealAutopilot, WrapsTheEulerDifference) {
  // Command +179.5 deg against -179.5 deg: a 1 deg change the short way, negative.
  IdealAutopilot ap;
  const AutopilotOutput out = ap.step(coasting(), pitch_input(1, -179.5 * kDeg, 0, 179.5 * kDeg));
  EXPECT_NEAR(out.attitude_error_rad.y(), -1 * kDeg, 1e-12);
  EXPECT_LT(out.commanded_accel_rad_s2.y(), 0);
}

TEST(IdealAutopilot, BodyErrorsUseTheSection572Transform) {
  // At phi = 90 deg a pitch (Euler theta) change is a body yaw change: psi_err = -d_theta.
  IdealAutopilot ap;
  AutopilotInput in = pitch_input(1, 0, 0, 2 * kDeg);
  in.attitude.phi_rad = 90 * kDeg;
  in.command.phi_rad = 90 * kDeg;
  const AutopilotOutput out = ap.step(coasting(), in);
  EXPECT_NEAR(out.attitude_error_rad.y(), 0, 1e-12);
  EXPECT_NEAR(out.attitude_error_rad.z(), -2 * kDeg, 1e-12);
  EXPECT_NEAR(out.attitude_error_rad.x(), 0, 1e-12);
}

TEST(IdealAutopilot, ProductOfInertiaCouplingMatchesTheEomEquations) {
  // A roll command with I_XZ != 0: M = I alpha with the EOM's coupling, so that 5.4.3's
  // P-dot = (L I_ZZ + N I_XZ) / (I_XX I_ZZ - I_XZ^2) and R-dot = (L I_XZ + N I_XX) / (...)
  // return the commanded accelerations.
  const MassPoint m = inertia(4e6, 2e7, 2.2e7, 5e5);
  const Eigen::Vector3d a(0.05, -0.02, 0.03);
  const Eigen::Vector3d mom = moment_for_acceleration(m, a, true);
  const double det = m.ixx * m.izz - m.ixz * m.ixz;
  EXPECT_NEAR((mom.x() * m.izz + mom.z() * m.ixz) / det, a.x(), 1e-15);
  EXPECT_NEAR((mom.x() * m.ixz + mom.z() * m.ixx) / det, a.z(), 1e-15);
  EXPECT_NEAR(mom.y() / m.iyy, a.y(), 1e-15);
  EXPECT_NEAR(moment_for_acceleration(m, a, false).x(), m.ixx * a.x(), 1e-9);
}

TEST(IdealAutopilot, RcsTorqueLimit) {
  Configuration cfg = coasting(1000);
  cfg.rcs_torque_limit_ftlbf = 1e4;
  IdealAutopilot ap;
  const AutopilotOutput out = ap.step(cfg, pitch_input(1, 0, 0, 2 * kDeg));
  EXPECT_DOUBLE_EQ(out.rcs_torque_ftlbf.y(), 1e4);
  EXPECT_TRUE(out.rcs_limited[1]);
  EXPECT_GT(out.commanded_moment_ftlbf.y(), 1e4);
}

TEST(IdealAutopilot, EnginesOnGimbalsGiveTheCommandedMoment) {
  // Built-in mated vehicle: a 1 deg pitch, yaw and roll error with engines on. The
  // gimbal angles fed to propulsion give M = I alpha; no RCS torque.
  const Vehicle v = api::load_builtin_vehicle();
  const Configuration& c = v.mated;
  AutopilotInput in;
  in.pass = 1;
  in.command = {1 * kDeg, 1 * kDeg, 1 * kDeg};
  in.mass = c.mass.at(120000);
  const double p = 800;
  in.engine_thrust_lbf = engine_thrust_lbf(c.engines, p);  // 12 running engines
  in.engines_on = true;
  in.pressure_psf = p;
  IdealAutopilot ap;
  const AutopilotOutput out = ap.step(c, in);
  EXPECT_EQ(out.engine_count, 12);
  EXPECT_EQ(out.rcs_torque_ftlbf, Eigen::Vector3d::Zero());
  EXPECT_GT(out.commanded_accel_rad_s2.cwiseAbs().minCoeff(), 0.5 * kDeg);
  EXPECT_FALSE(out.pitch_gimbal_saturated || out.yaw_gimbal_saturated);
  EngineCommand cmd;
  cmd.pitch_gimbal_rad = out.pitch_gimbals();
  cmd.yaw_gimbal_rad = out.yaw_gimbals();
  const Eigen::Vector3d m = total_thrust(c.engines, p, in.mass.cg_ft, cmd).moment_body_ftlbf;
  EXPECT_LT((m - out.commanded_moment_ftlbf).norm(), 1e-6 * out.commanded_moment_ftlbf.norm());
  // Positive pitch error (nose below the command) -> nose-up moment.
  EXPECT_GT(m.y(), 0);

  // Thrust below T_MIN: gimbals zero, flagged.
  in.engine_thrust_lbf = 50.0;
  IdealAutopilot ap2;
  const AutopilotOutput o2 = ap2.step(c, in);
  EXPECT_TRUE(o2.thrust_below_min);
  for (double g : o2.pitch_gimbals()) EXPECT_EQ(g, 0);
  EXPECT_EQ(o2.rcs_torque_ftlbf, Eigen::Vector3d::Zero());
}

// Both autopilots say when every engine's gimbal pair is its roll-sign group's (here with a roll
// differential: two pitch angles at least), and the thrust sum that takes the groups' pairs on
// their word is the checked one to the bit; a lone engine (the other out) is no group solution.
TEST(Autopilots, SayWhenTheirGimbalsAreByGroup) {
  const Vehicle v = api::load_builtin_vehicle();
  const Configuration& c = v.mated;
  AutopilotInput in;
  in.command = {1 * kDeg, 1 * kDeg, 1 * kDeg};
  in.mass = c.mass.at(120000);
  const double p = 800;
  in.engine_thrust_lbf = engine_thrust_lbf(c.engines, p);
  in.engines_on = true;
  in.pressure_psf = p;
  const EngineGroups groups = engine_groups(c.engines);
  IdealAutopilot ideal;
  ConventionalAutopilot conventional;
  for (const AutopilotOutput& out : {ideal.step(c, in), conventional.step(c, in)}) {
    ASSERT_TRUE(out.gimbals_by_group);
    const auto pitch = out.pitch_gimbals();
    ASSERT_EQ(pitch.size(), 12u);
    for (std::size_t i = 0; i < 12; ++i) {
      const auto first =
          static_cast<std::size_t>(groups.first[static_cast<std::size_t>(groups.group[i])]);
      EXPECT_EQ(pitch[i], pitch[first]) << i;
      EXPECT_EQ(out.yaw_gimbals()[i], out.yaw_gimbals()[0]) << i;
    }
    EXPECT_NE(*std::min_element(pitch.begin(), pitch.end()),
              *std::max_element(pitch.begin(), pitch.end()));
    EngineCommand cmd;
    cmd.pitch_gimbal_rad = pitch;
    cmd.yaw_gimbal_rad = out.yaw_gimbals();
    cmd.groups = &groups;
    const ThrustSum checked = total_thrust(c.engines, p, in.mass.cg_ft, cmd);
    cmd.by_group = true;
    const ThrustSum trusted = total_thrust(c.engines, p, in.mass.cg_ft, cmd);
    EXPECT_EQ(trusted.force_body_lbf, checked.force_body_lbf);
    EXPECT_EQ(trusted.moment_body_ftlbf, checked.moment_body_ftlbf);
  }
  const Configuration& o = v.orbiter;
  const std::vector<double> one_out = {0.0, 1.0};
  in.engine_factor = one_out;
  in.engine_thrust_lbf = engine_thrust_lbf(o.engines, 0.0);
  in.mass = o.mass.at(8000);
  EXPECT_FALSE(IdealAutopilot().step(o, in).gimbals_by_group);
  EXPECT_FALSE(ConventionalAutopilot().step(o, in).gimbals_by_group);
}

}  // namespace
}  // namespace lass
