// core/small_angle_trig.h: the series stand in for libm near zero (within 2 ulp of it), give
// libm's own value outside their range, and keep atan2's signs and zeros.
#include "core/small_angle_trig.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>

namespace lass {
namespace {

std::int64_t ulps(double a, double b) {
  return std::llabs(std::bit_cast<std::int64_t>(a) - std::bit_cast<std::int64_t>(b));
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
  for (double x = -0.25; x <= 0.25; x += 1.0 / 1024) {
    double s, c;
    small_angle_sin_cos(x, s, c);
    EXPECT_LE(ulps(s, std::sin(x)), 2) << x;
    EXPECT_LE(ulps(c, std::cos(x)), 2) << x;
  }
}

}  // namespace
}  // namespace lass
