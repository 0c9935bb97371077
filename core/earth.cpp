#include "core/earth.h"

#include <algorithm>
#include <cmath>

#include "core/constants.h"
#include "core/remainder.h"

namespace lass {

EarthModel EarthModel::lass_default() {
  EarthModel e;
  // Table II: SMU, SEROT, SRMEAN. The seed prints no values; these are the lead's choices.
  // mu = 1.4076539e16 ft^3/s^2 is 3.986032e14 m^3/s^2, the 1960s value (WGS-84: 3.986004418e14,
  // 7e-6 lower).
  e.mu_ft3_s2 = 1.4076539e16;
  e.rotation_rad_s = 7.292115e-5;
  e.mean_radius_ft = 6371000.0 * kFtPerM;
  // PBC (5.9.3) names the Fischer ellipsoid: Fischer 1960 (Mercury datum), a = 6,378,166 m,
  // f = 1/298.3. EOM's oblate altitude (5.4.3) uses it.
  e.equatorial_radius_ft = 6378166.0 * kFtPerM;
  e.flattening = 1.0 / 298.3;
  e.j2 = 0.0;  // EOM's AUGRAV is inverse square
  return e;
}

EarthModel EarthModel::wgs84() {
  EarthModel e;
  e.mu_ft3_s2 = 3.986004418e14 * kFtPerM * kFtPerM * kFtPerM;
  e.rotation_rad_s = 7.292115e-5;
  e.mean_radius_ft = 6371008.8 * kFtPerM;  // IUGG mean radius R1 of WGS-84
  e.equatorial_radius_ft = 6378137.0 * kFtPerM;
  e.flattening = 1.0 / 298.257223563;
  e.j2 = 1.08262668e-3;  // -sqrt(5) * C20bar of EGM96 (zero tide)
  return e;
}

Eigen::Vector3d gravity_acceleration(const EarthModel& earth, const Eigen::Vector3d& r_ft,
                                     const Eigen::Vector3d& pole_unit) {
  const double r2 = r_ft.squaredNorm();
  const double r = std::sqrt(r2);
  Eigen::Vector3d a = -earth.mu_ft3_s2 / (r2 * r) * r_ft;
  if (earth.j2 != 0.0) {
    // Gradient of -mu J2 Re^2 P2(z/r) / r^3 with P2(s) = (3 s^2 - 1) / 2; with pole_unit = Z it
    // is the familiar [(1 - 5 s^2) x, (1 - 5 s^2) y, (3 - 5 s^2) z] form.
    const double z = r_ft.dot(pole_unit);
    const double s2 = z * z / r2;
    const double re2 = earth.equatorial_radius_ft * earth.equatorial_radius_ft;
    const double k = -1.5 * earth.j2 * earth.mu_ft3_s2 * re2 / (r2 * r2 * r);
    a += k * ((1.0 - 5.0 * s2) * r_ft + 2.0 * z * pole_unit);
  }
  return a;
}

double gravity_potential(const EarthModel& earth, const Eigen::Vector3d& r_ft,
                         const Eigen::Vector3d& pole_unit) {
  const double r = r_ft.norm();
  const double s = r_ft.dot(pole_unit) / r;
  const double re_r = earth.equatorial_radius_ft / r;
  return earth.mu_ft3_s2 / r * (1.0 - earth.j2 * re_r * re_r * 0.5 * (3.0 * s * s - 1.0));
}

double gravity_magnitude(const EarthModel& earth, double radius_ft) {
  return earth.mu_ft3_s2 / (radius_ft * radius_ft);
}

namespace {

// r(lat_c) of the meridian ellipse x^2/a^2 + z^2/b^2 = 1: b / sqrt(1 - e^2 cos^2 lat_c).
// 5.4.3 calls R_eq "the mean earth radius at the equator": the equatorial radius.
double surface_radius_from_cos2(const EarthModel& earth, double cos2_lat) {
  const double f = earth.flattening;
  return earth.equatorial_radius_ft * (1.0 - f) / std::sqrt(1.0 - f * (2.0 - f) * cos2_lat);
}

}  // namespace

double oblate_surface_radius_ft(const EarthModel& earth, double geocentric_latitude_rad) {
  const double c = std::cos(geocentric_latitude_rad);
  return surface_radius_from_cos2(earth, c * c);
}

double geocentric_latitude(const Eigen::Vector3d& r, const Eigen::Vector3d& pole_unit) {
  const double z = r.dot(pole_unit);
  const double p = (r - z * pole_unit).norm();
  return std::atan2(z, p);
}

double oblate_altitude_ft(const EarthModel& earth, const Eigen::Vector3d& r_ft,
                          const Eigen::Vector3d& pole_unit) {
  // cos^2 lat_c = 1 - (r . pole)^2 / r^2, without the latitude itself (every minor cycle).
  const double r2 = r_ft.squaredNorm();
  if (!(r2 > 0)) return -surface_radius_from_cos2(earth, 1.0);
  const double z = r_ft.dot(pole_unit);
  return std::sqrt(r2) - surface_radius_from_cos2(earth, std::max(0.0, 1.0 - z * z / r2));
}

double wrap_pi(double angle_rad) {
  double a = remainder_of(angle_rad, 2.0 * kPi);  // [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

GeocentricPosition geocentric_from_inertial(const Eigen::Vector3d& r_f_ft, double rotation_rad_s,
                                            double time_s) {
  GeocentricPosition g;
  g.radius_ft = r_f_ft.norm();
  g.latitude_rad = std::atan2(r_f_ft.z(), std::hypot(r_f_ft.x(), r_f_ft.y()));
  g.longitude_rad = wrap_pi(std::atan2(r_f_ft.y(), r_f_ft.x()) - rotation_rad_s * time_s);
  return g;
}

Eigen::Vector3d inertial_from_geocentric(const GeocentricPosition& position, double rotation_rad_s,
                                         double time_s) {
  // The earth has turned omega_e t east since launch: inertial longitude = earth-fixed + omega_e t.
  const double lon = position.longitude_rad + rotation_rad_s * time_s;
  const double c = std::cos(position.latitude_rad);
  return position.radius_ft *
         Eigen::Vector3d(c * std::cos(lon), c * std::sin(lon), std::sin(position.latitude_rad));
}

Eigen::Vector3d ecef_from_geodetic(const Geodetic& g, double equatorial_radius_ft,
                                   double flattening) {
  const double e2 = flattening * (2.0 - flattening);
  const double sl = std::sin(g.latitude_rad), cl = std::cos(g.latitude_rad);
  const double n = equatorial_radius_ft / std::sqrt(1.0 - e2 * sl * sl);  // prime-vertical radius
  return Eigen::Vector3d((n + g.height_ft) * cl * std::cos(g.longitude_rad),
                         (n + g.height_ft) * cl * std::sin(g.longitude_rad),
                         (n * (1.0 - e2) + g.height_ft) * sl);
}

Eigen::Vector3d ecef_from_geodetic(const Geodetic& g, const EarthModel& earth) {
  return ecef_from_geodetic(g, earth.equatorial_radius_ft, earth.flattening);
}

Geodetic geodetic_from_ecef(const Eigen::Vector3d& r_ft, double equatorial_radius_ft,
                            double flattening) {
  const double a = equatorial_radius_ft;
  const double b = a * (1.0 - flattening);
  const double e2 = flattening * (2.0 - flattening);
  const double ep2 = e2 / (1.0 - e2);
  const double p = std::hypot(r_ft.x(), r_ft.y());
  const double z = r_ft.z();

  Geodetic g;
  g.longitude_rad = (p > 0.0) ? std::atan2(r_ft.y(), r_ft.x()) : 0.0;
  // Bowring (1976): from the parametric latitude u (tan u = (1 - f) tan lat) a closed form gives
  // lat; one pass is good to ~1e-10 rad near the surface, and repeating it converges in 2-3.
  double u = std::atan2(z, (1.0 - flattening) * p);
  double lat = 0.0;
  for (int i = 0; i < 10; ++i) {
    const double su = std::sin(u), cu = std::cos(u);
    const double next = std::atan2(z + ep2 * b * su * su * su, p - e2 * a * cu * cu * cu);
    const bool done = i > 0 && std::abs(next - lat) < 1e-15;
    lat = next;
    if (done) break;
    u = std::atan2((1.0 - flattening) * std::sin(lat), std::cos(lat));
  }
  g.latitude_rad = lat;
  const double sl = std::sin(lat);
  // Height without dividing by cos(lat): valid at the poles and on the equator.
  g.height_ft = p * std::cos(lat) + z * sl - a * std::sqrt(1.0 - e2 * sl * sl);
  return g;
}

Geodetic geodetic_from_ecef(const Eigen::Vector3d& r_ft, const EarthModel& earth) {
  return geodetic_from_ecef(r_ft, earth.equatorial_radius_ft, earth.flattening);
}

}  // namespace lass
