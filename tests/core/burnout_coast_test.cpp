// The coasts behind TARGET's Figure 22 fit (5.9.2): each ends at the terminal energy state,
// range grows with burnout speed, agrees with the equilibrium-glide range of the vehicle's
// hypersonic L/D, hardly depends on wing loading (as glide theory says), and the re-derived fit
// reproduces the coasts.

#include "core/burnout_coast.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "api/vehicle_json.h"
#include "core/aero.h"
#include "core/constants.h"

namespace lass {
namespace {

BurnoutCoastConfig constant_alpha(const Vehicle& v) {
  BurnoutCoastConfig c = burnout_coast_config(v);
  c.pbc.terminal_velocity_fps = 2000.0;
  c.pbc.terminal_altitude_ft = 100000.0;
  c.pbc_alpha_law = false;
  return c;
}

TEST(BurnoutCoast, EndsAtTheTerminalEnergyState) {
  const Vehicle v = api::load_builtin_vehicle();
  for (bool pbc_law : {false, true}) {
    BurnoutCoastConfig c = constant_alpha(v);
    c.pbc_alpha_law = pbc_law;
    const BurnoutCoast k = fly_burnout_coast(v.orbiter.aero, c, 12000.0);
    ASSERT_TRUE(k.reached) << pbc_law;
    const double e = 0.5 * k.velocity_fps * k.velocity_fps + kG0Fps2 * k.altitude_ft;
    const double e_t = 0.5 * 2000.0 * 2000.0 + kG0Fps2 * 100000.0;
    EXPECT_NEAR(e / e_t, 1.0, 0.01) << pbc_law;  // within one 0.5 s step of energy loss
    EXPECT_GT(k.theta_rad, 0.1);
    EXPECT_GT(k.time_s, 300.0);
  }
}

TEST(BurnoutCoast, RangeGrowsWithSpeedAndMatchesTheEquilibriumGlide) {
  const Vehicle v = api::load_builtin_vehicle();
  const BurnoutCoastConfig c = constant_alpha(v);
  // Hypersonic L/D at alpha_E = 50 deg (Mach 15; the orbiter table is flat above Mach 10).
  const AeroCoefficients k =
      aero_coefficients(v.orbiter.aero, 50.0, 0.0, 15.0, Eigen::Vector3d::Zero(), 1e4);
  const double a = 50.0 * kDegToRad;
  const double l_over_d =
      (k.cx * std::sin(a) - k.cz * std::cos(a)) / (-k.cx * std::cos(a) - k.cz * std::sin(a));
  const double unit = burnout_velocity_unit_fps(c.earth, c.burnout_altitude_ft);
  double prev = 0;
  for (double v0 = 8000; v0 <= 20000; v0 += 2000) {
    const BurnoutCoast coast = fly_burnout_coast(v.orbiter.aero, c, v0);
    ASSERT_TRUE(coast.reached) << v0;
    EXPECT_GT(coast.theta_rad, prev) << v0;
    prev = coast.theta_rad;
    // Equilibrium glide (lift + centrifugal = weight, constant L/D): the range angle from speed
    // u0 to u1 in circular-speed units is (L/D) / 2 ln((1 - u1^2) / (1 - u0^2)). The flown coast
    // adds the first descent from flight-path angle 0 (little lift at 200,000 ft) and the higher
    // L/D below Mach 10: about 0.02 rad (70 nmi) at every speed.
    const double u0 = v0 / unit, u1 = coast.velocity_fps / unit;
    const double glide = 0.5 * l_over_d * std::log((1 - u1 * u1) / (1 - u0 * u0));
    std::printf("v0 %5.0f: theta %.4f rad, equilibrium glide %.4f (L/D %.3f)\n", v0,
                coast.theta_rad, glide, l_over_d);
    EXPECT_NEAR(coast.theta_rad, glide + 0.02, 0.01) << v0;
  }
}

TEST(BurnoutCoast, RangeHardlyDependsOnWingLoading) {
  // Glide theory: the range of an equilibrium glide depends on L/D and speed, not on W / S; the
  // heavier orbiter flies lower at the same speed.
  const Vehicle v = api::load_builtin_vehicle();
  BurnoutCoastConfig light = constant_alpha(v), heavy = constant_alpha(v);
  heavy.mass_slug = 2.0 * light.mass_slug;
  for (double v0 : {10000.0, 16000.0}) {
    const BurnoutCoast a = fly_burnout_coast(v.orbiter.aero, light, v0);
    const BurnoutCoast b = fly_burnout_coast(v.orbiter.aero, heavy, v0);
    ASSERT_TRUE(a.reached && b.reached);
    EXPECT_NEAR(b.theta_rad / a.theta_rad, 1.0, 0.1) << v0;
  }
}

TEST(BurnoutCoast, DerivedFitReproducesTheCoasts) {
  const Vehicle v = api::load_builtin_vehicle();
  BurnoutCoastConfig c = constant_alpha(v);
  c.pbc_alpha_law = true;
  const BurnoutFitDerivation d = derive_burnout_fit(v.orbiter.aero, c, 9000, 18000, 10);
  ASSERT_TRUE(d.fit.ok);
  EXPECT_EQ(d.fit.samples_used, 10);
  EXPECT_LT(d.fit.rms_residual, 0.01);
  for (size_t i = 0; i < d.coasts.size(); ++i)
    EXPECT_NEAR(d.fit.fit(d.coasts[i].theta_rad), d.speeds_fps[i] / d.velocity_unit_fps, 0.02)
        << d.speeds_fps[i];
}

}  // namespace
}  // namespace lass
