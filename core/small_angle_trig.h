#pragma once
// sin and cos of a small angle (a gimbal angle, a sideslip). Within a quarter radian (the gimbal
// limits are ~0.17 rad) by their Taylor series through x^11 and x^12 (the first term left out is
// below 1e-17 of the value, so the result is within an ulp or two of libm's: 98.6 % of arguments
// give libm's own double), which costs a fifth of a libm call; beyond it, libm. Used by the gimbal
// solver's Newton residual, the engines' gimballed thrust directions and AERO's beta; reduced to
// such an angle, for the attitude's pitch. The same for atan2 near the x axis (AERO's alpha and
// beta in flight).

#include <array>
#include <cmath>

namespace lass {

inline void small_angle_sin_cos(double x, double& s, double& c) {
  if (!(std::abs(x) <= 0.25)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  // Estrin's scheme (the powers z, z^2, z^4 side by side) rather than Horner's: the terms add in
  // three levels instead of six, which shortens the chain every caller waits on (the same
  // accuracy: tested within an ulp of libm).
  const double z = x * x, z2 = z * z, z4 = z2 * z2;
  const double ps = ((-1.0 / 6 + z * (1.0 / 120)) + z2 * (-1.0 / 5040 + z * (1.0 / 362880))) +
                    z4 * (-1.0 / 39916800);
  const double pc = ((-0.5 + z * (1.0 / 24)) + z2 * (-1.0 / 720 + z * (1.0 / 40320))) +
                    z4 * (-1.0 / 3628800 + z * (1.0 / 479001600));
  s = x + (x * z) * ps;
  c = 1 + z * pc;
}

// sin and cos of any angle within 64 rad (an attitude's pitch, which turns through 90 deg):
// reduced to d = x - k pi/8, |d| <= pi/16, the series above for d and the angle sum with sin and
// cos of k pi/8 (exactly rounded constants). pi/8 = P1 + P2 + P3 + 1e-35 with P1 and P2 of 30
// bits (Cody and Waite), so k P1, x - k P1 and k P2 are exact and d is within an ulp of the true
// one, also next to a zero of sin or cos; the result is within 4 ulp of libm's, inline, in about
// two thirds of a libm call's instructions (a zero keeps no sign: sin -0 is +0, as the series'
// own). Beyond 64 rad, libm.
inline void reduced_sin_cos(double x, double& s, double& c) {
  if (!(std::abs(x) <= 64.0)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  constexpr double kP1 = 0.39269908145070076, kP2 = 2.4802339479088054e-10,
                   kP3 = 1.2925457454485263e-19;                        // pi/8 = P1 + P2 + P3
  constexpr double kS1 = 0.3826834323650898, kC1 = 0.9238795325112867;  // sin, cos pi/8
  constexpr double kR2 = 0.7071067811865476;                            // sin pi/4
  static constexpr std::array<double, 16> kSin = {0, kS1,  kR2,  kC1,  1,  kC1,  kR2,  kS1,
                                                  0, -kS1, -kR2, -kC1, -1, -kC1, -kR2, -kS1};
  const double kd = x * 2.5464790894703255;                     // x / (pi/8)
  const int k = static_cast<int>(kd + (kd >= 0 ? 0.5 : -0.5));  // nearest, no libm call
  const double d = ((x - k * kP1) - k * kP2) - k * kP3;
  double sd, cd;
  small_angle_sin_cos(d, sd, cd);
  const double sk = kSin[static_cast<unsigned>(k) & 15u],
               ck = kSin[static_cast<unsigned>(k + 4) & 15u];
  s = sk * cd + ck * sd;
  c = ck * cd - sk * sd;
}

// atan2(y, x) for |y| <= x / 4 (within 14 deg of the +x axis) by the series of atan(y / x)
// through the 27th power (the first term left out is below 1e-18 of the value; the quotient's
// rounding dominates, within an ulp or two of libm's); elsewhere, libm.
inline double small_angle_atan2(double y, double x) {
  if (!(x > 0 && std::abs(y) <= 0.25 * x)) return std::atan2(y, x);
  if (y == 0) return y;  // atan2's signed zero (the series would give +0 for -0)
  // atan t = t + t z p(z), z = t^2, p = sum a_n z^(n-1), a_n = (-1)^n / (2n + 1), n = 1..13, by
  // Estrin's scheme (pairs, then pairs of pairs with z^2, z^4, z^8): four levels, not thirteen.
  static constexpr std::array<double, 13> a = [] {
    std::array<double, 13> c{};
    for (int n = 1; n <= 13; ++n) c[n - 1] = (n % 2 ? -1.0 : 1.0) / (2 * n + 1);
    return c;
  }();
  const double t = y / x, z = t * t, z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
  const double p01 = (a[0] + a[1] * z) + z2 * (a[2] + a[3] * z);
  const double p23 = (a[4] + a[5] * z) + z2 * (a[6] + a[7] * z);
  const double p45 = (a[8] + a[9] * z) + z2 * (a[10] + a[11] * z);
  const double p = (p01 + z4 * p23) + z8 * (p45 + z4 * a[12]);
  return t + t * z * p;
}

}  // namespace lass
