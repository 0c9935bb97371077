// ATMOS3 (seed 5.5.5, U.S. Standard Atmosphere 1962) and the U.S. Standard Atmosphere 1976 against
// published table values. Tolerances are relative and justified next to each table.
#include "core/atmosphere.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "core/atmosphere_1976.h"
#include "core/constants.h"

namespace lass {
namespace {

constexpr double kR0 = 6356766.0;                 // r0 of both standards, m
constexpr double kP0Pa = 101325.0;                // sea-level pressure of both standards
constexpr double kRho0 = 1.2250;                  // sea-level density, kg/m^3
constexpr double kT0 = 288.15;                    // K
constexpr double kPsfPerPa = 1.0 / 47.880258980;  // lbf/ft^2 per N/m^2

// Geometric altitude (m) of geopotential altitude H (m'): Z = r0 H / (r0 - H).
double geometric_of(double h) {
  return kR0 * h / (kR0 - h);
}

double rel(double actual, double expected) {
  return std::abs(actual / expected - 1.0);
}

struct TableRow {
  double z_m;  // geometric altitude
  double t_K;  // kinetic temperature
  double p_Pa;
  double rho_kg_m3;
};

// U.S. Standard Atmosphere 1962 at its layer bases: T (kinetic), p and rho as tabulated by the
// standard, reproduced in the docstring of poliastro's coesa62.py ("U.S. Standard Atmosphere"
// table of Z, H, T, p (mbar), rho; pressures converted here from mbar to Pa). Below 90 km the bases
// are geopotential (11, 20, 32, 47, 52, 61, 79 km'), converted to geometric altitude.
// Each base value checks the integration across the layer below it, so the rows span every layer.
const std::array<TableRow, 21> k1962Bases = {{
    {geometric_of(11000), 216.65, 22632.0, 3.6392e-1},
    {geometric_of(20000), 216.65, 5474.9, 8.8035e-2},
    {geometric_of(32000), 228.65, 868.014, 1.3225e-2},
    {geometric_of(47000), 270.65, 110.9050, 1.4275e-3},
    {geometric_of(52000), 270.65, 59.0005, 7.5943e-4},
    {geometric_of(61000), 252.65, 18.2099, 2.5109e-4},
    {geometric_of(79000), 180.65, 1.0377, 2.001e-5},
    {90e3, 180.65, 1.6438e-1, 3.170e-6},
    {100e3, 210.02, 3.0075e-2, 4.974e-7},
    {110e3, 257.00, 7.3544e-3, 9.829e-8},
    {120e3, 349.49, 2.5217e-3, 2.436e-8},
    {150e3, 892.79, 5.0617e-4, 1.836e-9},
    {160e3, 1022.23, 3.6943e-4, 1.159e-9},
    {170e3, 1105.51, 2.7926e-4, 8.036e-10},
    {190e3, 1205.50, 1.6852e-4, 4.347e-10},
    {230e3, 1321.70, 6.9604e-5, 1.564e-10},
    {300e3, 1432.11, 1.8838e-5, 3.585e-11},
    {400e3, 1487.38, 4.0304e-6, 6.498e-12},
    {500e3, 1499.22, 1.0957e-6, 1.577e-12},
    {600e3, 1506.13, 3.4502e-7, 4.640e-13},
    {700e3, 1507.61, 1.1918e-7, 1.537e-13},
}};

// Below 51 km' the 1962 and 1976 standards are the same atmosphere, so the 1976 standard's Table I
// (geometric altitude; rows as reproduced at launchloop.com/AtmosphereTable) checks inside the
// first layer, where no base value does.
const std::array<TableRow, 3> kFirstLayer = {{
    {1000.0, 281.651, 8.9876e4, 1.1117},
    {3000.0, 268.659, 7.0121e4, 9.0925e-1},
    {5000.0, 255.676, 5.4048e4, 7.3643e-1},
}};

Atmos3Options no_limits() {
  return Atmos3Options{.lass_limits = false};
}

// Tolerances, 1962. The tables print 4-5 significant figures (rounding up to 0.0125 % for
// "2.001e-5", 0.005 % for five figures). Below 90 km our closed forms reproduce them to 0.01 %:
// 0.02 % allows the rounding. Above 90 km the 1962 tables were integrated with the computing of
// 1962; their pressure and density drift from the exact integral of the defining TM profile by up
// to 0.06 % at 700 km, so 0.1 %. Kinetic temperature T = TM M / M0 with M from XGB, four-figure
// values: 0.02 %.
constexpr double kTolLowPD = 2e-4, kTolHighPD = 1e-3, kTolT = 2e-4;

TEST(Atmos3, MatchesPublished1962TablesAtEveryLayerBase) {
  for (const TableRow& row : k1962Bases) {
    SCOPED_TRACE(row.z_m);
    const AtmosphereRatios r = atmos3(row.z_m, no_limits());
    const double tol = row.z_m > 90.5e3 ? kTolHighPD : kTolLowPD;
    EXPECT_LT(rel(r.pressure * kP0Pa, row.p_Pa), tol);
    EXPECT_LT(rel(r.density * kRho0, row.rho_kg_m3), tol);
    EXPECT_LT(rel(r.temperature * kT0, row.t_K), kTolT);
  }
}

TEST(Atmos3, MatchesPublishedTablesInsideTheFirstLayer) {
  for (const TableRow& row : kFirstLayer) {
    SCOPED_TRACE(row.z_m);
    const AtmosphereRatios r = atmos3(row.z_m);
    EXPECT_LT(rel(r.pressure * kP0Pa, row.p_Pa), kTolLowPD);
    EXPECT_LT(rel(r.density * kRho0, row.rho_kg_m3), kTolLowPD);
    EXPECT_LT(rel(r.temperature * kT0, row.t_K), 1e-5);  // 6-figure temperatures
  }
}

// Density at the geometric bases 90-600 km from a second, independent source: the Apollo RTCC
// density tables (ln(rho_b TM_b), rho in kg/m^3), as carried by Project Apollo - NASSP's
// RTCCSystemParameters.h, which uses the 1962 standard. 0.05 % covers their six decimals of ln
// and the 1962 integration drift above.
TEST(Atmos3, MatchesApolloRtccDensityTableAtGeometricBases) {
  constexpr std::array<double, 13> z_km = {90,  100, 110, 120, 150, 160, 170,
                                           190, 230, 300, 400, 500, 600};
  constexpr std::array<double, 13> ln_rho_tm = {
      -7.465218,  -9.163673,  -10.572165, -11.642415, -13.248066, -13.563008, -13.843007,
      -14.348024, -15.232175, -16.539251, -18.081362, -19.383705, -20.539228};
  for (std::size_t i = 0; i < z_km.size(); ++i) {
    SCOPED_TRACE(z_km[i]);
    const AtmosphereRatios r = atmos3(z_km[i] * 1e3, no_limits());
    const double rho = r.density * kRho0, tm = r.molecular_temperature * kT0;
    EXPECT_NEAR(std::log(rho * tm), ln_rho_tm[i], 5e-4);
  }
}

// NASA/TM-2015-218675 check case 1 (tests/data/nesc, Atmos_01 sim_04, t = 0):
// 30,000 ft on the 1976 atmosphere, identical to 1962 there. Sims 03-06 agree to 2e-5 (sims 01
// and 02 are the outliers the report mentions, 0.1 % off in pressure): 0.01 %.
TEST(Atmos3, MatchesNescCheckCaseAt30000ft) {
  const AtmosphereProperties p = dimensional(atmos3(30000.0 * kMPerFt));
  EXPECT_LT(rel(p.density_slug_ft3, 8.90685451211e-4), 1e-4);
  EXPECT_LT(rel(p.pressure_psf, 629.673709538), 1e-4);
  EXPECT_LT(rel(p.temperature_K * 1.8, 411.838873082), 1e-5);
  EXPECT_LT(rel(p.speed_of_sound_fps, 994.849493459), 1e-5);
}

// 1976 standard Table I at 11 km' (1962 is the same there): speed of sound 295.070 m/s against
// 340.294 m/s at sea level, viscosity 1.4216e-5 against 1.7894e-5 N s/m^2. Five figures: 0.01 %.
TEST(Atmos3, SpeedOfSoundAndSutherlandViscosityAtTropopause) {
  const AtmosphereRatios r = atmos3(geometric_of(11000));
  EXPECT_LT(rel(r.speed_of_sound, 295.070 / 340.294), 1e-4);
  EXPECT_LT(rel(r.viscosity, 1.4216e-5 / 1.7894e-5), 1e-4);
  EXPECT_DOUBLE_EQ(r.molecular_weight, 1.0);
}

TEST(Atmos3, SeaLevelIsUnityAndDimensionalUsesAeroConstants) {
  const AtmosphereRatios r = atmos3(0.0);
  for (double v : {r.pressure, r.density, r.temperature, r.molecular_temperature, r.speed_of_sound,
                   r.gravity, r.molecular_weight, r.viscosity})
    EXPECT_NEAR(v, 1.0, 1e-12);
  const AtmosphereProperties p = dimensional(r);
  EXPECT_NEAR(p.pressure_psf, kSeaLevelPressurePsf, 1e-9);
  EXPECT_NEAR(p.density_slug_ft3, kSeaLevelDensitySlugFt3, 1e-15);
  EXPECT_NEAR(p.speed_of_sound_fps, kSeaLevelSpeedOfSoundFps, 1e-9);
  EXPECT_NEAR(p.temperature_K, kSeaLevelTemperatureK, 1e-9);
  // AERO's 2116.22 psf is 101325 Pa to 2e-6.
  EXPECT_LT(rel(kSeaLevelPressurePsf, kP0Pa * kPsfPerPa), 2e-6);
}

TEST(Atmos3, GravityIsInverseSquareInR0) {
  for (double z : {-5000.0, 0.0, 50e3, 100e3, 400e3}) {
    const double expected = std::pow(kR0 / (kR0 + z), 2);
    EXPECT_NEAR(atmos3(z).gravity, expected, 1e-14) << z;
  }
}

TEST(Atmos3, MolecularWeightFollowsXgbAbove90km) {
  // 1962 tables: M = 28.9644 to 90 km, 28.88 at 100 km, 16.17 at 700 km; linear between bases.
  EXPECT_DOUBLE_EQ(atmos3(80e3).molecular_weight, 1.0);
  EXPECT_NEAR(atmos3(100e3).molecular_weight * 28.9644, 28.88, 1e-9);
  EXPECT_NEAR(atmos3(700e3, no_limits()).molecular_weight * 28.9644, 16.17, 1e-9);
  EXPECT_NEAR(atmos3(95e3).molecular_weight * 28.9644, 0.5 * (28.9644 + 28.88), 1e-9);
  const AtmosphereRatios r = atmos3(250e3);
  EXPECT_NEAR(r.temperature, r.molecular_temperature * r.molecular_weight, 1e-14);
}

// Every output is continuous where the layers change (both kinds of base, and the switch from
// geopotential to geometric layers at 90 km): values 1 mm either side agree to 1e-6.
TEST(Atmos3, ContinuousAtLayerBases) {
  const std::array<double, 9> hb = {0, 11e3, 20e3, 32e3, 47e3, 52e3, 61e3, 79e3, 88743.0};
  const std::array<double, 13> zb = {90e3,  100e3, 110e3, 120e3, 150e3, 160e3, 170e3,
                                     190e3, 230e3, 300e3, 400e3, 500e3, 600e3};
  auto check = [](double z) {
    SCOPED_TRACE(z);
    const AtmosphereRatios a = atmos3(z - 1e-3, no_limits()), b = atmos3(z + 1e-3, no_limits());
    EXPECT_LT(rel(a.pressure, b.pressure), 1e-6);
    EXPECT_LT(rel(a.density, b.density), 1e-6);
    EXPECT_LT(rel(a.temperature, b.temperature), 1e-6);
    EXPECT_LT(rel(a.molecular_temperature, b.molecular_temperature), 1e-6);
    EXPECT_LT(rel(a.speed_of_sound, b.speed_of_sound), 1e-6);
    EXPECT_LT(rel(a.molecular_weight, b.molecular_weight), 1e-6);
    EXPECT_LT(rel(a.viscosity, b.viscosity), 1e-6);
  };
  for (double h : hb) check(geometric_of(h));
  for (double z : zb) check(z);
}

TEST(Atmos3, PressureAndDensityFallMonotonically) {
  AtmosphereRatios prev = atmos3(-5000.0, no_limits());
  for (double z = -4000.0; z <= 700e3; z += 1000.0) {
    const AtmosphereRatios r = atmos3(z, no_limits());
    ASSERT_LT(r.pressure, prev.pressure) << z;
    ASSERT_LT(r.density, prev.density) << z;
    prev = r;
  }
}

// Seed 5.5.5: "All outputs are set to zero above 500,000 meters, except for the speed of sound
// ratio which is set to 0.791785926 above 90,000 meters."
TEST(Atmos3, LassLimitsZeroAbove500kmAndHoldSoundAbove90km) {
  for (double z : {500e3 + 1e-3, 650e3, 700e3, 1e7}) {
    SCOPED_TRACE(z);
    const AtmosphereRatios r = atmos3(z);
    for (double v : {r.pressure, r.density, r.temperature, r.molecular_temperature, r.gravity,
                     r.molecular_weight, r.viscosity})
      EXPECT_EQ(v, 0.0);
    EXPECT_EQ(r.speed_of_sound, 0.791785926);
  }
  for (double z : {90e3 + 1e-3, 120e3, 300e3, 500e3}) {
    SCOPED_TRACE(z);
    const AtmosphereRatios limited = atmos3(z), free = atmos3(z, no_limits());
    EXPECT_EQ(limited.speed_of_sound, 0.791785926);
    EXPECT_GT(limited.pressure, 0.0);
    EXPECT_EQ(limited.pressure, free.pressure);
    EXPECT_EQ(limited.density, free.density);
    EXPECT_NE(free.speed_of_sound, 0.791785926);
  }
  // At 90 km itself the model's own value, sqrt(180.65 / 288.15), 4e-6 from the held constant.
  EXPECT_NEAR(atmos3(90e3).speed_of_sound, std::sqrt(180.65 / 288.15), 1e-12);
  EXPECT_NEAR(atmos3(90e3).speed_of_sound, 0.791785926, 5e-6);
}

TEST(Atmos3, WithoutLimitsSoundFollowsMolecularTemperatureAbove90km) {
  const AtmosphereRatios r = atmos3(300e3, no_limits());
  EXPECT_NEAR(r.speed_of_sound, std::sqrt(1830.65 / 288.15), 1e-12);
}

// The same bits from GCC and Clang (the top-level CMakeLists.txt's -ffp-contract=off): the base
// pressures above 90 km are chained through each layer's integral, whose two terms nearly cancel,
// and a compiler that folded its a * b + c fused (Clang's default) gave 2.968035208570064e-07
// here. This value is the run-time evaluation's, which both compilers then agree on.
TEST(Atmos3, PressureAt100kmIsTheRunTimeEvaluationsToTheBit) {
  EXPECT_EQ(atmos3(100000.0).pressure, 2.968035208570061e-07);
  EXPECT_EQ(atmos3(100000.0).density, 4.060001639446774e-07);
}

TEST(Atmos3, OutsideItsRangeEveryOutputIsNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [z, opt] : {std::pair{-5000.001, Atmos3Options{}}, std::pair{-1e6, no_limits()},
                               std::pair{700e3 + 1e-3, no_limits()},
                               std::pair{nan, Atmos3Options{}}, std::pair{nan, no_limits()}}) {
    const AtmosphereRatios r = atmos3(z, opt);
    EXPECT_TRUE(std::isnan(r.pressure) && std::isnan(r.density) && std::isnan(r.speed_of_sound) &&
                std::isnan(r.gravity) && std::isnan(r.viscosity))
        << z;
  }
  EXPECT_FALSE(std::isnan(atmos3(-5000.0).pressure));
  EXPECT_FALSE(std::isnan(atmos3(700e3, no_limits()).pressure));
  EXPECT_EQ(atmos3_range().min_m, -5000.0);
  EXPECT_TRUE(std::isinf(atmos3_range().max_m));
  EXPECT_EQ(atmos3_range(no_limits()).max_m, 700e3);
}

// ---- ATMOS3 tabulated (AERO's hot path) ----

// Every ratio within 1e-9 of atmos3 across the range, sampled every 7.31 m (not a multiple of the
// cubics' length, so the samples fall everywhere inside them), with the hint carried and fresh.
TEST(Atmos3Tabulated, WithinOnePartInABillionOfAtmos3) {
  double worst[3] = {0, 0, 0};
  std::size_t hint = 0;
  for (double z = -5000.0; z <= 500e3; z += 7.31) {
    const AtmosphereRatios exact = atmos3(z);
    const AeroAtmosphereRatios t = atmos3_tabulated(z, hint);
    worst[0] = std::max(worst[0], rel(t.pressure, exact.pressure));
    worst[1] = std::max(worst[1], rel(t.density, exact.density));
    worst[2] = std::max(worst[2], rel(t.speed_of_sound, exact.speed_of_sound));
    std::size_t fresh = 7;
    const AeroAtmosphereRatios f = atmos3_tabulated(z, fresh);
    ASSERT_TRUE(f.pressure == t.pressure && f.density == t.density &&
                f.speed_of_sound == t.speed_of_sound)
        << z;
  }
  EXPECT_LT(worst[0], 1e-9);
  EXPECT_LT(worst[1], 1e-9);
  EXPECT_LT(worst[2], 1e-9);
  // And not exact: the samples do fall between the cubics' points.
  EXPECT_GT(worst[1], 1e-13);
}

// Each layer base is one of the cubics' points (taken just inside the layer above): there the
// table gives atmos3's own ratios.
TEST(Atmos3Tabulated, ExactAtTheLayerBases) {
  std::vector<double> bases = {-5000.0};
  for (double h : {0.0, 11000.0, 20000.0, 32000.0, 47000.0, 52000.0, 61000.0, 79000.0})
    bases.push_back(geometric_of(h));
  for (double z : {90e3, 100e3, 110e3, 120e3, 150e3, 160e3, 170e3, 190e3, 230e3, 300e3, 400e3})
    bases.push_back(z);
  for (double z : bases) {
    std::size_t hint = 0;
    const AeroAtmosphereRatios t = atmos3_tabulated(z, hint);
    const AtmosphereRatios exact = atmos3(std::nextafter(z, 1e9));
    EXPECT_EQ(t.pressure, exact.pressure) << z;
    EXPECT_EQ(t.density, exact.density) << z;
    EXPECT_EQ(t.speed_of_sound, exact.speed_of_sound) << z;
  }
}

TEST(Atmos3Tabulated, EdgeRulesAreAtmos3s) {
  std::size_t hint = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double z : {-5000.001, -1e6, nan}) {
    const AeroAtmosphereRatios t = atmos3_tabulated(z, hint);
    EXPECT_TRUE(std::isnan(t.pressure) && std::isnan(t.density) && std::isnan(t.speed_of_sound))
        << z;
  }
  for (double z : {500e3 + 1e-3, 650e3, 1e7}) {
    const AeroAtmosphereRatios t = atmos3_tabulated(z, hint);
    EXPECT_EQ(t.pressure, 0.0);
    EXPECT_EQ(t.density, 0.0);
    EXPECT_EQ(t.speed_of_sound, kAtmos3SoundRatioAbove90km);
  }
  // Held above 90 km: every cubic there is the constant itself.
  for (double z : {90e3 + 1.0, 95e3 + 0.37, 250e3 + 3.3, 499e3})
    EXPECT_EQ(atmos3_tabulated(z, hint).speed_of_sound, kAtmos3SoundRatioAbove90km) << z;
}

