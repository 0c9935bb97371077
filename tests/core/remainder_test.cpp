// remainder_of: the same double as std::remainder for every argument (bits compared).
#include "core/remainder.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/constants.h"

namespace lass {
namespace {

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

TEST(RemainderOf, SameBitsAsStdRemainder) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double period : {360.0, 2.0 * kPi}) {
    const double h = 0.5 * period;
    std::vector<double> xs = {0.0,
                              -0.0,
                              1e-300,
                              -1e-300,
                              1.0,
                              -1.0,
                              h,
                              -h,
                              std::nextafter(h, 0.0),
                              std::nextafter(h, inf),
                              std::nextafter(-h, 0.0),
                              std::nextafter(-h, -inf),
                              period,
                              -period,
                              1.5 * period,
                              -1.5 * period,
                              2.5 * period,
                              7.3 * period,
                              1e300,
                              inf,
                              -inf};
    for (double x = -3.0 * period; x <= 3.0 * period; x += period / 97.0) xs.push_back(x);
    for (const double x : xs)
      EXPECT_EQ(bits(remainder_of(x, period)), bits(std::remainder(x, period)))
          << "x = " << x << ", period = " << period;
    EXPECT_TRUE(std::isnan(remainder_of(nan, period)));
  }
  // The shortcut is the identity: a half period itself stays (a tie rounds the quotient to 0).
  EXPECT_EQ(remainder_of(180.0, 360.0), 180.0);
  EXPECT_EQ(remainder_of(-180.0, 360.0), -180.0);
  EXPECT_EQ(remainder_of(190.0, 360.0), -170.0);
}

}  // namespace
}  // namespace lass
