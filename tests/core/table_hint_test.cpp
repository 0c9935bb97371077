// The remembered-segment lookups of core/table.h (issue 8): whatever the hint, the segment and
// the value are exactly those of the plain lookup, including outside the break points, on them,
// at NaN and for one-value tables.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/table.h"

namespace lass {
namespace {

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

// Probe values: each break point, just either side of it, midpoints, far outside, NaN, inf.
std::vector<double> probes(const std::vector<double>& b) {
  std::vector<double> v = {-1e9, 1e9, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
  for (std::size_t i = 0; i < b.size(); ++i) {
    v.push_back(b[i]);
    v.push_back(std::nextafter(b[i], -1e300));
    v.push_back(std::nextafter(b[i], 1e300));
    if (i + 1 < b.size()) v.push_back(0.5 * (b[i] + b[i + 1]));
  }
  return v;
}

TEST(SegmentHint, EveryHintGivesThePlainSegment) {
  for (const std::vector<double>& b : std::vector<std::vector<double>>{
           {0.0}, {0.0, 1.0}, {0.0, 1.0, 2.5}, {-4, -1, 0, 0.3, 2, 7, 30}}) {
    for (const double v : probes(b)) {
      const std::size_t plain = segment_index(b, v);
      for (std::size_t h0 = 0; h0 < b.size() + 2; ++h0) {  // includes stale, too-large hints
        std::size_t hint = h0;
        EXPECT_EQ(segment_index(b, v, hint), plain) << "value " << v << " hint " << h0;
        EXPECT_EQ(hint, plain) << "the hint is left on the segment found";
      }
    }
  }
}

TEST(SegmentHint, AHintedTableLookupIsBitIdentical) {
  // Seed-like Mach columns and alpha rows, both extrapolations, and one-value tables (the
  // coefficients a data file gives as a single number), including -0, inf and NaN values.
  const std::vector<double> alpha = {-10, 0, 4, 12, 60}, mach = {0, 0.6, 0.9, 1.2, 3, 10};
  std::vector<double> z;
  for (std::size_t i = 0; i < alpha.size() * mach.size(); ++i)
    z.push_back(std::sin(1.7 * static_cast<double>(i)) * 0.3 - 0.05);
  const std::vector<Table2D> tables = {
      Table2D(alpha, mach, z, Extrapolation::kLinear, Extrapolation::kHold),
      Table2D(alpha, mach, z, Extrapolation::kHold, Extrapolation::kLinear),
      Table2D::constant(0.25),
      Table2D::constant(-0.0),
      Table2D::constant(std::numeric_limits<double>::infinity()),
      Table2D::constant(std::numeric_limits<double>::quiet_NaN())};
  Table2D::Hint shared;  // carried across tables and probes, as AERO does
  for (const Table2D& t : tables)
    for (const double a : probes(alpha))
      for (const double m : probes(mach)) {
        const double plain = t(a, m);
        Table2D::Hint fresh;
        EXPECT_EQ(bits(t(a, m, fresh)), bits(plain)) << a << ", " << m;
        EXPECT_EQ(bits(t(a, m, shared)), bits(plain)) << a << ", " << m;
      }
  // The one-value path keeps what the bilinear form gives: -0 + 0 * 0 is +0, inf - inf is NaN.
  Table2D::Hint h;
  EXPECT_EQ(bits(tables[3](1, 1, h)), bits(0.0));
  EXPECT_TRUE(std::isnan(tables[4](1, 1, h)));
}

// The bilinear value written out from the definition (the plain segment search, the fraction
// along it, held to [0, 1] for kHold), independent of Table2D's own code paths.
double reference(const std::vector<double>& rows, const std::vector<double>& cols,
                 const std::vector<double>& z, Extrapolation rex, Extrapolation cex, double r,
                 double c) {
  auto frac = [](const std::vector<double>& b, std::size_t i, double v, Extrapolation ex) {
    if (b.size() == 1) return 0.0;
    const double f = (v - b[i]) / (b[i + 1] - b[i]);
    return ex == Extrapolation::kHold ? std::clamp(f, 0.0, 1.0) : f;
  };
  const std::size_t i = segment_index(rows, r), j = segment_index(cols, c);
  const std::size_t i1 = rows.size() > 1 ? i + 1 : i, j1 = cols.size() > 1 ? j + 1 : j;
  const double fr = frac(rows, i, r, rex), fc = frac(cols, j, c, cex);
  auto at = [&](std::size_t a, std::size_t b) { return z[a * cols.size() + b]; };
  const double lo = at(i, j) + fc * (at(i, j1) - at(i, j));
  const double hi = at(i1, j) + fc * (at(i1, j1) - at(i1, j));
  return lo + fr * (hi - lo);
}

TEST(SharedAxes, OnePointServesEveryTableOnTheSameBreakPoints) {
  // AERO locates (alpha, Mach) once and reads all eleven coefficients there: with_values tables
  // share the break points, and the value read at a point located in another table is the
  // table's own, bit for bit.
  const std::vector<double> alpha = {-10, 0, 4, 12, 60}, mach = {0, 0.6, 0.9, 1.2, 3, 10};
  std::vector<double> z1, z2;
  for (std::size_t i = 0; i < alpha.size() * mach.size(); ++i) {
    z1.push_back(std::sin(1.7 * static_cast<double>(i)) * 0.3 - 0.05);
    z2.push_back(std::cos(0.9 * static_cast<double>(i)) * 1e-3);
  }
  for (const Extrapolation rex : {Extrapolation::kLinear, Extrapolation::kHold}) {
    const Table2D first(alpha, mach, z1, rex, Extrapolation::kHold);
    const Table2D second = first.with_values(z2);
    const Table2D separate(alpha, mach, z2, rex, Extrapolation::kHold);
    EXPECT_TRUE(second.shares_axes(first));
    EXPECT_FALSE(separate.shares_axes(first));  // equal break points, not the same copy
    Table2D::Hint h;
    for (const double a : probes(alpha))
      for (const double m : probes(mach)) {
        const Table2D::Point p = first.locate(a, m, h);
        const double want1 = reference(alpha, mach, z1, rex, Extrapolation::kHold, a, m);
        const double want2 = reference(alpha, mach, z2, rex, Extrapolation::kHold, a, m);
        EXPECT_EQ(bits(first.at(p)), bits(want1)) << a << ", " << m;
        EXPECT_EQ(bits(second.at(p)), bits(want2)) << a << ", " << m;
        EXPECT_EQ(bits(first(a, m)), bits(want1)) << a << ", " << m;
        EXPECT_EQ(bits(separate(a, m, h)), bits(want2)) << a << ", " << m;
      }
  }
  EXPECT_THROW(Table2D::constant(1.0).with_values({1.0, 2.0}), std::invalid_argument);
}

}  // namespace
}  // namespace lass
