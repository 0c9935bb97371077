#pragma once
// std::remainder(x, period) without the libm call where it is the identity: for |x| <= period / 2
// the quotient rounds to 0 (a tie to even at exactly one half), so the remainder is x itself,
// bit for bit (-0 included). NaN, infinities and larger |x| go to libm.

#include <cmath>

namespace lass {

inline double remainder_of(double x, double period) {
  return std::abs(x) <= 0.5 * period ? x : std::remainder(x, period);
}

}  // namespace lass
