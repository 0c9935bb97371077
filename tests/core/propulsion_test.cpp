// EOM thrust (5.4.2, 5.4.3), thrust limiting (5.4.2) and propellant flow (5.7.3.1).
#include "core/propulsion.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "core/constants.h"
#include "core/gimbal.h"

namespace lass {
namespace {

// A hypothetical engine: 470,000 lbf vacuum thrust, Isp 455 s, 50 ft^2 exit area.
EngineSet engine_pair() {
  EngineSet e;
  e.positions_ft = {Eigen::Vector3d(0, 10, 0), Eigen::Vector3d(0, -10, 0)};
  e.thrust_vac_lbf = 470000;
  e.isp_vac_s = 455;
  e.exit_area_ft2 = 50;
  e.gimbal_limit_rad = 7 * kDegToRad;
  e.min_throttle = 0.65;
  return e;
}

const Eigen::Vector3d kCg(50, 0, 0);  // CG 50 ft ahead of the gimbal plane

TEST(Propulsion, ThrustAtSeaLevelAndInVacuum) {
  const EngineSet e = engine_pair();
  // T_SL = 470000 - 50 * 2116.22 = 364189 lbf (5.4.2 with P_SL = 2116.22 psf).
  EXPECT_DOUBLE_EQ(e.thrust_sea_level_lbf(), 364189.0);
  EXPECT_DOUBLE_EQ(engine_thrust_lbf(e, kSeaLevelPressurePsf), 364189.0);
  EXPECT_DOUBLE_EQ(engine_thrust_lbf(e, 0.0), 470000.0);
  EXPECT_DOUBLE_EQ(engine_thrust_lbf(e, 1000.0), 420000.0);  // T_vac - A_e P
}

TEST(Propulsion, MassFlowAndExhaustVelocity) {
  const EngineSet e = engine_pair();
  // V_e = 32.174049 * 455 = 14639.19 ft/s; m-dot = 470000 / V_e = 32.1056 slug/s per engine.
  EXPECT_NEAR(e.exhaust_velocity_fps(), 14639.192295, 1e-6);
  EXPECT_NEAR(e.mass_flow_slug_s(), 32.105596, 1e-6);
  EXPECT_NEAR(mass_flow_slug_s(e, 1.0), 2 * 32.105596, 1e-5);
  EXPECT_NEAR(mass_flow_slug_s(e, 0.7), 0.7 * 2 * 32.105596, 1e-5);
  const std::array<double, 2> one_out = {1.0, 0.0};
  EXPECT_NEAR(mass_flow_slug_s(e, 0.7, one_out), 0.7 * 32.105596, 1e-5);
}

TEST(Propulsion, PositivePitchGimbalGivesMinusZForceAndNoseDownMoment) {
  const Eigen::Vector3d f = gimbaled_thrust_body(1000, 0.1, 0.0);
  EXPECT_NEAR(f.x(), 1000 * std::cos(0.1), 1e-9);
  EXPECT_NEAR(f.y(), 0.0, 1e-12);
  EXPECT_NEAR(f.z(), -99.833417, 1e-6);  // -T sin(0.1): force in -Z (5.7.3.4)
  // Engine at the gimbal plane, 50 ft aft of the CG: M_Y = -50 * 99.8334 = -4991.67 ft*lbf.
  const Eigen::Vector3d m = thrust_moment_about_cg(Eigen::Vector3d::Zero(), kCg, f);
  EXPECT_NEAR(m.y(), -4991.670832, 1e-6);
  EXPECT_NEAR(m.x(), 0.0, 1e-9);
  EXPECT_NEAR(m.z(), 0.0, 1e-9);
}

TEST(Propulsion, PositiveYawGimbalGivesPlusYForceAndNoseLeftMoment) {
  const Eigen::Vector3d f = gimbaled_thrust_body(1000, 0.0, 0.1);
  EXPECT_NEAR(f.y(), 99.833417, 1e-6);
  EXPECT_NEAR(f.z(), 0.0, 1e-12);
  // The tail is pushed right (+Y), so the nose swings left: M_Z = r_x F_y = -50 * 99.83.
  const Eigen::Vector3d m = thrust_moment_about_cg(Eigen::Vector3d::Zero(), kCg, f);
  EXPECT_NEAR(m.z(), -4991.670832, 1e-6);
  EXPECT_NEAR(m.y(), 0.0, 1e-9);
}

TEST(Propulsion, CombinedGimbalKeepsThrustMagnitude) {
  const Eigen::Vector3d f = gimbaled_thrust_body(2500, 0.12, -0.08);
  EXPECT_NEAR(f.norm(), 2500, 1e-9);
}

TEST(Propulsion, OppositePitchGimbalsFormAPureRollCouple) {
  // 5.7.3.4.3: the engine right of the X-Z plane at +d, the left one at -d. Right engine pushed
  // to -Z (up): right wing up, a negative rolling moment -2 T y sin(d); no net Z force, no
  // pitching or yawing moment.
  const EngineSet e = engine_pair();
  const double d = 0.05;
  const std::array<double, 2> pitch = {d, -d}, yaw = {0, 0};
  const ThrustSum s = total_thrust(e, 0.0, kCg, {pitch, yaw, 1.0});
  const double t = 470000;
  EXPECT_NEAR(s.moment_body_ftlbf.x(), -2 * t * 10 * std::sin(d), 1e-6);
  EXPECT_NEAR(s.moment_body_ftlbf.y(), 0.0, 1e-6);
  EXPECT_NEAR(s.moment_body_ftlbf.z(), 0.0, 1e-6);
  EXPECT_NEAR(s.force_body_lbf.x(), 2 * t * std::cos(d), 1e-6);
  EXPECT_NEAR(s.force_body_lbf.z(), 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(s.thrust_total_lbf, 2 * t);
}

// The seed's thrust moments of 5.4.3 (Y_CG = 0), written out term by term.
Eigen::Vector3d seed_thrust_moment(const Eigen::Vector3d& l, const Eigen::Vector3d& cg,
                                   const Eigen::Vector3d& t) {
  return {t.z() * l.y() - t.y() * (l.z() - cg.z()),
          t.x() * (l.z() - cg.z()) + t.z() * (cg.x() - l.x()),
          -t.x() * l.y() - t.y() * (cg.x() - l.x())};
}

TEST(Propulsion, CrossProductReproducesTheSeedMomentEquations) {
  const Eigen::Vector3d cg(42.0, 0.0, 1.3);
  const std::array<Eigen::Vector3d, 3> where = {
      Eigen::Vector3d(-1, 3, 2), Eigen::Vector3d(0.5, -4, -1.5), Eigen::Vector3d(2, 7, 0)};
  const std::array<std::array<double, 3>, 3> cmd = {
      {{300000, 0.06, -0.02}, {410000, -0.09, 0.11}, {150000, 0.0, 0.05}}};
  for (std::size_t i = 0; i < where.size(); ++i) {
    const Eigen::Vector3d f = gimbaled_thrust_body(cmd[i][0], cmd[i][1], cmd[i][2]);
    const Eigen::Vector3d m = thrust_moment_about_cg(where[i], cg, f);
    const Eigen::Vector3d seed = seed_thrust_moment(where[i], cg, f);
    EXPECT_NEAR((m - seed).norm(), 0.0, 1e-6 * seed.norm()) << i;
  }
}

TEST(Propulsion, TotalThrustAppliesThrottlePressureAndEngineOut) {
  const EngineSet e = engine_pair();
  const std::array<double, 2> zero = {0, 0}, out_right = {0.0, 1.0};
  // At 1000 psf each engine gives 420000 lbf; 70 % throttle: 294000 lbf.
  const ThrustSum s = total_thrust(e, 1000.0, kCg, {zero, zero, 0.7});
  EXPECT_DOUBLE_EQ(s.thrust_per_engine_lbf, 294000.0);
  EXPECT_NEAR(s.force_body_lbf.x(), 588000.0, 1e-6);
  EXPECT_NEAR(s.moment_body_ftlbf.norm(), 0.0, 1e-6);
  EXPECT_NEAR(s.mass_flow_slug_s, 0.7 * 2 * 32.105596, 1e-5);
  // Right engine (Y = +10) out: the left one pushes at y = -10, yawing the nose right:
  // M_Z = -r_y F_x = +10 * 294000.
  const ThrustSum o = total_thrust(e, 1000.0, kCg, {zero, zero, 0.7, out_right});
  EXPECT_NEAR(o.force_body_lbf.x(), 294000.0, 1e-6);
  EXPECT_NEAR(o.moment_body_ftlbf.z(), 2940000.0, 1e-6);
  EXPECT_DOUBLE_EQ(o.thrust_total_lbf, 294000.0);
  EXPECT_NEAR(o.mass_flow_slug_s, 0.7 * 32.105596, 1e-5);
}

TEST(Propulsion, GroupedSumsEqualThePerEngineSums) {
  // Four engines, two each side: with the roll-sign groups' sums the force, moment, thrust and
  // flow equal the engine-by-engine ones; with one engine's pair off its group's, they still
  // do (the per-engine sums are taken then).
  EngineSet e = engine_pair();
  e.positions_ft = {{-10, 10, 1}, {-10, -10, 1}, {-12, 6, -2}, {-12, -6, -2}};
  const std::array<double, 4> factor = {1.0, 0.0, 0.9, 1.0};
  const EngineGroups groups = engine_groups(e, factor);
  const Eigen::Vector3d cg(90, 0.3, -1);
  for (const bool off_group : {false, true}) {
    std::array<double, 4> pitch = {0.03, -0.01, 0.03, -0.01}, yaw = {0.02, 0.02, 0.02, 0.02};
    if (off_group) pitch[2] = 0.05;
    EngineCommand c{pitch, yaw, 0.8, factor};
    const ThrustSum plain = total_thrust(e, 500.0, cg, c);
    c.groups = &groups;
    const ThrustSum grouped = total_thrust(e, 500.0, cg, c);
    Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < 4; ++i) {
      const Eigen::Vector3d f =
          gimbaled_thrust_body(plain.thrust_per_engine_lbf * factor[i], pitch[i], yaw[i]);
      force += f;
      moment += thrust_moment_about_cg(e.positions_ft[i], cg, f);
    }
    for (const ThrustSum* s : {&plain, &grouped}) {
      EXPECT_LT((s->force_body_lbf - force).norm(), 1e-9 * force.norm()) << off_group;
      EXPECT_LT((s->moment_body_ftlbf - moment).norm(), 1e-9 * moment.norm()) << off_group;
      EXPECT_NEAR(s->thrust_total_lbf, 2.9 * plain.thrust_per_engine_lbf, 1e-6);
      EXPECT_NEAR(s->mass_flow_slug_s, mass_flow_slug_s(e, 0.8, factor), 1e-12);
    }
  }
}

TEST(Propulsion, ThrottleLimitHoldsTheAccelerationLimit) {
  const EngineSet e = engine_pair();
  const double m = 10000, g = kG0Fps2;
  // Below the limit: full throttle, not limited.
  ThrottleLimit l = thrust_limit_throttle(e, {2.9 * g * m, 0, 0}, {0, 0, 0}, m, 3.0);
  EXPECT_DOUBLE_EQ(l.throttle, 1.0);
  EXPECT_FALSE(l.limited);
  EXPECT_NEAR(l.unlimited_accel_g, 2.9, 1e-12);
  // At the limit: EPT = 1.
  l = thrust_limit_throttle(e, {3.0 * g * m, 0, 0}, {0, 0, 0}, m, 3.0);
  EXPECT_NEAR(l.throttle, 1.0, 1e-12);
  EXPECT_FALSE(l.floor_binds);
  // Above: thrust 5 g, drag -1 g -> |A_BA| = 4 g, EPT = 3 / 4.
  l = thrust_limit_throttle(e, {5.0 * g * m, 0, 0}, {-1.0 * g * m, 0, 0}, m, 3.0);
  EXPECT_TRUE(l.limited);
  EXPECT_FALSE(l.floor_binds);
  EXPECT_NEAR(l.unlimited_accel_g, 4.0, 1e-12);
  EXPECT_NEAR(l.throttle, 0.75, 1e-12);
  // Non-collinear: thrust (3, 0, 4) g -> |A_BA| = 5 g; EPT = 3.5 / 5 = 0.7.
  l = thrust_limit_throttle(e, {3.0 * g * m, 0, 4.0 * g * m}, {0, 0, 0}, m, 3.5);
  EXPECT_NEAR(l.unlimited_accel_g, 5.0, 1e-12);
  EXPECT_NEAR(l.throttle, 0.7, 1e-12);
  EXPECT_FALSE(l.floor_binds);
}

TEST(Propulsion, ThrottleFloorBindsAndIsReported) {
  const EngineSet e = engine_pair();  // min_throttle 0.65
  const double m = 10000, g = kG0Fps2;
  const ThrottleLimit l = thrust_limit_throttle(e, {6.0 * g * m, 0, 0}, {0, 0, 0}, m, 3.0);
  EXPECT_TRUE(l.limited);
  EXPECT_TRUE(l.floor_binds);
  EXPECT_DOUBLE_EQ(l.throttle, 0.65);  // A_L / |A_BA| = 0.5 is below the floor
  const ThrottleLimit none = thrust_limit_throttle(e, {6.0 * g * m, 0, 0}, {0, 0, 0}, m, 0.0);
  EXPECT_DOUBLE_EQ(none.throttle, 1.0);  // A_L <= 0: no limit
}

}  // namespace
}  // namespace lass
