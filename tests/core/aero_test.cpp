// AERO (5.5.1, 5.5.2), COEF (5.5.3), COEFO (5.5.4).
#include "core/aero.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "core/constants.h"

namespace lass {
namespace {

constexpr double kR = 20925646.0;     // a position on the earth's surface, ft
const Eigen::Vector3d kUp(kR, 0, 0);  // platform X up at the vehicle in these tests

// Rows {0, 10, 20, 60} deg, columns Mach {0.5, 2}; rows extended linearly (as the vehicle loader
// builds them), columns as given.
Table2D alpha_mach(std::vector<double> v, Extrapolation mach_ex = Extrapolation::kHold) {
  return Table2D({0, 10, 20, 60}, {0.5, 2.0}, std::move(v), Extrapolation::kLinear, mach_ex);
}

// Tables with closed forms: CZ = -0.05 alpha - 0.1 M, Cm = -0.01 alpha, CX = -0.5 and constant
// lateral and damping derivatives.
AeroTables test_tables(AlphaRule rule = AlphaRule::kLinear) {
  AeroTables t;
  t.reference.area_ft2 = 1000;
  t.reference.chord_ft = 20;
  t.reference.span_ft = 80;
  t.reference.moment_ref_ft = Eigen::Vector3d(40, 0, 0);
  t.alpha_rule = rule;
  t.cx = Table2D::constant(-0.5);
  t.cz = alpha_mach({-0.05, -0.2, -0.55, -0.7, -1.05, -1.2, -3.05, -3.2});
  t.cm = alpha_mach({0, 0, -0.1, -0.1, -0.2, -0.2, -0.6, -0.6});
  t.cy_beta = Table2D::constant(-0.02);
  t.cl_beta = Table2D::constant(-0.001);
  t.cn_beta = Table2D::constant(0.003);
  t.clp = Table2D::constant(-0.4);
  t.clr = Table2D::constant(0.1);
  t.cnp = Table2D::constant(-0.05);
  t.cnr = Table2D::constant(-0.3);
  t.cmq = Table2D::constant(-2.0);
  return t;
}

MassPoint cg_at(const Eigen::Vector3d& cg) {
  MassPoint m;
  m.cg_ft = cg;
  return m;
}

// rho = 0.002 slug/ft^3, a = 1000 ft/s: V = 1000 ft/s gives Mach 1 and q = 1000 psf.
AtmosphereSample simple_air() {
  return {500.0, 0.002, 1000.0, 0.002 / kSeaLevelDensitySlugFt3};
}

// Body pitched theta nose-up above the platform's horizontal Z axis (X up, Y right):
// x_b = cos(t) Z + sin(t) X, y_b = Y, z_b = sin(t) Z - cos(t) X. Rows: body axes in platform.
Eigen::Matrix3d pitched_up(double theta) {
  Eigen::Matrix3d c;
  c << std::sin(theta), 0, std::cos(theta), 0, 1, 0, -std::cos(theta), 0, std::sin(theta);
  return c;
}

// Body yawed psi nose-left of the horizontal Z axis: x_b = cos(p) Z - sin(p) Y, y_b = cos(p) Y +
// sin(p) Z, z_b = -X.
Eigen::Matrix3d yawed_left(double psi) {
  Eigen::Matrix3d c;
  c << 0, -std::sin(psi), std::cos(psi), 0, std::cos(psi), std::sin(psi), -1, 0, 0;
  return c;
}

AeroInput level_flight(const Eigen::Matrix3d& c_bp, double speed) {
  AeroInput in;
  in.position_platform_ft = kUp;
  in.velocity_platform_fps = Eigen::Vector3d(0, 0, speed);
  in.body_from_platform = c_bp;
  return in;
}

TEST(Aero, NoseUpTenDegreesAboveHorizontalWindIsAlphaTen) {
  const AeroTables t = test_tables();
  const AeroOutput o = aero(level_flight(pitched_up(10 * kDegToRad), 1000), simple_air(), t,
                            cg_at(t.reference.moment_ref_ft));
  EXPECT_NEAR(o.alpha_rad * kRadToDeg, 10.0, 1e-12);
  EXPECT_NEAR(o.beta_rad, 0.0, 1e-15);
  EXPECT_NEAR(o.airspeed_fps, 1000, 1e-9);
  EXPECT_NEAR(o.air_velocity_body_fps.x(), 1000 * std::cos(10 * kDegToRad), 1e-9);
  EXPECT_NEAR(o.air_velocity_body_fps.z(), 1000 * std::sin(10 * kDegToRad), 1e-9);
  EXPECT_NEAR(o.mach, 1.0, 1e-12);
  EXPECT_NEAR(o.q_psf, 1000.0, 1e-9);
  // CZ(10 deg, Mach 1) = -0.5 - 0.1 = -0.6; F = qS C = 1e6 C.
  EXPECT_NEAR(o.coefficients.cz, -0.6, 1e-12);
  EXPECT_NEAR(o.force_body_lbf.z(), -6e5, 1e-6);
  EXPECT_NEAR(o.force_body_lbf.x(), -5e5, 1e-6);
  // Cm(10) = -0.1; M2 = qS Cm c = 1e6 * -0.1 * 20 (CG at the reference point).
  EXPECT_NEAR(o.moment_body_ftlbf.y(), -2e6, 1e-6);
}

TEST(Aero, NoseLeftOfTheWindIsPositiveSideslipLinearFarOutside) {
  const AeroTables t = test_tables();
  const AeroOutput o = aero(level_flight(yawed_left(40 * kDegToRad), 1000), simple_air(), t,
                            cg_at(t.reference.moment_ref_ft));
  EXPECT_NEAR(o.beta_rad * kRadToDeg, 40.0, 1e-12);  // wind from the right
  EXPECT_NEAR(o.alpha_rad, 0.0, 1e-15);
  // Linear in beta (4.0 item 13): CY = -0.02 * 40, Cl = -0.001 * 40, Cn = 0.003 * 40.
  EXPECT_NEAR(o.coefficients.cy, -0.8, 1e-12);
  EXPECT_NEAR(o.force_body_lbf.y(), -8e5, 1e-6);
  EXPECT_NEAR(o.moment_body_ftlbf.x(), 1e6 * -0.04 * 80, 1e-6);
  EXPECT_NEAR(o.moment_body_ftlbf.z(), 1e6 * 0.12 * 80, 1e-6);
  const AeroCoefficients c5 = aero_coefficients(t, 0, 5, 1, Eigen::Vector3d::Zero(), 1000);
  const AeroCoefficients c80 = aero_coefficients(t, 0, 80, 1, Eigen::Vector3d::Zero(), 1000);
  EXPECT_NEAR(c80.cy, 16 * c5.cy, 1e-12);
  EXPECT_NEAR(c80.cn, 16 * c5.cn, 1e-12);
}

TEST(Aero, BetaIsAsinOfSideVelocityAtAnyAttitude) {
  const AeroTables t = test_tables();
  AeroInput in;
  in.position_platform_ft = kUp;
  in.velocity_platform_fps = Eigen::Vector3d(-800, 300, -200);  // body = platform axes
  AeroOutput o = aero(in, simple_air(), t, MassPoint{});
  EXPECT_NEAR(o.alpha_rad, std::atan2(-200.0, -800.0), 1e-12);  // about -166 deg
  EXPECT_NEAR(o.beta_rad, std::asin(300 / std::sqrt(800.0 * 800 + 300 * 300 + 200 * 200)), 1e-12);
  in.velocity_platform_fps = Eigen::Vector3d(0, 100, 500);  // alpha = 90 deg: seed form is 0/0
  o = aero(in, simple_air(), t, MassPoint{});
  EXPECT_NEAR(o.alpha_rad * kRadToDeg, 90.0, 1e-12);
  EXPECT_NEAR(o.beta_rad, std::atan(100.0 / 500.0), 1e-12);
}

TEST(Aero, SideslipZeroedOnlyBelowThreeFtPerSecondAndTinySideVelocity) {
  const AeroTables t = test_tables();
  AeroInput in;
  in.position_platform_ft = kUp;
  in.velocity_platform_fps = Eigen::Vector3d(2, 0.005, 0);
  EXPECT_DOUBLE_EQ(aero(in, simple_air(), t, MassPoint{}).beta_rad, 0.0);
  in.velocity_platform_fps = Eigen::Vector3d(2, 0.5, 0);
  EXPECT_NEAR(aero(in, simple_air(), t, MassPoint{}).beta_rad, std::atan2(0.5, 2.0), 1e-12);
  in.velocity_platform_fps = Eigen::Vector3d(5, 0.005, 0);
  EXPECT_NEAR(aero(in, simple_air(), t, MassPoint{}).beta_rad, std::atan2(0.005, 5.0), 1e-12);
}

TEST(Aero, MachAndDynamicPressureAtSeaLevel) {
  // Sea level of 5.5.2: rho = 2.376885e-3 slug/ft^3, a = 1116.45 ft/s. At V = a:
  // Mach 1, q = 0.5 * 2.376885e-3 * 1116.45^2 = 1481.3468 psf.
  const AeroTables t = test_tables();
  const AtmosphereSample sl{kSeaLevelPressurePsf, kSeaLevelDensitySlugFt3, kSeaLevelSpeedOfSoundFps,
                            1.0};
  const AeroOutput o =
      aero(level_flight(pitched_up(0), kSeaLevelSpeedOfSoundFps), sl, t, MassPoint{});
  EXPECT_NEAR(o.mach, 1.0, 1e-12);
  EXPECT_NEAR(o.q_psf, 1481.3468, 1e-4);
  EXPECT_DOUBLE_EQ(o.pressure_psf, kSeaLevelPressurePsf);
}

TEST(Aero, InertialFlightPathAngle) {
  const AeroTables t = test_tables();
  AeroInput in;
  in.position_platform_ft = kUp;
  in.velocity_platform_fps = Eigen::Vector3d(500, 0, 500 * std::sqrt(3.0));
  AeroOutput o = aero(in, simple_air(), t, MassPoint{});
  EXPECT_NEAR(o.altitude_rate_fps(), 500, 1e-9);
  EXPECT_NEAR(o.thrust_plane_rates().downrange_fps, 866.0254038, 1e-6);
  EXPECT_NEAR(o.flight_path_angle_rad() * kRadToDeg, 30.0, 1e-9);
  // A cross-range component is part of the horizontal (downrange) speed in the thrust plane.
  in.velocity_platform_fps = Eigen::Vector3d(500, 300, 800);
  o = aero(in, simple_air(), t, MassPoint{});
  EXPECT_NEAR(o.thrust_plane_rates().downrange_fps, std::hypot(300.0, 800.0), 1e-9);
  EXPECT_NEAR(o.flight_path_angle_rad(), std::atan2(500.0, std::hypot(300.0, 800.0)), 1e-12);
  // Straight up, and at rest: defined, not NaN.
  in.velocity_platform_fps = Eigen::Vector3d(100, 0, 0);
  o = aero(in, simple_air(), t, MassPoint{});
  EXPECT_NEAR(o.flight_path_angle_rad() * kRadToDeg, 90.0, 1e-9);
  in.velocity_platform_fps = Eigen::Vector3d::Zero();
  o = aero(in, simple_air(), t, MassPoint{});
  EXPECT_DOUBLE_EQ(o.flight_path_angle_rad(), 0.0);
  EXPECT_FALSE(std::isnan(o.force_body_lbf.norm()) || std::isnan(o.moment_body_ftlbf.norm()));
}

TEST(Aero, RelativeFlightPathAngleRemovesEarthRotation) {
  // Earth rate 7.2921159e-5 rad/s about -Y, so W x R points along +Z (east, downrange) with
  // |W x R| = 7.2921159e-5 * 20925646 = 1525.922 ft/s. V_P = (1000, 0, 3000):
  // gamma = atan(1000 / 3000) = 18.4349 deg, gamma_R = atan(1000 / 1474.078) = 34.1526 deg.
  const AeroTables t = test_tables();
  AeroInput in;
  in.position_platform_ft = kUp;
  in.velocity_platform_fps = Eigen::Vector3d(1000, 0, 3000);
  in.earth_rate_platform_rad_s = Eigen::Vector3d(0, -7.2921159e-5, 0);
  const AeroOutput o = aero(in, simple_air(), t, MassPoint{});
  EXPECT_NEAR(o.flight_path_angle_rad() * kRadToDeg, 18.434949, 1e-6);
  EXPECT_NEAR(o.flight_path_angle_rel_rad() * kRadToDeg, 34.152589, 1e-6);
  EXPECT_NEAR(o.air_velocity_platform_fps.z(), 3000 - 1525.922359, 1e-6);
  EXPECT_NEAR(o.air_velocity_platform_fps.x(), 1000, 1e-9);
}

TEST(Aero, MomentTransferForCgOffset) {
  // CX = -0.5, CZ = -0.3, Cm = 0.01, no side force; S = 100, c = 10, b = 20; qS = 1e5.
  // D = CG - REF = (2, 1, 0.5):
  //   M1 = qS [CZ * -D2]             = 1e5 * 0.3                 =  30000
  //   M2 = qS [Cm c + CZ D1 - CX D3] = 1e5 (0.1 - 0.6 + 0.25)    = -25000 (lift behind CG: nose
  //   down) M3 = qS [CX D2]                = 1e5 * -0.5                = -50000
  AeroTables t;
  t.reference = {100, 10, 20, Eigen::Vector3d(40, 0, 0)};
  t.cx = Table2D::constant(-0.5);
  t.cz = Table2D::constant(-0.3);
  t.cm = Table2D::constant(0.01);
  const AeroInput in = level_flight(pitched_up(0), 1000);
  const AeroOutput o = aero(in, simple_air(), t, cg_at(Eigen::Vector3d(42, 1, 0.5)));
  EXPECT_NEAR(o.moment_body_ftlbf.x(), 30000, 1e-6);
  EXPECT_NEAR(o.moment_body_ftlbf.y(), -25000, 1e-6);
  EXPECT_NEAR(o.moment_body_ftlbf.z(), -50000, 1e-6);
  // Same as M_REF + (REF - CG) x F.
  const Eigen::Vector3d d(2, 1, 0.5);
  const Eigen::Vector3d transfer = Eigen::Vector3d(0, 1e4, 0) - d.cross(o.force_body_lbf);
  EXPECT_NEAR((o.moment_body_ftlbf - transfer).norm(), 0.0, 1e-6);
  // Empty tables (cy_beta, damping) read as zero.
  EXPECT_DOUBLE_EQ(o.coefficients.cy, 0.0);
}

TEST(Aero, SeedSpacecraftAlphaRules) {
  const AeroTables t = test_tables(AlphaRule::kSeedSpacecraft);
  const Eigen::Vector3d no_rates = Eigen::Vector3d::Zero();
  const AeroCoefficients c10 = aero_coefficients(t, 10, 0, 1, no_rates, 1000);
  const AeroCoefficients cm10 = aero_coefficients(t, -10, 0, 1, no_rates, 1000);
  EXPECT_NEAR(c10.cz, -0.6, 1e-12);
  EXPECT_DOUBLE_EQ(cm10.cz, c10.cz);  // |alpha|, no sign change (item 12)
  EXPECT_DOUBLE_EQ(cm10.cm, c10.cm);
  // 60 < alpha <= 90: the 60 deg values, CZ(60, Mach 1) = -3.05 - 0.05 = -3.1.
  const AeroCoefficients c75 = aero_coefficients(t, 75, 0, 1, no_rates, 1000);
  EXPECT_NEAR(c75.cz, -3.1, 1e-12);
  EXPECT_DOUBLE_EQ(c75.lookup_alpha_deg, 60.0);
  EXPECT_TRUE(c75.extended);
  EXPECT_FALSE(c10.extended);
  EXPECT_NEAR(aero_coefficients(t, 90, 0, 1, no_rates, 1000).cz, -3.1, 1e-12);
  EXPECT_NEAR(aero_coefficients(t, -75, 0, 1, no_rates, 1000).cz, -3.1, 1e-12);
  // alpha > 90: everything zero, including sideslip and damping terms (the seed's rule, kept
  // selectable; the built-in data uses spacecraft_envelope, tests/core/aero_envelope_test.cpp).
  const Eigen::Vector3d rates(0.1, 0.1, 0.1);
  for (double a : {95.0, -95.0, 170.0}) {
    const AeroCoefficients c = aero_coefficients(t, a, 10, 1, rates, 1000);
    EXPECT_TRUE(c.extended) << a;
    EXPECT_EQ(c.cx, 0.0);
    EXPECT_EQ(c.cy, 0.0);
    EXPECT_EQ(c.cz, 0.0);
    EXPECT_EQ(c.cl, 0.0);
    EXPECT_EQ(c.cm, 0.0);
    EXPECT_EQ(c.cn, 0.0);
  }
  // Through AERO: body X axis 95 deg from the wind.
  AeroInput in;
  in.position_platform_ft = kUp;
  in.velocity_platform_fps =
      1000 * Eigen::Vector3d(std::cos(95 * kDegToRad), 0, std::sin(95 * kDegToRad));
  const AeroOutput o = aero(in, simple_air(), t, MassPoint{});
  EXPECT_NEAR(o.alpha_rad * kRadToDeg, 95, 1e-9);
  EXPECT_DOUBLE_EQ(o.force_body_lbf.norm(), 0.0);
  EXPECT_DOUBLE_EQ(o.moment_body_ftlbf.norm(), 0.0);
}

TEST(Aero, MatedLinearAlphaRuleExtendsTheTable) {
  const AeroTables t = test_tables(AlphaRule::kLinear);
  const Eigen::Vector3d no_rates = Eigen::Vector3d::Zero();
  // CZ = -0.05 alpha - 0.1 M at Mach 1: alpha -10 -> 0.4; alpha 75 -> -3.85.
  EXPECT_NEAR(aero_coefficients(t, -10, 0, 1, no_rates, 1000).cz, 0.4, 1e-12);
  EXPECT_NEAR(aero_coefficients(t, 75, 0, 1, no_rates, 1000).cz, -3.85, 1e-12);
  EXPECT_NEAR(aero_coefficients(t, 95, 0, 1, no_rates, 1000).cz, -4.85, 1e-12);
  EXPECT_FALSE(aero_coefficients(t, 95, 0, 1, no_rates, 1000).extended);
}

TEST(Aero, MachHeldAtTableEndsWhateverTheTableExtrapolation) {
  AeroTables t = test_tables();
  t.cz = alpha_mach({-0.05, -0.2, -0.55, -0.7, -1.05, -1.2, -3.05, -3.2}, Extrapolation::kLinear);
  const Eigen::Vector3d no_rates = Eigen::Vector3d::Zero();
  EXPECT_NEAR(aero_coefficients(t, 10, 0, 5.0, no_rates, 1000).cz, -0.7, 1e-12);   // Mach 2 value
  EXPECT_NEAR(aero_coefficients(t, 10, 0, 0.1, no_rates, 1000).cz, -0.55, 1e-12);  // Mach 0.5
}

TEST(Aero, RateDampingOpposesTheRates) {
  // V = 500 ft/s, rho = 0.002: q = 250 psf, qS = 2.5e5. p = 0.1 rad/s, b = 80 ft:
  // p b / 2V = 0.008; Cl = clp * 0.008 = -0.0032, M1 = 2.5e5 * -0.0032 * 80 = -64000.
  // q = 0.05 rad/s, c = 20 ft: q c / 2V = 0.001; Cm = -2 * 0.001, M2 = 2.5e5 * -0.002 * 20.
  const AeroTables t = test_tables();
  AeroInput in = level_flight(pitched_up(0), 500);
  in.body_rates_rad_s = Eigen::Vector3d(0.1, 0.0, 0.0);
  AeroOutput o = aero(in, simple_air(), t, cg_at(t.reference.moment_ref_ft));
  EXPECT_NEAR(o.moment_body_ftlbf.x(), -64000, 1e-6);
  EXPECT_NEAR(o.moment_body_ftlbf.z(), 2.5e5 * (-0.05 * 0.008) * 80, 1e-6);  // cnp p-hat
  in.body_rates_rad_s = Eigen::Vector3d(0.0, 0.05, 0.0);
  o = aero(in, simple_air(), t, cg_at(t.reference.moment_ref_ft));
  EXPECT_NEAR(o.moment_body_ftlbf.y(), -10000, 1e-6);
  in.body_rates_rad_s = Eigen::Vector3d(0.0, 0.0, 0.1);  // yaw rate: Cn = cnr r-hat < 0
  o = aero(in, simple_air(), t, cg_at(t.reference.moment_ref_ft));
  EXPECT_NEAR(o.moment_body_ftlbf.z(), 2.5e5 * (-0.3 * 0.008) * 80, 1e-6);
  // Below 1 ft/s the rate terms vanish.
  const AeroCoefficients slow = aero_coefficients(t, 0, 0, 0, Eigen::Vector3d(1, 1, 1), 0.5);
  EXPECT_EQ(slow.cl, 0.0);
  EXPECT_EQ(slow.cn, 0.0);
  EXPECT_EQ(slow.cm, 0.0);
}

TEST(Aero, StagnationHeatingRate) {
  // Detra-Kemp-Riddell, 1 ft nose: 17600 sqrt(rho/rho_SL) (V/26000)^3.15 BTU/ft^2/s.
  EXPECT_NEAR(heating_rate_btu_ft2_s(1e-4, 26000), 176.0, 1e-9);
  EXPECT_NEAR(heating_rate_btu_ft2_s(1e-4, 13000), 19.827510, 1e-6);  // 176 * 2^-3.15
  EXPECT_DOUBLE_EQ(heating_rate_btu_ft2_s(1.0, 9.9), 0.0);
  const AeroTables t = test_tables();
  const AtmosphereSample air{1.0, 1e-4 * kSeaLevelDensitySlugFt3, 1000, 1e-4};
  const AeroOutput o = aero(level_flight(pitched_up(0), 13000), air, t, MassPoint{});
  EXPECT_NEAR(o.heating_btu_ft2_s(), 19.827510, 1e-6);
}

// track_peaks skips the power where this bound is below every peak and limit it watches: it must
// never be below the rate, also where it is tightest (V = 26000 ft/s, x = 1), and must be a
// usable bound (within 4 % of the rate there).
TEST(Aero, HeatingBoundIsNeverBelowTheRate) {
  int tight = 0;
  for (double ratio : {0.0, 1e-9, 2.6e-4, 0.011, 1.0, 1.3}) {
    for (double v = 0; v <= 40000; v += 7.3) {
      const double rate = heating_rate_btu_ft2_s(ratio, v);
      const double bound = heating_rate_bound_btu_ft2_s(ratio, v);
      ASSERT_GE(bound, rate) << "density ratio " << ratio << ", " << v << " ft/s";
    }
    for (double v = 26000 - 1e-6; v <= 26000 + 1e-6; v += 1e-8) {
      const double rate = heating_rate_btu_ft2_s(ratio, v);
      const double bound = heating_rate_bound_btu_ft2_s(ratio, v);
      ASSERT_GE(bound, rate) << "density ratio " << ratio << ", " << v << " ft/s";
      if (rate > 0 && bound <= rate * (1 + 2e-9)) ++tight;
    }
  }
  EXPECT_GT(tight, 0) << "the bound reaches the rate where the two forms meet";
  EXPECT_LT(heating_rate_bound_btu_ft2_s(1e-4, 24000), 1.04 * heating_rate_btu_ft2_s(1e-4, 24000));
}

// The thrust-plane rates are formed when read from what AERO passes through: the same as the
// frame of 5.5.2 written out.
TEST(Aero, ThrustPlaneRatesFromThePassedThroughState) {
  const AeroTables t = test_tables();
  const AtmosphereSample air{1.0, 1e-4 * kSeaLevelDensitySlugFt3, 1000, 1e-4};
  AeroInput in = level_flight(pitched_up(0), 13000);
  in.velocity_platform_fps = Eigen::Vector3d(500, 300, 800);
  const AeroOutput o = aero(in, air, t, MassPoint{});
  const Eigen::Vector3d& r = in.position_platform_ft;
  const Eigen::Vector3d u_x = r.normalized();
  const Eigen::Vector3d u_z = u_x.cross(in.velocity_platform_fps.cross(r).normalized());
  const ThrustPlaneRates rates = o.thrust_plane_rates();
  EXPECT_NEAR(rates.altitude_fps, in.velocity_platform_fps.dot(u_x), 1e-9);
  EXPECT_NEAR(rates.downrange_fps, in.velocity_platform_fps.dot(u_z), 1e-9);
  EXPECT_NEAR(rates.air_altitude_fps, o.air_velocity_platform_fps.dot(u_x), 1e-9);
  EXPECT_NEAR(rates.air_downrange_fps, o.air_velocity_platform_fps.dot(u_z), 1e-9);
  EXPECT_EQ(o.altitude_rate_fps(), rates.altitude_fps);
  EXPECT_EQ(o.flight_path_angle_rel_rad(), rates.flight_path_angle_rel_rad());
}

}  // namespace
}  // namespace lass
