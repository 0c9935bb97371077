// AUTOPI engine gimbal model (5.7.3.4): the gimbal angles fed back through propulsion's
// force and moment functions (core/propulsion.h) must give the commanded moment.
#include "core/gimbal.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "api/vehicle_json.h"
#include "core/constants.h"
#include "core/propulsion.h"

namespace lass {
namespace {

const Vehicle& builtin() {
  static const Vehicle v = api::load_builtin_vehicle();
  return v;
}

// Per-engine thrust at pressure p with an optional engine out (factor 0).
std::vector<double> thrusts(const EngineSet& e, double p, int engine_out = -1) {
  std::vector<double> t(static_cast<std::size_t>(e.count()), engine_thrust_lbf(e, p));
  if (engine_out >= 0) t[static_cast<std::size_t>(engine_out)] = 0;
  return t;
}

// The moment about the CG the engines actually give for a solution, through propulsion.
Eigen::Vector3d actual_moment(const EngineSet& e, double p, const Eigen::Vector3d& cg,
                              const GimbalSolution& g, int engine_out = -1) {
  std::vector<double> factor(static_cast<std::size_t>(e.count()), 1.0);
  if (engine_out >= 0) factor[static_cast<std::size_t>(engine_out)] = 0;
  EngineCommand c;
  c.pitch_gimbal_rad = std::span<const double>(g.pitch_rad.data(), g.count);
  c.yaw_gimbal_rad = std::span<const double>(g.yaw_rad.data(), g.count);
  c.engine_factor = factor;
  return total_thrust(e, p, cg, c).moment_body_ftlbf;
}

struct Case {
  const char* name;
  Eigen::Vector3d moment;
};

// Residual |M_actual - M_commanded| relative to the largest moment the cluster can give about
// Y (T_total * X_CG * sin 10 deg), for one configuration and CG.
void expect_moments(const EngineSet& e, const Eigen::Vector3d& cg, double p,
                    const std::vector<Case>& cases, double rel_tol, int engine_out = -1,
                    const GimbalOptions& opt = {}) {
  const std::vector<double> t = thrusts(e, p, engine_out);
  double total = 0;
  for (double x : t) total += x;
  const double scale = total * cg.x() * std::sin(10 * kDegToRad);
  for (const Case& c : cases) {
    const GimbalSolution g = solve_gimbals(e, t, cg, c.moment, opt);
    ASSERT_EQ(g.count, e.count());
    EXPECT_FALSE(g.pitch_saturated) << c.name;
    EXPECT_FALSE(g.yaw_saturated) << c.name;
    const Eigen::Vector3d m = actual_moment(e, p, cg, g, engine_out);
    EXPECT_LT((m - c.moment).norm(), rel_tol * scale)
        << c.name << ": commanded " << c.moment.transpose() << ", actual " << m.transpose();
  }
}

TEST(GimbalModel, RollSignsEqualTheSeedListForTheBuiltInEngines) {
  // 5.7.3.4.3: beta_R1..R12 = + - + + - - + + - - + - for the booster ring.
  const std::array<int, 12> seed = {+1, -1, +1, +1, -1, -1, +1, +1, -1, -1, +1, -1};
  const EngineSet& b = builtin().mated.engines;
  ASSERT_EQ(b.count(), 12);
  for (int i = 0; i < 12; ++i)
    EXPECT_EQ(roll_sign(b.positions_ft[static_cast<std::size_t>(i)]),
              seed[static_cast<std::size_t>(i)])
        << "engine " << i + 1;
  // 5.7.3.4.4: beta_PT1 = beta_P + beta_R, beta_PT2 = beta_P - beta_R.
  const EngineSet& o = builtin().orbiter.engines;
  ASSERT_EQ(o.count(), 2);
  EXPECT_EQ(roll_sign(o.positions_ft[0]), +1);
  EXPECT_EQ(roll_sign(o.positions_ft[1]), -1);
  EXPECT_EQ(roll_sign(Eigen::Vector3d(0, 0, 3)), 0);
}

TEST(GimbalModel, PitchSignsAndTheSeedClosedForm) {
  // Two engines at y = +-7 ft, CG 80 ft ahead on the thrust axis: A = 0, B = 2 T 80, and
  // 5.7.3.4.1 gives beta_P = asin(0) - asin(M_Y / B). A nose-up moment needs a negative pitch
  // gimbal (thrust tilted to +Z at the tail).
  const EngineSet& e = builtin().orbiter.engines;
  const Eigen::Vector3d cg(80, 0, 0);
  const std::vector<double> t = thrusts(e, 0.0);
  const double b = 2 * t[0] * 80;
  const GimbalSolution g = solve_gimbals(e, t, cg, Eigen::Vector3d(0, 0.05 * b, 0));
  EXPECT_NEAR(g.pitch_common_rad, -std::asin(0.05), 1e-12);
  EXPECT_NEAR(g.pitch_rad[0], -std::asin(0.05), 1e-12);
  EXPECT_NEAR(g.yaw_common_rad, 0, 1e-12);
  EXPECT_NEAR(g.roll_differential_rad, 0, 1e-12);
}

TEST(GimbalModel, ZeroMomentPointsTheThrustThroughTheCg) {
  // Mated: ring centred on z = 0, Z_CG = -5 ft (built-in data). Zero moment needs every engine
  // pitched by atan(5 / X_CG): beta_P = asin(A / R) with A = sum T (Z_i - Z_cg) = 5 sum T.
  const Configuration& c = builtin().mated;
  const MassPoint m = c.mass.at(100000);
  const std::vector<double> t = thrusts(c.engines, kSeaLevelPressurePsf);
  const GimbalSolution g = solve_gimbals(c.engines, t, m.cg_ft, Eigen::Vector3d::Zero());
  const double expected = std::atan2(0 - m.cg_ft.z(), m.cg_ft.x());
  EXPECT_NEAR(g.pitch_common_rad, expected, 1e-12);
  EXPECT_GT(expected, 0.04);  // about 2.6 deg
  EXPECT_NEAR(thrust_through_cg(c.engines, t, m.cg_ft).pitch_rad, expected, 1e-12);
  EXPECT_NEAR(thrust_through_cg(c.engines, t, m.cg_ft).yaw_rad, 0, 1e-12);
  EXPECT_LT(actual_moment(c.engines, kSeaLevelPressurePsf, m.cg_ft, g).norm(), 1e-3);
}

TEST(GimbalModel, ProducesTheCommandedMomentTwelveEngines) {
  const Configuration& c = builtin().mated;
  Eigen::Vector3d cg = c.mass.at(120000).cg_ft;  // X_CG ~ 110 ft, Z_CG = -5 ft
  cg.y() = 0.4;                                  // and a lateral CG offset
  const double p = 1000;                         // psf
  // Scale: T ~ 12 x 580,000 lbf, X_CG ~ 110 ft: 1e8 ft*lbf is ~ 7 deg of pitch gimbal.
  const std::vector<Case> cases = {
      {"pitch up", {0, 6e7, 0}},      {"pitch down", {0, -6e7, 0}}, {"yaw right", {0, 0, 5e7}},
      {"yaw left", {0, 0, -5e7}},     {"roll right", {4e6, 0, 0}},  {"roll left", {-4e6, 0, 0}},
      {"combined", {3e6, -2e7, 3e7}},
  };
  expect_moments(c.engines, cg, p, cases, 1e-6);
}

TEST(GimbalModel, ProducesTheCommandedMomentTwoEngines) {
  const Configuration& c = builtin().orbiter;
  Eigen::Vector3d cg = c.mass.at(30000).cg_ft;  // X_CG ~ 80 ft, Z_CG = -1.5 ft
  cg.y() = -0.3;
  // T ~ 2 x 715,500 lbf: 1.4e7 ft*lbf is ~7 deg; roll arm 7 ft.
  const std::vector<Case> cases = {
      {"pitch up", {0, 1e7, 0}},   {"yaw right", {0, 0, 1e7}},  {"yaw left", {0, 0, -8e6}},
      {"roll right", {6e5, 0, 0}}, {"roll left", {-6e5, 0, 0}}, {"combined", {4e5, 6e6, -6e6}},
  };
  expect_moments(c.engines, cg, 0.0, cases, 1e-6);
}

TEST(GimbalModel, EngineOutUsesThePerEngineThrust) {
  // Engine 4 (y = +13.5 ft) out: the solution still gives the commanded moment.
  const Configuration& c = builtin().mated;
  const Eigen::Vector3d cg = c.mass.at(120000).cg_ft;
  expect_moments(c.engines, cg, 500, {{"combined, engine 4 out", {4e6, 3e7, -3e7}}}, 1e-6, 3);
}

TEST(GimbalModel, SeedSinglePassIsFirstOrderAccurate) {
  // The seed's single pitch -> yaw -> roll pass ignores cos(bY) in pitch and the roll
  // differential in pitch and yaw: exact for one axis, second-order error when combined.
  const Configuration& c = builtin().orbiter;
  const Eigen::Vector3d cg = c.mass.at(30000).cg_ft;
  GimbalOptions seed;
  seed.iterations = 1;
  expect_moments(c.engines, cg, 0.0, {{"pitch", {0, 1e7, 0}}}, 1e-9, -1, seed);
  const std::vector<double> t = thrusts(c.engines, 0.0);
  const Eigen::Vector3d cmd(4e5, 6e6, -6e6);
  const Eigen::Vector3d one =
      actual_moment(c.engines, 0.0, cg, solve_gimbals(c.engines, t, cg, cmd, seed));
  const Eigen::Vector3d full =
      actual_moment(c.engines, 0.0, cg, solve_gimbals(c.engines, t, cg, cmd));
  EXPECT_GT((one - cmd).norm(), 1e-4 * cmd.norm());  // the coupling the sweeps remove
  EXPECT_LT((one - cmd).norm(), 2e-2 * cmd.norm());
  EXPECT_LT((full - cmd).norm(), 1e-6 * (one - cmd).norm());
}

TEST(GimbalModel, NewtonFromTheLastSolutionMatchesTheSweeps) {
  // The autopilot passes the last minor cycle's angles: Newton's method from there must reach
  // the sweeps' solution (to their 1e-8 rad tolerance) and give the moment more exactly.
  struct Setup {
    const Configuration* config;
    double weight_lb, pressure_psf;
    Eigen::Vector3d moment;
  };
  const Setup setups[] = {{&builtin().mated, 120000, 1000, {3e6, -2e7, 3e7}},
                          {&builtin().orbiter, 30000, 0, {4e5, 6e6, -6e6}}};
  for (const Setup& st : setups) {
    const EngineSet& e = st.config->engines;
    Eigen::Vector3d cg = st.config->mass.at(st.weight_lb).cg_ft;
    cg.y() = 0.3;
    const std::vector<double> t = thrusts(e, st.pressure_psf);
    const GimbalSolution sweeps = solve_gimbals(e, t, cg, st.moment);
    EXPECT_EQ(sweeps.newton_iterations, 0);
    // Five minor cycles' worth of change in each angle.
    const GimbalAngles start{sweeps.pitch_common_rad + 2e-3, sweeps.yaw_common_rad - 1e-3,
                             sweeps.roll_differential_rad + 5e-4};
    const GimbalSolution newton = solve_gimbals(e, t, cg, st.moment, {}, &start);
    EXPECT_GE(newton.newton_iterations, 2);  // the first step is ~2e-3 rad, the second not final
    EXPECT_LE(newton.newton_iterations, 4);
    EXPECT_NEAR(newton.pitch_common_rad, sweeps.pitch_common_rad, 1e-8);
    EXPECT_NEAR(newton.yaw_common_rad, sweeps.yaw_common_rad, 1e-8);
    EXPECT_NEAR(newton.roll_differential_rad, sweeps.roll_differential_rad, 1e-8);
    const double residual =
        (actual_moment(e, st.pressure_psf, cg, newton) - st.moment).norm() / st.moment.norm();
    const double sweeps_residual =
        (actual_moment(e, st.pressure_psf, cg, sweeps) - st.moment).norm() / st.moment.norm();
    EXPECT_LT(residual, 1e-11);
    EXPECT_LE(residual, sweeps_residual + 1e-15);
  }
}

TEST(GimbalModel, NewtonsCarryToANewMomentSavesTheFirstStep) {
  // A solve's next_start carries its angles to the next moment by the inverse Jacobian: one
  // minor cycle's change of the command (~1 %) then converges in one iteration where the bare
  // angles need two, to the same angles (the sweeps' within 1e-8) and a moment exact to 1e-11.
  const Configuration& c = builtin().mated;
  const Eigen::Vector3d cg = c.mass.at(120000).cg_ft;
  const std::vector<double> t = thrusts(c.engines, 1000);
  const Eigen::Vector3d m0(3e6, -2e7, 3e7), m1(3.03e6, -2.02e7, 3.01e7);
  const GimbalAngles rough{0, 0, 0};
  const GimbalSolution first = solve_gimbals(c.engines, t, cg, m0, {}, &rough);
  ASSERT_GE(first.newton_iterations, 1);
  EXPECT_EQ(first.next_start.moment_ftlbf, m0);
  EXPECT_GT(first.next_start.angles_per_moment.norm(), 0);
  GimbalAngles bare = first.next_start;
  bare.angles_per_moment.setZero();
  const GimbalSolution carried = solve_gimbals(c.engines, t, cg, m1, {}, &first.next_start);
  const GimbalSolution uncarried = solve_gimbals(c.engines, t, cg, m1, {}, &bare);
  const GimbalSolution sweeps = solve_gimbals(c.engines, t, cg, m1);
  EXPECT_EQ(carried.newton_iterations, 1);
  EXPECT_EQ(uncarried.newton_iterations, 2);
  for (const GimbalSolution* g : {&carried, &uncarried}) {
    EXPECT_NEAR(g->pitch_common_rad, sweeps.pitch_common_rad, 1e-8);
    EXPECT_NEAR(g->yaw_common_rad, sweeps.yaw_common_rad, 1e-8);
    EXPECT_NEAR(g->roll_differential_rad, sweeps.roll_differential_rad, 1e-8);
  }
  EXPECT_LT((actual_moment(c.engines, 1000, cg, carried) - m1).norm(), 1e-11 * m1.norm());
  // The sweeps' answer carries nothing: no Jacobian was formed.
  EXPECT_EQ(sweeps.next_start.angles_per_moment, Eigen::Matrix3d::Zero());
  EXPECT_EQ(sweeps.next_start.pitch_rad, sweeps.pitch_common_rad);
}

TEST(GimbalModel, NewtonFallsBackWhereTheMomentCannotBeReached) {
  // No exact solution: Newton cannot converge, and the sweeps' clamped answer and flags stand.
  const Configuration& c = builtin().orbiter;
  const Eigen::Vector3d cg = c.mass.at(30000).cg_ft;
  const std::vector<double> t = thrusts(c.engines, 0.0);
  const Eigen::Vector3d cmd(0, 2 * (t[0] + t[1]) * cg.x(), 0);
  const GimbalAngles start{-0.5, 0, 0};
  const GimbalSolution with = solve_gimbals(c.engines, t, cg, cmd, {}, &start);
  const GimbalSolution without = solve_gimbals(c.engines, t, cg, cmd);
  EXPECT_EQ(with.newton_iterations, 0);
  EXPECT_TRUE(with.moment_unreachable[1]);
  EXPECT_EQ(with.pitch_common_rad, without.pitch_common_rad);
  EXPECT_EQ(with.pitch_rad, without.pitch_rad);
}

TEST(GimbalModel, TheSeedPassAndTheYawFactorIgnoreTheStart) {
  // Both ask for the sweeps' own answer (not the exact solution): a start changes nothing.
  const Configuration& c = builtin().orbiter;
  const Eigen::Vector3d cg = c.mass.at(30000).cg_ft;
  const std::vector<double> t = thrusts(c.engines, 0.0);
  const Eigen::Vector3d cmd(4e5, 6e6, -6e6);
  const GimbalAngles start{-0.05, 0.05, 0.01};
  GimbalOptions seed;
  seed.iterations = 1;
  GimbalOptions under;
  under.yaw_factor = 0.95;
  for (const GimbalOptions& o : {seed, under}) {
    const GimbalSolution with = solve_gimbals(c.engines, t, cg, cmd, o, &start);
    EXPECT_EQ(with.newton_iterations, 0);
    EXPECT_EQ(with.yaw_rad, solve_gimbals(c.engines, t, cg, cmd, o).yaw_rad);
  }
}

TEST(GimbalModel, SaturationAtTheGimbalLimitIsReported) {
  const Configuration& c = builtin().orbiter;
  const Eigen::Vector3d cg = c.mass.at(30000).cg_ft;
  const std::vector<double> t = thrusts(c.engines, 0.0);
  const double lim = c.engines.gimbal_limit_rad;
  ASSERT_NEAR(lim, 10 * kDegToRad, 1e-12);
  // Pitch: 2 T X_CG sin 15 deg needs a 15 deg gimbal (A ~ 0): clamped at -10 deg.
  const double b = (t[0] + t[1]) * (cg.x());
  GimbalSolution g = solve_gimbals(c.engines, t, cg, Eigen::Vector3d(0, b * std::sin(0.26), 0));
  EXPECT_TRUE(g.pitch_saturated);
  EXPECT_FALSE(g.yaw_saturated);
  EXPECT_DOUBLE_EQ(g.pitch_rad[0], -lim);
  EXPECT_DOUBLE_EQ(g.pitch_rad[1], -lim);
  EXPECT_LT(g.pitch_common_rad, -lim);  // the unlimited angle is reported as well
  EXPECT_FALSE(g.moment_unreachable[1]);
  // Yaw beyond the limit.
  g = solve_gimbals(c.engines, t, cg, Eigen::Vector3d(0, 0, b * std::sin(0.3)));
  EXPECT_TRUE(g.yaw_saturated);
  EXPECT_DOUBLE_EQ(std::abs(g.yaw_rad[0]), lim);
  // More moment than the thrust can give at any angle.
  g = solve_gimbals(c.engines, t, cg, Eigen::Vector3d(0, 2 * b, 0));
  EXPECT_TRUE(g.moment_unreachable[1]);
  EXPECT_TRUE(g.pitch_saturated);
  // Small command: no flags.
  g = solve_gimbals(c.engines, t, cg, Eigen::Vector3d(1e4, 1e5, 1e5));
  EXPECT_FALSE(g.pitch_saturated || g.yaw_saturated || g.moment_unreachable[0] ||
               g.moment_unreachable[1] || g.moment_unreachable[2]);
}

TEST(GimbalModel, NoThrustNoAngles) {
  const EngineSet& e = builtin().orbiter.engines;
  const std::array<double, 2> zero = {0, 0};
  const GimbalSolution g =
      solve_gimbals(e, zero, Eigen::Vector3d(80, 0, 0), Eigen::Vector3d(1e5, 1e5, 1e5));
  EXPECT_EQ(g.pitch_rad[0], 0);
  EXPECT_EQ(g.yaw_rad[1], 0);
}

// The lone engine: exactly one of two or more engines with positive thrust, else -1.
TEST(EngineGroups, SumTheFactorsAndPositionsOfEachRollSignGroup) {
  // Booster ring: six engines right (+ in the seed's list), six left; none on the plane.
  const EngineSet& b = builtin().mated.engines;
  std::vector<double> factor(12, 1.0);
  factor[2] = 0.5;  // engine 3, right
  const EngineGroups g = engine_groups(b, factor);
  ASSERT_EQ(g.count, 12);
  EXPECT_EQ(g.group[0], 2);
  EXPECT_EQ(g.group[1], 0);
  EXPECT_EQ(g.present, 0b101u);
  EXPECT_DOUBLE_EQ(g.weight[2], 5.5);
  EXPECT_DOUBLE_EQ(g.weight[0], 6.0);
  EXPECT_DOUBLE_EQ(g.weight[1], 0.0);
  EXPECT_DOUBLE_EQ(g.running, 11.5);
  Eigen::Vector3d right = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < 12; ++i)
    if (roll_sign(b.positions_ft[i]) > 0) right += factor[i] * b.positions_ft[i];
  EXPECT_LT((g.weighted_position_ft[2] - right).norm(), 1e-9);
  EXPECT_EQ(g.first[2], 0);
  EXPECT_EQ(g.first[0], 1);
  EXPECT_EQ(g.first[1], -1);
  EXPECT_EQ(g.lone, -1);
  EXPECT_EQ(engine_groups(b).running, 12.0);  // no factors: all 1
  // The orbiter with its first engine out: the second runs alone.
  const EngineSet& o = builtin().orbiter.engines;
  EXPECT_EQ(engine_groups(o, std::vector<double>{0.0, 1.0}).lone, 1);
  EXPECT_EQ(engine_groups(o).lone, -1);
}

TEST(EngineGroups, GroupedSolveMatchesThePerEngineSolve) {
  // The same angles (to rounding) whether the thrust-weighted arms are summed per engine or come
  // from the groups, with an engine out and a lateral CG; Newton from a start and the sweeps.
  const Configuration& c = builtin().mated;
  Eigen::Vector3d cg = c.mass.at(120000).cg_ft;
  cg.y() = 0.4;
  const double per_engine = engine_thrust_lbf(c.engines, 1000);
  std::vector<double> factor(12, 1.0);
  factor[4] = 0;
  std::vector<double> t(12);
  for (std::size_t i = 0; i < 12; ++i) t[i] = per_engine * factor[i];
  const EngineGroups groups = engine_groups(c.engines, factor);
  const Eigen::Vector3d m(3e6, -2e7, 3e7);
  const GimbalSolution a = solve_gimbals(c.engines, t, cg, m);
  const GimbalSolution b = solve_gimbals(c.engines, groups, per_engine, cg, m);
  const GimbalAngles start{a.pitch_common_rad + 2e-3, a.yaw_common_rad, a.roll_differential_rad};
  const GimbalSolution n = solve_gimbals(c.engines, groups, per_engine, cg, m, {}, &start);
  EXPECT_GE(n.newton_iterations, 1);
  for (const GimbalSolution* g : {&b, &n}) {
    EXPECT_NEAR(g->pitch_common_rad, a.pitch_common_rad, 1e-8);
    EXPECT_NEAR(g->yaw_common_rad, a.yaw_common_rad, 1e-8);
    EXPECT_NEAR(g->roll_differential_rad, a.roll_differential_rad, 1e-8);
    for (std::size_t i = 0; i < 12; ++i) EXPECT_NEAR(g->pitch_rad[i], a.pitch_rad[i], 1e-8);
  }
  // The moment it gives, per engine through propulsion, is the commanded one.
  const Eigen::Vector3d got = actual_moment(c.engines, 1000, cg, n, 4);
  EXPECT_LT((got - m).norm(), 1e-9 * m.norm());
}

TEST(LoneRunningEngine, OnlyWhenExactlyOneOfSeveralRuns) {
  const double nan = std::nan("");
  EXPECT_EQ(lone_running_engine(std::vector<double>{}), -1);
  EXPECT_EQ(lone_running_engine(std::vector<double>{5e5}), -1);  // a single engine is no engine out
  EXPECT_EQ(lone_running_engine(std::vector<double>{0, 0}), -1);
  EXPECT_EQ(lone_running_engine(std::vector<double>{0, 4e5}), 1);
  EXPECT_EQ(lone_running_engine(std::vector<double>{4e5, 0, 0}), 0);
  EXPECT_EQ(lone_running_engine(std::vector<double>{0, 4e5, 3e5}), -1);
  EXPECT_EQ(lone_running_engine(std::vector<double>{nan, 4e5, -1}), 1);  // NaN, negative: off
  EXPECT_EQ(lone_running_engine(std::vector<double>(12, 3e5)), -1);
}

}  // namespace
}  // namespace lass
