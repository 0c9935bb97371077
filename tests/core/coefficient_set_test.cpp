// AeroTables::lookup_set (core/coefficient_set.h): the eleven coefficients looked up together give
// bit for bit what each table's own lookup gives, under every alpha rule, on the built-in data
// and on tables mixing grids, constants (-0, inf, NaN) and missing ones; tables on different
// break points leave the set unbound.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "api/vehicle_json.h"
#include "core/aero.h"

namespace lass {
namespace {

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

void expect_same(const AeroCoefficients& a, const AeroCoefficients& b, double alpha, double mach) {
  const double x[] = {a.cx,      a.cy,      a.cz,      a.cl,      a.cm,      a.cn,
                      a.cy_beta, a.cl_beta, a.cn_beta, a.clp,     a.clr,     a.cnp,
                      a.cnr,     a.cmq,     a.cl_rate, a.cm_rate, a.cn_rate, a.lookup_alpha_deg};
  const double y[] = {b.cx,      b.cy,      b.cz,      b.cl,      b.cm,      b.cn,
                      b.cy_beta, b.cl_beta, b.cn_beta, b.clp,     b.clr,     b.cnp,
                      b.cnr,     b.cmq,     b.cl_rate, b.cm_rate, b.cn_rate, b.lookup_alpha_deg};
  for (std::size_t k = 0; k < std::size(x); ++k)
    ASSERT_EQ(bits(x[k]), bits(y[k]))
        << "member " << k << " at alpha " << alpha << ", Mach " << mach;
  EXPECT_EQ(a.extended, b.extended);
}

// The bound tables against the same tables unbound (each looked up alone), over attitudes and
// Mach numbers inside, on and beyond the break points, with one hint carried along as AERO does.
void expect_bound_matches_unbound(const AeroTables& bound) {
  ASSERT_TRUE(bound.lookup_set.bound());
  AeroTables alone = bound;
  alone.lookup_set = CoefficientSet();
  const Eigen::Vector3d rates(0.03, -0.02, 0.01);
  Table2D::Hint hint;
  for (double mach : {-1.0, 0.0, 0.3, 0.95, 1.2, 2.5, 7.0, 40.0})
    for (double alpha = -200; alpha <= 200; alpha += 2.3)
      for (double beta : {-120.0, -3.0, 0.0, 1.5, 95.0}) {
        AeroCoefficients c;
        aero_coefficients(bound, alpha, beta, mach, rates, 900, hint, c);
        expect_same(c, aero_coefficients(alone, alpha, beta, mach, rates, 900), alpha, mach);
      }
}

TEST(CoefficientSet, BuiltInTablesGiveTheTablesOwnValues) {
  const Vehicle v = api::load_builtin_vehicle();
  expect_bound_matches_unbound(v.mated.aero);
  expect_bound_matches_unbound(v.orbiter.aero);
}

TEST(CoefficientSet, MixedTablesGiveTheTablesOwnValues) {
  const std::vector<double> alpha = {-10, 0, 4, 12, 60}, mach = {0.2, 0.6, 0.9, 1.2, 3};
  const Table2D axes(alpha, mach, std::vector<double>(25, 0.0), Extrapolation::kLinear,
                     Extrapolation::kHold);
  auto grid = [&](double scale) {
    std::vector<double> z;
    for (std::size_t i = 0; i < 25; ++i)
      z.push_back(scale * std::sin(1.7 * static_cast<double>(i)));
    return axes.with_values(z);
  };
  for (AlphaRule rule : {AlphaRule::kLinear, AlphaRule::kSeedSpacecraft, AlphaRule::kLinearEnvelope,
                         AlphaRule::kSpacecraftEnvelope}) {
    AeroTables t;
    t.alpha_rule = rule;
    t.reference.area_ft2 = t.reference.chord_ft = t.reference.span_ft = 10;
    t.large_alpha.blend_start_deg = 50;
    t.large_alpha.blend_end_deg = 80;
    t.large_alpha.normal_force_90 = Table1D({0.5, 2.0}, {1.2, 1.8}, Extrapolation::kHold);
    t.large_alpha.axial_force_tail_first = Table1D({0.5, 2.0}, {0.2, 0.3}, Extrapolation::kHold);
    t.cx = grid(-0.3);
    t.cz = grid(0.7);
    t.cm = Table2D::constant(-0.0);
    t.cy_beta = grid(0.01);
    // cl_beta not supplied (empty)
    t.cn_beta = Table2D::constant(0.002);
    t.clp = Table2D::constant(std::numeric_limits<double>::infinity());
    t.clr = Table2D::constant(std::numeric_limits<double>::quiet_NaN());
    t.cmq = grid(-2.0);
    t.bind_lookup_set();
    expect_bound_matches_unbound(t);
  }
}

TEST(CoefficientSet, TablesOnOtherBreakPointsAreLookedUpAlone) {
  AeroTables t;
  t.cx = Table2D({0, 10}, {0.5, 2}, {1, 2, 3, 4}, Extrapolation::kLinear, Extrapolation::kHold);
  t.cz = Table2D({0, 10}, {0.5, 2}, {1, 2, 3, 4}, Extrapolation::kLinear, Extrapolation::kHold);
  t.bind_lookup_set();
  EXPECT_FALSE(t.lookup_set.bound()) << "equal break points in separate copies are not shared";
  t.cz = t.cx.with_values({5, 6, 7, 8});
  t.bind_lookup_set();
  EXPECT_TRUE(t.lookup_set.bound());
  const AeroCoefficients c = aero_coefficients(t, 5, 0, 1.25, Eigen::Vector3d::Zero(), 100);
  EXPECT_DOUBLE_EQ(c.cx, 2.5);
  EXPECT_DOUBLE_EQ(c.cz, 6.5);
}

}  // namespace
}  // namespace lass
