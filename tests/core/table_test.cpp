#include "core/table.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace lass {
namespace {

TEST(Table1D, InterpolatesInsideAndExtendsOrHoldsOutside) {
  const Table1D lin({0, 10, 20}, {0, 100, 50}, Extrapolation::kLinear);
  EXPECT_DOUBLE_EQ(lin(5), 50);
  EXPECT_DOUBLE_EQ(lin(15), 75);
  EXPECT_DOUBLE_EQ(lin(30), 0);  // end segment slope -5 per unit
  EXPECT_DOUBLE_EQ(lin(-10), -100);
  const Table1D hold({0, 10, 20}, {0, 100, 50}, Extrapolation::kHold);
  EXPECT_DOUBLE_EQ(hold(30), 50);
  EXPECT_DOUBLE_EQ(hold(-10), 0);
}

TEST(Table1D, RejectsNonMonotonicBreakPoints) {
  EXPECT_THROW(Table1D({0, 10, 10}, {1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(Table1D({0, 10}, {1}), std::invalid_argument);
}

// with_values puts other values on the same break points: a point located in one table gives
// each the value its own lookup does; tables on equal but separate break points do not share.
TEST(Table1D, TablesOnOneAxisShareALocatedPoint) {
  const Table1D a({0, 10, 20, 35}, {0, 100, 50, 7}, Extrapolation::kHold);
  const Table1D b = a.with_values({3, -1, 8, 2});
  const Table1D c({0, 10, 20, 35}, {3, -1, 8, 2}, Extrapolation::kHold);
  EXPECT_TRUE(a.shares_breaks(b));
  EXPECT_FALSE(a.shares_breaks(c));
  EXPECT_EQ(b.x(), a.x());
  std::size_t hint = 2;
  for (double x : {-5.0, 0.0, 4.0, 10.0, 19.9, 20.0, 30.0, 35.0, 50.0}) {
    const Table1D::Point p = a.locate(x, hint);
    EXPECT_EQ(a.at(p), a(x)) << x;
    EXPECT_EQ(b.at(p), b(x)) << x;
    EXPECT_EQ(b(x), c(x)) << x;
  }
  EXPECT_THROW(a.with_values({1, 2}), std::invalid_argument);
  const Table1D one({4}, {9});
  EXPECT_EQ(one(123), 9);
  EXPECT_TRUE(Table1D().empty());
  EXPECT_TRUE(Table1D().x().empty());
}

TEST(Table2D, BilinearOnCornersAndCentre) {
  const Table2D t({0, 10}, {1, 3}, {0, 2, 10, 12}, Extrapolation::kHold, Extrapolation::kHold);
  EXPECT_DOUBLE_EQ(t(0, 1), 0);
  EXPECT_DOUBLE_EQ(t(10, 3), 12);
  EXPECT_DOUBLE_EQ(t(5, 2), 6);
  EXPECT_DOUBLE_EQ(t(20, 5), 12);  // held in both axes
  EXPECT_DOUBLE_EQ(Table2D::constant(-1.5)(33, 7), -1.5);
}

}  // namespace
}  // namespace lass
