#pragma once
// sin and cos of a small angle (a gimbal angle, a sideslip). Within a quarter radian (the gimbal
// limits are ~0.17 rad) by their Taylor series through x^11 and x^12 (the first term left out is
// below 1e-17 of the value, so the result is within an ulp or two of libm's: 98.6 % of arguments
// give libm's own double), which costs a fifth of a libm call; beyond it, libm. Used by the gimbal
// solver's Newton residual, the engines' gimballed thrust directions and AERO's beta. The same for
// atan2 near the x axis (AERO's alpha and beta in flight).

#include <array>
#include <cmath>

namespace lass {

inline void small_angle_sin_cos(double x, double& s, double& c) {
  if (!(std::abs(x) <= 0.25)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  const double z = x * x;
  s = x + x * z *
              (-1.0 / 6 +
               z * (1.0 / 120 + z * (-1.0 / 5040 + z * (1.0 / 362880 + z * (-1.0 / 39916800)))));
  c = 1 + z * (-0.5 + z * (1.0 / 24 +
                           z * (-1.0 / 720 +
                                z * (1.0 / 40320 + z * (-1.0 / 3628800 + z * (1.0 / 479001600))))));
}

// atan2(y, x) for |y| <= x / 4 (within 14 deg of the +x axis) by the series of atan(y / x)
// through the 27th power (the first term left out is below 1e-18 of the value; the quotient's
// rounding dominates, within an ulp or two of libm's); elsewhere, libm.
inline double small_angle_atan2(double y, double x) {
  if (!(x > 0 && std::abs(y) <= 0.25 * x)) return std::atan2(y, x);
  if (y == 0) return y;  // atan2's signed zero (the series would give +0 for -0)
  // (-1)^n / (2n + 1), n = 13 down to 1: atan t = t + t z (-1/3 + z (1/5 - z (1/7 ...))), z = t^2.
  static constexpr std::array<double, 13> kSeries = [] {
    std::array<double, 13> c{};
    for (int n = 13; n >= 1; --n) c[13 - n] = (n % 2 ? -1.0 : 1.0) / (2 * n + 1);
    return c;
  }();
  const double t = y / x, z = t * t;
  double p = 0;
  for (const double c : kSeries) p = p * z + c;
  return t + t * z * p;
}

}  // namespace lass