// ---- U.S. Standard Atmosphere 1976 ----

// Layer bases, 1976 standard (NOAA-S/T 76-1562): base pressures of Table 4 (Pa; 7 figures) and the
// densities of its geopotential-altitude table at those bases (kg/m^3; 5 figures, 4 at 84.852 km'
// from Table I at 86 km). Required: 0.01 % (the 4-figure 6.958e-6 rounds by up to 0.007 %).
struct Base1976 {
  double h_m;
  double p_Pa;
  double rho_kg_m3;
};
const std::array<Base1976, 8> k1976Bases = {{
    {0.0, 101325.0, 1.2250},
    {11000.0, 22632.06, 3.6392e-1},
    {20000.0, 5474.889, 8.8035e-2},
    {32000.0, 868.0187, 1.3225e-2},
    {47000.0, 110.9063, 1.4275e-3},
    {51000.0, 66.93887, 8.6160e-4},
    {71000.0, 3.956420, 6.4211e-5},
    {84852.0, 0.3733836, 6.958e-6},
}};

TEST(Us1976, MatchesTable4AtLayerBasesWithinPointZeroOnePercent) {
  for (const Base1976& b : k1976Bases) {
    SCOPED_TRACE(b.h_m);
    const AtmosphereRatios r = us1976(geometric_of(b.h_m));
    EXPECT_LT(rel(r.pressure * kP0Pa, b.p_Pa), 1e-4);
    EXPECT_LT(rel(r.density * kRho0, b.rho_kg_m3), 1e-4);
  }
}

