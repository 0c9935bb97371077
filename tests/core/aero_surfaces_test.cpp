// Aerosurface trim (core/aero_surfaces.h) and its use by the autopilots: the built-in dry
// orbiter trims over its flight envelope; a statically unstable one beyond authority saturates.
#include "core/aero_surfaces.h"

#include <gtest/gtest.h>

#include <cmath>

#include "api/vehicle_json.h"
#include "core/aero.h"
#include "core/autopilot_conventional.h"
#include "core/autopilot_ideal.h"
#include "core/constants.h"

namespace lass {
namespace {

const Vehicle& builtin() {
  static const Vehicle v = api::load_builtin_vehicle();
  return v;
}

// The static aerodynamic moment about a CG on the reference's Y-Z line offset along X, as AERO
// forms it (M = M_ref - D x F, D = CG - REF; here D = (dx, 0, 0)).
Eigen::Vector3d static_moment(const Configuration& c, double alpha_deg, double beta_deg,
                              double mach, double q_psf, double cg_x_ft) {
  const AeroTables& t = c.aero;
  const AeroCoefficients k =
      aero_coefficients(t, alpha_deg, beta_deg, mach, Eigen::Vector3d::Zero(), 0);
  const double qs = q_psf * t.reference.area_ft2, dx = cg_x_ft - t.reference.moment_ref_ft.x();
  return qs * Eigen::Vector3d(k.cl * t.reference.span_ft, k.cm * t.reference.chord_ft + k.cz * dx,
                              k.cn * t.reference.span_ft - k.cy * dx);
}

double dry_cg_ft() {
  const Vehicle& v = builtin();
  return v.orbiter.mass.at(v.orbiter_dry_weight_lb / kG0Fps2).cg_ft.x();
}

TEST(AeroSurfaces, AuthorityScalesWithQAndSeparatesNoseUpFromNoseDown) {
  const Configuration& o = builtin().orbiter;
  ASSERT_FALSE(o.surfaces.empty());
  EXPECT_TRUE(builtin().mated.surfaces.empty());
  const AeroReference& r = o.aero.reference;
  const SurfaceAuthority a = surface_authority(o.surfaces, r, 100, 0.3);
  EXPECT_NEAR(a.positive_ftlbf.y(), 100 * r.area_ft2 * r.chord_ft * 0.15, 1e-6);
  EXPECT_NEAR(a.negative_ftlbf.y(), 100 * r.area_ft2 * r.chord_ft * 0.10, 1e-6);
  EXPECT_NEAR(a.positive_ftlbf.x(), 100 * r.area_ft2 * r.span_ft * 0.02, 1e-6);
  const SurfaceAuthority a2 = surface_authority(o.surfaces, r, 200, 0.3);
  EXPECT_NEAR(a2.positive_ftlbf.y(), 2 * a.positive_ftlbf.y(), 1e-6);
  // No yaw authority hypersonic (the rudder in the wing's wake); Mach held past the table.
  EXPECT_EQ(surface_authority(o.surfaces, r, 100, 40).positive_ftlbf.z(), 0.0);
  EXPECT_EQ(surface_authority(Aerosurfaces{}, r, 100, 1).positive_ftlbf.norm(), 0.0);
}

// The autopilots' form (one pitch table, a carried Mach hint) gives the composition's trim
// exactly, for either sign of every axis, at saturation and below, over and beyond the table.
TEST(AeroSurfaces, HintedTrimEqualsAuthorityThenTrim) {
  const Configuration& c = builtin().orbiter;
  const AeroReference& ref = c.aero.reference;
  std::size_t hint = 5;  // any start
  int saturated = 0;
  for (double mach : {0.1, 0.3, 0.95, 2.0, 4.5, 0.5, 12.0, 30.0, 40.0, 1.1}) {
    for (double scale : {-2e7, -3e5, -1.0, 0.0, 1.0, 3e5, 2e7}) {
      const double q = 400, tol = trim_tolerance_ftlbf(ref, q);
      const Eigen::Vector3d m = scale * Eigen::Vector3d(0.3, 1.0, -0.7);
      const SurfaceTrim want =
          surface_trim(surface_authority(c.surfaces, ref, q, mach), m, true, tol);
      const SurfaceTrim got = surface_trim(c.surfaces, ref, q, mach, m, tol, hint);
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(got.moment_ftlbf[k], want.moment_ftlbf[k]) << mach << " " << scale << " " << k;
        EXPECT_EQ(got.saturated[static_cast<std::size_t>(k)],
                  want.saturated[static_cast<std::size_t>(k)]);
      }
      saturated += want.any_saturated();
    }
  }
  EXPECT_GT(saturated, 0);  // the large moments exceed the authority
  const SurfaceTrim none = surface_trim(Aerosurfaces{}, ref, 400, 2, {1e6, 1e6, 1e6}, 0, hint);
  EXPECT_EQ(none.moment_ftlbf, Eigen::Vector3d::Zero());
  EXPECT_FALSE(none.any_saturated());
}

// The loader puts the four tables on one Mach axis, located once for all four; tables each on
// a copy of it (as any other maker may build them) are looked up one by one, to the same bits.
TEST(AeroSurfaces, OneMachAxisGivesEachTablesOwnLookup) {
  const Aerosurfaces& shared = builtin().orbiter.surfaces;
  ASSERT_TRUE(shared.roll_dcl.shares_breaks(shared.pitch_up_dcm));
  ASSERT_TRUE(shared.yaw_dcn.shares_breaks(shared.pitch_down_dcm));
  Aerosurfaces copies;
  const auto copy = [](const Table1D& t) { return Table1D(t.x(), t.y(), Extrapolation::kHold); };
  copies.pitch_up_dcm = copy(shared.pitch_up_dcm);
  copies.pitch_down_dcm = copy(shared.pitch_down_dcm);
  copies.roll_dcl = copy(shared.roll_dcl);
  copies.yaw_dcn = copy(shared.yaw_dcn);
  ASSERT_FALSE(copies.roll_dcl.shares_breaks(copies.yaw_dcn));
  const AeroReference& ref = builtin().orbiter.aero.reference;
  for (double mach : {0.0, 0.1, 0.3, 0.95, 1.0, 2.0, 4.5, 12.0, 30.0, 40.0, -1.0}) {
    const SurfaceAuthority a = surface_authority(shared, ref, 400, mach);
    const SurfaceAuthority b = surface_authority(copies, ref, 400, mach);
    EXPECT_EQ(a.positive_ftlbf, b.positive_ftlbf) << mach;
    EXPECT_EQ(a.negative_ftlbf, b.negative_ftlbf) << mach;
  }
  EXPECT_NE(surface_authority(shared, ref, 400, 0.3).positive_ftlbf,
            surface_authority(shared, ref, 400, 4.5).positive_ftlbf);
}

TEST(AeroSurfaces, DryOrbiterTrimsOverAlphaZeroToFiftyAndItsCgTravel) {
  const Configuration& o = builtin().orbiter;
  const Vehicle& v = builtin();
  // The dry orbiter's CG travel: from the table's lowest mass (3 % below dry) to dry with 2 % of
  // the ascent propellant left (an abort's burn-out state).
  const double cg_lo = o.mass.at(o.mass.min_mass_slug()).cg_ft.x();
  const double cg_hi =
      o.mass.at((v.orbiter_dry_weight_lb + 0.02 * v.orbiter_propellant_weight_lb) / kG0Fps2)
          .cg_ft.x();
  ASSERT_LT(cg_lo, dry_cg_ft());
  ASSERT_GT(cg_hi, dry_cg_ft());
  // The dry orbiter is statically stable (CG ahead of the neutral point) with a small margin.
  const double margin_ft = dry_cg_ft() - o.aero.reference.moment_ref_ft.x();
  EXPECT_GT(margin_ft, 0.0);
  EXPECT_LT(margin_ft, 0.1 * o.aero.reference.chord_ft);
  int cases = 0;
  for (double cg : {cg_lo, dry_cg_ft(), cg_hi})
    for (double mach : {0.3, 0.6, 0.9, 1.2, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0, 30.0})
      for (double alpha = 0; alpha <= 50; alpha += 2.5)
        for (double q : {10.0, 100.0, 300.0, 500.0}) {
          const Eigen::Vector3d m = static_moment(o, alpha, 0, mach, q, cg);
          const SurfaceTrim t =
              surface_trim(surface_authority(o.surfaces, o.aero.reference, q, mach), m, true);
          EXPECT_FALSE(t.saturated[1]) << "cg " << cg << " M " << mach << " a " << alpha;
          EXPECT_NEAR(t.moment_ftlbf.y() + m.y(), 0.0, 1e-6 * std::abs(m.y()) + 1e-6);
          // Positive alpha, CG ahead of the neutral point: the aero moment is nose-down.
          if (alpha > 0 && cg > o.aero.reference.moment_ref_ft.x()) {
            EXPECT_LT(m.y(), 0.0);
          }
          ++cases;
        }
  EXPECT_EQ(cases, 3 * 11 * 21 * 4);
}

TEST(AeroSurfaces, UnstableOrbiterBeyondAuthoritySaturates) {
  const Configuration& o = builtin().orbiter;
  // CG 8 ft aft of the neutral point, alpha 30 deg, Mach 1.2: nose-up moment beyond the
  // surfaces' nose-down authority.
  const double cg = o.aero.reference.moment_ref_ft.x() - 8.0, q = 150, mach = 1.2;
  const Eigen::Vector3d m = static_moment(o, 30, 0, mach, q, cg);
  ASSERT_GT(m.y(), 0.0);
  const SurfaceAuthority a = surface_authority(o.surfaces, o.aero.reference, q, mach);
  const SurfaceTrim t = surface_trim(a, m, true);
  EXPECT_TRUE(t.saturated[1]);
  EXPECT_TRUE(t.any_saturated());
  EXPECT_DOUBLE_EQ(t.moment_ftlbf.y(), -a.negative_ftlbf.y());
  EXPECT_GT(m.y() + t.moment_ftlbf.y(), 0.0);  // what is left departs nose-up
  // A yaw moment where the rudder has no authority (hypersonic) is flagged only beyond the
  // tolerance of 0.001 q S c.
  const AeroReference& ref = o.aero.reference;
  const SurfaceAuthority hyp = surface_authority(o.surfaces, ref, q, 20);
  const double tol = trim_tolerance_ftlbf(ref, q);
  EXPECT_FALSE(surface_trim(hyp, Eigen::Vector3d(0, 0, 0.5 * tol), true, tol).saturated[2]);
  EXPECT_TRUE(surface_trim(hyp, Eigen::Vector3d(0, 0, 2 * tol), true, tol).saturated[2]);
  // Without surfaces nothing is trimmed and nothing reported.
  const SurfaceTrim none = surface_trim(a, m, false);
  EXPECT_EQ(none.moment_ftlbf.norm(), 0.0);
  EXPECT_FALSE(none.any_saturated());
}

AutopilotInput engines_off_input(const Configuration& o, double q, double mach,
                                 const Eigen::Vector3d& aero_moment) {
  AutopilotInput in;
  in.pass = 1;
  in.mass = o.mass.at(builtin().orbiter_dry_weight_lb / kG0Fps2);
  in.engines_on = false;
  in.separated = true;
  in.pressure_psf = 100;
  in.q_psf = q;
  in.mach = mach;
  in.aero_moment_ftlbf = aero_moment;
  return in;
}

TEST(AeroSurfaces, IdealAutopilotTrimsWithSurfacesAndLeavesTheManoeuvreToTheRcs) {
  const Configuration& o = builtin().orbiter;
  const Eigen::Vector3d m = static_moment(o, 20, 2, 2.0, 200, dry_cg_ft());
  IdealAutopilot ap;
  const AutopilotOutput out = ap.step(o, engines_off_input(o, 200, 2.0, m));
  EXPECT_NEAR((out.surface_moment_ftlbf + m).norm(), 0.0, 1e-6 * m.norm());
  EXPECT_FALSE(out.trim_saturated[0] || out.trim_saturated[1] || out.trim_saturated[2]);
  // Attitude held (command = attitude, no rates): no pseudo-RCS torque on top of the trim.
  EXPECT_EQ(out.rcs_torque_ftlbf.norm(), 0.0);
  // A moment beyond authority: clamped, flagged.
  const Eigen::Vector3d big(0, 1e9, 0);
  const AutopilotOutput sat = IdealAutopilot().step(o, engines_off_input(o, 200, 2.0, big));
  EXPECT_TRUE(sat.trim_saturated[1]);
  EXPECT_LT(std::abs(sat.surface_moment_ftlbf.y()), 1e9);
  // The mated stack has no surfaces.
  const AutopilotOutput mated =
      IdealAutopilot().step(builtin().mated, engines_off_input(builtin().mated, 200, 2.0, m));
  EXPECT_EQ(mated.surface_moment_ftlbf.norm(), 0.0);
}

TEST(AeroSurfaces, ConventionalAutopilotTrimsToo) {
  const Configuration& o = builtin().orbiter;
  const Eigen::Vector3d m = static_moment(o, 10, 0, 0.9, 300, dry_cg_ft() + 15);
  AutopilotInput in = engines_off_input(o, 300, 0.9, m);
  in.engines_on = true;
  in.engine_thrust_lbf = 800000.0;  // both engines
  const AutopilotOutput out = ConventionalAutopilot().step(o, in);
  const SurfaceTrim t = surface_trim(surface_authority(o.surfaces, o.aero.reference, 300, 0.9), m,
                                     true, trim_tolerance_ftlbf(o.aero.reference, 300));
  EXPECT_EQ(out.surface_moment_ftlbf, t.moment_ftlbf);
  EXPECT_EQ(out.trim_saturated, t.saturated);
}

}  // namespace
}  // namespace lass
