// AERO (5.5.1, 5.5.2): aerodynamic state, forces and moments, heating.
#include "core/aero.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/constants.h"
#include "core/small_angle_trig.h"

namespace lass {
namespace {

// 5.5.2: beta is set to zero when V_AB4 < 3 ft/s and |V_AB2| < 0.01 ft/s.
constexpr double kBetaMinAirspeedFps = 3.0;
constexpr double kBetaMinSideVelocityFps = 0.01;
constexpr double kHeatingMinAirspeedFps = 10.0;
// A cross product this small relative to |V||R| leaves the thrust plane undefined.
constexpr double kParallelTolerance = 1e-12;

// Unit horizontal direction for the thrust-plane frame. For V x R well defined this is the
// seed's U_ZTP = U_XTP x UNIT(V_P x R_P) (which equals the unit horizontal part of V_P); when
// V_P is vertical (or zero) fall back on the horizontal part of `fallback`, else zero.
Eigen::Vector3d downrange_axis(const Eigen::Vector3d& r, const Eigen::Vector3d& u_x,
                               const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  const Eigen::Vector3d vxr = v.cross(r);
  const double n = vxr.norm();
  if (n > kParallelTolerance * v.norm() * r.norm() && n > 0) return u_x.cross(vxr / n);
  const Eigen::Vector3d h = fallback - fallback.dot(u_x) * u_x;
  const double hn = h.norm();
  return hn > kParallelTolerance * fallback.norm() && hn > 0 ? Eigen::Vector3d(h / hn)
                                                             : Eigen::Vector3d::Zero();
}

}  // namespace

double heating_rate_btu_ft2_s(double density_ratio, double airspeed_fps) {
  if (airspeed_fps < kHeatingMinAirspeedFps) return 0.0;
  // OCR of 5.5.2 reads QQ1 = 3.15 log(V/26000), Q-dot = 17600 [[AN3]^QQ1]^(1/2). The constants
  // are those of the Detra-Kemp-Riddell stagnation heating correlation for a 1 ft nose radius,
  // Q-dot = 17600 sqrt(rho/rho_SL) (V/26000)^3.15, i.e. Q-dot = 17600 sqrt(AN3) exp(QQ1).
  return 17600.0 * std::sqrt(std::max(density_ratio, 0.0)) * std::pow(airspeed_fps / 26000.0, 3.15);
}

double heating_rate_bound_btu_ft2_s(double density_ratio, double airspeed_fps) {
  const double x = airspeed_fps / 26000.0;
  return 17600.0 * std::sqrt(std::max(density_ratio, 0.0)) * (x * x * x * std::max(1.0, x)) *
         (1.0 + 1e-9);
}

AeroOutput aero(const AeroInput& in, const AtmosphereSample& atmosphere, const AeroTables& tables,
                const MassPoint& cg) {
  AeroOutput o;
  aero(in, atmosphere, tables, cg, o);
  return o;
}

void aero(const AeroInput& in, const AtmosphereSample& atmosphere, const AeroTables& tables,
          const MassPoint& cg, AeroOutput& o) {
  o.altitude_ft = in.altitude_ft;
  o.pressure_psf = atmosphere.pressure_psf;
  o.density_ratio = atmosphere.density_ratio;
  o.position_platform_ft = in.position_platform_ft;
  o.velocity_platform_fps = in.velocity_platform_fps;
  const Eigen::Vector3d& r = in.position_platform_ft;
  const Eigen::Vector3d& v = in.velocity_platform_fps;

  // Air-relative velocity, 5.5.2: V_A = V_P - W_EP x R_P. The seed's gamma_R subtracts the
  // launch pad's velocity SV_LPP instead (exact only on the pad); the exact V_A is used here,
  // less the wind V_W (calm: zero, and x - 0 == x, so a calm run is the windless one).
  o.air_velocity_platform_fps = v - in.earth_rate_platform_rad_s.cross(r) - in.wind_platform_fps;
  const Eigen::Vector3d& va = o.air_velocity_platform_fps;

  // Body air velocity, alpha and beta.
  o.air_velocity_body_fps = in.body_from_platform * va;
  const Eigen::Vector3d& vb = o.air_velocity_body_fps;
  o.airspeed_fps = vb.norm();
  o.alpha_rad = small_angle_atan2(vb.z(), vb.x());
  // 5.5.2 gives tan(beta) = V_AB2 cos(alpha) / V_AB1 = V_AB2 / sqrt(V_AB1^2 + V_AB3^2) for
  // |alpha| < 90 deg, i.e. beta = asin(V_AB2 / V_AB4). The seed's form divides by zero at
  // alpha = +-90 deg and, with a principal-value arctangent, flips sign for V_AB1 < 0; the atan2
  // form below is the same angle at any attitude.
  const bool no_sideslip =
      o.airspeed_fps < kBetaMinAirspeedFps && std::abs(vb.y()) < kBetaMinSideVelocityFps;
  // sqrt(x^2 + z^2) for hypot: air speeds are far from overflow and underflow, and sqrt is one
  // instruction where hypot is a libm call (the two can differ in the last bit).
  o.beta_rad =
      no_sideslip ? 0.0 : small_angle_atan2(vb.y(), std::sqrt(vb.x() * vb.x() + vb.z() * vb.z()));

  o.mach = atmosphere.speed_of_sound_fps > 0 ? o.airspeed_fps / atmosphere.speed_of_sound_fps : 0.0;
  o.q_psf = 0.5 * atmosphere.density_slug_ft3 * o.airspeed_fps * o.airspeed_fps;

  Table2D::Hint fresh;
  aero_coefficients(tables, o.alpha_rad * kRadToDeg, o.beta_rad * kRadToDeg, o.mach,
                    in.body_rates_rad_s, o.airspeed_fps, in.table_hint ? *in.table_hint : fresh,
                    o.coefficients);
  // The data set's multipliers (1: the tables as written; x * 1.0 == x), a dispersion's knobs.
  o.coefficients.cx *= tables.axial_force_scale;
  o.coefficients.cz *= tables.normal_force_scale;
  const AeroCoefficients& c = o.coefficients;
  const AeroReference& ref = tables.reference;
  const double qs = o.q_psf * ref.area_ft2;  // F_D = q S(K)
  o.force_body_lbf = qs * Eigen::Vector3d(c.cx, c.cy, c.cz);

  // Moments about the CG of the force acting at the reference point plus the coefficient moments:
  // M_CG = M_REF + (REF - CG) x F = M_REF - D x F, D = CG - REF. The OCR of 5.5.2 reads
  // M_AB1 = qS [Cyo D3 - Czo D2], without the rolling-moment term, although COEF returns C_l;
  // the consistent form adds C_l b.
  const Eigen::Vector3d d = cg.cg_ft - ref.moment_ref_ft;
  o.moment_body_ftlbf = qs * Eigen::Vector3d(c.cl * ref.span_ft + c.cy * d.z() - c.cz * d.y(),
                                             c.cm * ref.chord_ft + c.cz * d.x() - c.cx * d.z(),
                                             c.cn * ref.span_ft - c.cy * d.x() + c.cx * d.y());
  o.static_moment_body_ftlbf =
      o.moment_body_ftlbf - qs * Eigen::Vector3d(c.cl_rate * ref.span_ft, c.cm_rate * ref.chord_ft,
                                                 c.cn_rate * ref.span_ft);
}

ThrustPlaneRates AeroOutput::thrust_plane_rates() const {
  const Eigen::Vector3d &r = position_platform_ft, &v = velocity_platform_fps,
                        &va = air_velocity_platform_fps;
  const double rn = r.norm();
  const Eigen::Vector3d u_x = rn > 0 ? Eigen::Vector3d(r / rn) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d u_z = downrange_axis(r, u_x, v, va);
  return {v.dot(u_x), v.dot(u_z), va.dot(u_x), va.dot(u_z)};
}

}  // namespace lass