TEST(Us1976, KineticTemperatureAt86kmUsesTable8MolecularWeight) {
  // 1976 Table I at 86 km: T = 186.87 K, TM = 186.946 K (M/M0 = 0.999579).
  const AtmosphereRatios r = us1976(86000.0);
  EXPECT_NEAR(r.temperature * kT0, 186.87, 0.005);
  EXPECT_NEAR(r.molecular_temperature * kT0, 186.946, 0.001);
  EXPECT_NEAR(r.molecular_weight, 0.999579, 1e-9);
  EXPECT_DOUBLE_EQ(us1976(80000.0).molecular_weight, 1.0);
}

TEST(Us1976, SameAs1962Below51kmAndDifferentAbove) {
  for (double z : {-5000.0, 0.0, 9144.0, 30e3, 50e3}) {
    const AtmosphereRatios a = us1976(z), b = atmos3(z);
    EXPECT_NEAR(a.pressure / b.pressure, 1.0, 1e-12) << z;
    EXPECT_NEAR(a.temperature / b.temperature, 1.0, 1e-12) << z;
  }
  // 1976 bends to -2.8 K/km' at 51 km'; 1962 stays isothermal to 52 km', then -2 K/km'.
  EXPECT_GT(rel(us1976(60e3).molecular_temperature, atmos3(60e3).molecular_temperature), 0.03);
  EXPECT_GT(rel(us1976(60e3).pressure, atmos3(60e3).pressure), 0.01);
}

TEST(Us1976, RangeIsMinus5To86km) {
  EXPECT_TRUE(std::isnan(us1976(86000.001).pressure));
  EXPECT_TRUE(std::isnan(us1976(-5000.001).pressure));
  EXPECT_TRUE(std::isnan(us1976(std::numeric_limits<double>::quiet_NaN()).density));
  EXPECT_FALSE(std::isnan(us1976(86000.0).pressure));
  EXPECT_EQ(us1976_range().max_m, 86000.0);
}

}  // namespace
}  // namespace lass
