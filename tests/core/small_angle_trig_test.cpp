// core/small_angle_trig.h: the series stand in for libm near zero (within 2 ulp of it), give
// libm's own value outside their range, and keep atan2's signs and zeros.
#include "core/small_angle_trig.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

namespace lass {
namespace {

// The distance in representable doubles, through zero when the signs differ (+0 and -0 are one
// point); no overflow whatever the two values.
std::int64_t ulps(double a, double b) {
  const auto key = [](double x) {
    const auto i = std::bit_cast<std::int64_t>(x);
    return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
  };
  const std::int64_t ka = key(a), kb = key(b);
  const std::uint64_t d = ka > kb ? static_cast<std::uint64_t>(ka) - static_cast<std::uint64_t>(kb)
                                  : static_cast<std::uint64_t>(kb) - static_cast<std::uint64_t>(ka);
  return static_cast<std::int64_t>(
      std::min<std::uint64_t>(d, std::numeric_limits<std::int64_t>::max()));
}

TEST(SmallAngleAtan2, WithinTwoUlpOfLibmNearTheXAxis) {
  int same = 0, n = 0;
  for (double x : {1e-3, 0.7, 1.0, 3.3e2, 2.6e4})
    for (double r = -0.25; r <= 0.25; r += 1.0 / 4096) {
      for (double scale : {1.0, 1e-3, 1e-9}) {
        const double y = r * scale * x;
        const double s = small_angle_atan2(y, x), l = std::atan2(y, x);
        EXPECT_LE(ulps(s, l), 2) << y << ", " << x;
        same += s == l;
        ++n;
      }
    }
  EXPECT_GT(same, n / 2) << "most arguments give libm's own double";
}

TEST(SmallAngleAtan2, LibmOutsideTheSeriesRangeAndAtanTwosZeros) {
  for (double y : {0.26, 1.0, -3.0, 1e9})
    for (double x : {1.0, -1.0, 0.0, -0.0})
      EXPECT_EQ(std::bit_cast<std::uint64_t>(small_angle_atan2(y, x)),
                std::bit_cast<std::uint64_t>(std::atan2(y, x)))
          << y << ", " << x;
  EXPECT_TRUE(std::signbit(small_angle_atan2(-0.0, 5.0)));
  EXPECT_FALSE(std::signbit(small_angle_atan2(0.0, 5.0)));
  EXPECT_EQ(small_angle_atan2(0.0, 0.0), 0.0);
  EXPECT_EQ(small_angle_atan2(-0.0, -1.0), -M_PI);
  EXPECT_TRUE(std::isnan(small_angle_atan2(NAN, 1.0)));
}

TEST(SmallAngleSinCos, WithinTwoUlpOfLibm) {
  int n = 0, same = 0;
  for (double x = -0.25; x <= 0.25; x += 1.0 / 1024) {
    double s, c;
    small_angle_sin_cos(x, s, c);
    EXPECT_LE(ulps(s, std::sin(x)), 2) << x;
    EXPECT_LE(ulps(c, std::cos(x)), 2) << x;
    ++n;
    same += s == std::sin(x) && c == std::cos(x);
  }
  // Estrin's order of the additions keeps the series' accuracy: nearly every argument gives
  // libm's own pair (98.9 % over 2e6 random ones when it was chosen).
  EXPECT_GT(same, 9 * n / 10);
}

TEST(ReducedSinCos, WithinFourUlpOfLibmOverEveryAttitude) {
  // Every pitch an attitude takes and beyond, stepped off the multiples of pi/8 (where the
  // reduction changes k) as well as onto them; zero crossings of sin and cos included.
  int same = 0, n = 0;
  std::int64_t worst = 0;
  for (double x = -64.0; x <= 64.0; x += 0.000731) {
    for (double y : {x, std::nearbyint(x / (M_PI / 8)) * (M_PI / 8), x + M_PI / 16}) {
      if (!(std::abs(y) <= 64.0)) continue;
      double s, c;
      reduced_sin_cos(y, s, c);
      const std::int64_t us = ulps(s, std::sin(y)), uc = ulps(c, std::cos(y));
      ASSERT_LE(us, 4) << y;
      ASSERT_LE(uc, 4) << y;
      worst = std::max({worst, us, uc});
      same += s == std::sin(y) && c == std::cos(y);
      ++n;
    }
  }
  EXPECT_GT(same, n / 4) << "many arguments give libm's own doubles";
  EXPECT_GT(worst, 0) << "not libm itself";
}

TEST(ReducedSinCos, LibmBeyondItsRangeAndExactAtZero) {
  for (double x : {64.5, -100.0, 1e9, double(INFINITY), double(NAN)}) {
    double s, c;
    reduced_sin_cos(x, s, c);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(s), std::bit_cast<std::uint64_t>(std::sin(x))) << x;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(c), std::bit_cast<std::uint64_t>(std::cos(x))) << x;
  }
  double s, c;
  reduced_sin_cos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  reduced_sin_cos(-0.0, s, c);
  EXPECT_EQ(s, 0.0);  // +0: no sign promised for a zero (libm's is -0)
  EXPECT_EQ(c, 1.0);
  EXPECT_EQ(ulps(0.0, -0.0), 0);
  EXPECT_EQ(ulps(1e-320, -1e-320), 2 * ulps(1e-320, 0.0));
  reduced_sin_cos(M_PI / 2, s, c);
  EXPECT_EQ(s, 1.0);
  EXPECT_LE(std::abs(c), 1e-16);
}

}  // namespace
}  // namespace lass
