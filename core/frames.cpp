#include "core/frames.h"

#include <Eigen/Geometry>
#include <cmath>

#include "core/small_angle_trig.h"

namespace lass {

namespace {

Eigen::Matrix3d from_rows(const Eigen::Vector3d& r1, const Eigen::Vector3d& r2,
                          const Eigen::Vector3d& r3) {
  Eigen::Matrix3d m;
  m.row(0) = r1.transpose();
  m.row(1) = r2.transpose();
  m.row(2) = r3.transpose();
  return m;
}

}  // namespace

Eigen::Matrix3d rot1(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, c, s, 0, -s, c;
  return m;
}

Eigen::Matrix3d rot2(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  m << c, 0, -s, 0, 1, 0, s, 0, c;
  return m;
}

Eigen::Matrix3d rot3(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  m << c, s, 0, -s, c, 0, 0, 0, 1;
  return m;
}

Eigen::Matrix3d rot_axis(const Eigen::Vector3d& n, double a) {
  Eigen::Matrix3d cross;
  cross << 0, -n.z(), n.y(), n.z(), 0, -n.x(), -n.y(), n.x(), 0;
  return std::cos(a) * Eigen::Matrix3d::Identity() + (1.0 - std::cos(a)) * n * n.transpose() -
         std::sin(a) * cross;
}

Eigen::Matrix3d inertial_to_platform(double lat, double lon, double az) {
  // Local triad at the pad in F: up, east, north (right-handed: up x east = north).
  const double cl = std::cos(lat), sl = std::sin(lat);
  const double co = std::cos(lon), so = std::sin(lon);
  const Eigen::Vector3d up(cl * co, cl * so, sl);
  const Eigen::Vector3d east(-so, co, 0.0);
  const Eigen::Vector3d north(-sl * co, -sl * so, cl);
  // Z_P downrange at azimuth A_Z from north toward east; Y_P = Z_P x X_P = cos A east - sin A
  // north (for A = 90 deg: Z_P east, Y_P south, to the right of an eastward flight).
  // Figure 5 prints y_p = y' cos Az + z' sin Az, z_p = -y' sin Az + z' cos Az: with (x', y', z') =
  // (up, east, north) that is rot1(+Az), whose Z_P is -sin Az east + cos Az north (west for a due
  // east launch), so it cannot be taken literally. The text's "rotation about pi/2 - A_Z" works
  // from the triad (up, south, east): rot1(pi/2 - Az) of it is the frame below, which also equals
  // rot1(-Az) of (up, east, north).
  const double ca = std::cos(az), sa = std::sin(az);
  const Eigen::Vector3d z_p = ca * north + sa * east;
  const Eigen::Vector3d y_p = ca * east - sa * north;
  return from_rows(up, y_p, z_p);
}

Eigen::Vector3d earth_rate_platform(double rotation_rad_s, double lat, double az) {
  // Z_F . (X_P, Y_P, Z_P) from the rows of TIP: (sin lat, -sin A cos lat, cos A cos lat).
  // The OCR of 5.2.4 reads omega_ep(2) = +omega_e sin A_Z sin(90 deg - lat); with Y_P to the right
  // of the launch plane in a right-handed triad, north has a -sin A_Z component along Y_P (a due
  // east launch has Y_P south), so the consistent sign is negative.
  const double cl = std::cos(lat);
  return rotation_rad_s * Eigen::Vector3d(std::sin(lat), -std::sin(az) * cl, std::cos(az) * cl);
}

Eigen::Matrix3d earth_fixed_to_inertial(double rotation_rad_s, double time_s) {
  // The earth-fixed frame has turned +omega_e t about Z_F since launch: F = rot3(-omega t) E.
  return rot3(-rotation_rad_s * time_s);
}

EulerTrig euler_trig(const EulerAngles& e) {
  EulerTrig t;
  // Yaw and roll stay small on a launch (within 0.25 rad the series of core/small_angle_trig.h,
  // libm beyond); pitch turns through 90 deg (reduced to within pi/16 of a multiple of pi/8).
  reduced_sin_cos(e.theta_rad, t.st, t.ct);
  small_angle_sin_cos(e.psi_rad, t.sp, t.cp);
  small_angle_sin_cos(e.phi_rad, t.sf, t.cf);
  return t;
}

Eigen::Matrix3d platform_to_body(const EulerAngles& e) {
  return platform_to_body_from_trig(euler_trig(e));
}

Eigen::Matrix3d platform_to_body_from_trig(const EulerTrig& t) {
  // 5.4.1: pitch (about Y_P) first, then yaw about the new Z, then roll about body X. Body X in
  // platform is row 1: [cos psi cos theta, sin psi, -cos psi sin theta], so theta > 0 tilts the
  // nose from X_P toward -Z_P ("nose up" from the downrange-flying attitude theta = -pi/2), and
  // Table V's negative pitch angles pitch the vehicle over toward downrange +Z_P.
  // rot1(phi) rot3(psi) rot2(theta) multiplied out (the general 3x3 products cost as much as
  // the trigonometry, and this runs every minor cycle).
  const double st = t.st, ct = t.ct, sp = t.sp, cp = t.cp, sf = t.sf, cf = t.cf;
  const double sp_ct = sp * ct, sp_st = sp * st;
  Eigen::Matrix3d m;
  m << cp * ct, sp, -cp * st,                               //
      sf * st - cf * sp_ct, cf * cp, cf * sp_st + sf * ct,  //
      sf * sp_ct + cf * st, -sf * cp, cf * ct - sf * sp_st;
  return m;
}

Eigen::Matrix3d body_to_platform(const EulerAngles& e) {
  return platform_to_body(e).transpose();
}

EulerAngles euler_from_platform_to_body(const Eigen::Matrix3d& c) {
  // C(1,1) = cpsi ctheta, C(1,2) = spsi, C(1,3) = -cpsi stheta, C(2,2) = cphi cpsi,
  // C(3,2) = -sphi cpsi (1-based); cos psi >= 0 on [-pi/2, pi/2] so atan2 keeps the quadrants.
  EulerAngles e;
  e.psi_rad = std::atan2(c(0, 1), std::hypot(c(0, 0), c(0, 2)));
  e.theta_rad = std::atan2(-c(0, 2), c(0, 0));
  e.phi_rad = std::atan2(-c(2, 1), c(1, 1));
  return e;
}

EulerAngles euler_from_body_to_platform(const Eigen::Matrix3d& eb) {
  return euler_from_platform_to_body(eb.transpose());
}

Eigen::Matrix3d euler_rate_matrix(const EulerAngles& e) {
  // omega_body = phi_dot e1 + rot1(phi) psi_dot e3 + rot1(phi) rot3(psi) theta_dot e2, the rates
  // of the successive rotations carried into body axes. The sines and cosines of euler_trig, as
  // EOM's: no libm calls for the small yaw and roll.
  const EulerTrig t = euler_trig(e);
  const double sf = t.sf, cf = t.cf, sp = t.sp, cp = t.cp;
  Eigen::Matrix3d m;
  m << sp, 0, 1, cf * cp, sf, 0, -sf * cp, cf, 0;
  return m;
}

EulerRates euler_rates(const EulerAngles& e, const Eigen::Vector3d& pqr) {
  return euler_rates(euler_trig(e), pqr);
}

EulerRates euler_rates(const EulerTrig& t, const Eigen::Vector3d& pqr) {
  // Inverse of euler_rate_matrix, 5.4.3. Its roll rate p - q tan(psi) cos(phi) + r tan(psi)
  // sin(phi) is p - tan(psi) (q cos(phi) - r sin(phi)) = p - sin(psi) theta_dot: the same rate
  // from the sines and cosines already formed, without a tangent.
  const double sf = t.sf, cf = t.cf, sp = t.sp, cp = t.cp;
  const double p = pqr.x(), q = pqr.y(), r = pqr.z();
  EulerRates d;
  d.theta_rad_s = (q * cf - r * sf) / cp;
  d.psi_rad_s = q * sf + r * cf;
  d.phi_rad_s = p - sp * d.theta_rad_s;
  return d;
}

Eigen::Vector3d body_rates(const EulerAngles& e, const EulerRates& d) {
  return euler_rate_matrix(e) * Eigen::Vector3d(d.theta_rad_s, d.psi_rad_s, d.phi_rad_s);
}

Eigen::Vector3d body_angle_error(const EulerAngles& e, const EulerAngles& delta) {
  return euler_rate_matrix(e) * Eigen::Vector3d(delta.theta_rad, delta.psi_rad, delta.phi_rad);
}

Eigen::Matrix3d platform_to_plumbline(const Eigen::Vector3d& r_p, const Eigen::Vector3d& u_q) {
  const Eigen::Vector3d u_r = r_p.normalized();
  const Eigen::Vector3d u_z = u_r.cross(u_q).normalized();
  const Eigen::Vector3d u_y = u_z.cross(u_r);
  return from_rows(u_r, u_y, u_z);
}

Eigen::Matrix3d platform_to_thrust_plane(const Eigen::Vector3d& r_p, const Eigen::Vector3d& v_p) {
  const Eigen::Vector3d x = r_p.normalized();
  const Eigen::Vector3d y = v_p.cross(r_p).normalized();
  return from_rows(x, y, x.cross(y));
}

Eigen::Matrix3d platform_to_local_vertical(const Eigen::Vector3d& r_p,
                                           const Eigen::Vector3d& w_ep) {
  const Eigen::Vector3d lv3 = -r_p.normalized();
  const Eigen::Vector3d lv2 = lv3.cross(w_ep).normalized();
  return from_rows(lv2.cross(lv3), lv2, lv3);
}

Eigen::Matrix3d platform_to_wind(const Eigen::Vector3d& v_a, const Eigen::Vector3d& r_p) {
  // OCR of 5.9.3 reads PU2 = unit(PU1 x LV3); the consistent form is unit(LV3 x PU1) (see .h).
  const Eigen::Vector3d lv3 = -r_p.normalized();
  const Eigen::Vector3d pu1 = v_a.normalized();
  const Eigen::Vector3d pu2 = lv3.cross(pu1).normalized();
  return from_rows(pu1, pu2, pu1.cross(pu2));
}

Eigen::Matrix3d platform_to_readout_local(const Eigen::Vector3d& r_p, const Eigen::Vector3d& v_a) {
  const Eigen::Vector3d l1 = r_p.normalized();
  const Eigen::Vector3d l2 = v_a.cross(l1).normalized();
  return from_rows(l1, l2, l1.cross(l2));
}

Eigen::Vector3d east_unit(const Eigen::Vector3d& w_ep, const Eigen::Vector3d& r_p) {
  return w_ep.cross(r_p.normalized()).normalized();
}

Eigen::Matrix3d ecef_to_ned(double lat, double lon) {
  const double sl = std::sin(lat), cl = std::cos(lat);
  const double so = std::sin(lon), co = std::cos(lon);
  return from_rows(Eigen::Vector3d(-sl * co, -sl * so, cl), Eigen::Vector3d(-so, co, 0.0),
                   Eigen::Vector3d(-cl * co, -cl * so, -sl));
}

Eigen::Matrix3d local_to_body(const YawPitchRoll& a) {
  // READO 5.10.1 prints [Body] = rot1(phi) rot2(theta) rot3(psi) [Local Vertical].
  return rot1(a.roll_rad) * rot2(a.pitch_rad) * rot3(a.yaw_rad);
}

YawPitchRoll yaw_pitch_roll_from_local_to_body(const Eigen::Matrix3d& c) {
  // C(1,1) = ctheta cpsi, C(1,2) = ctheta spsi, C(1,3) = -stheta, C(2,3) = sphi ctheta,
  // C(3,3) = cphi ctheta (1-based).
  YawPitchRoll a;
  a.yaw_rad = std::atan2(c(0, 1), c(0, 0));
  a.pitch_rad = std::atan2(-c(0, 2), std::hypot(c(0, 0), c(0, 1)));
  a.roll_rad = std::atan2(c(1, 2), c(2, 2));
  return a;
}

}  // namespace lass
