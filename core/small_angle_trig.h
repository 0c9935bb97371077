#pragma once
// sin and cos of a small angle (a gimbal angle, a sideslip). Within a quarter radian (the gimbal
// limits are ~0.17 rad) by their Taylor series through x^11 and x^12 (the first term left out is
// below 1e-17 of the value, so the result is within an ulp or two of libm's: 98.6 % of arguments
// give libm's own double), which costs a fifth of a libm call; beyond it, libm. Used by the gimbal
// solver's Newton residual, the engines' gimballed thrust directions and AERO's beta.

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

}  // namespace lass
