#pragma once
// Coordinate frames of LASS: earth-inertial F and platform P (INITIA, 5.2.3-5.2.4), body and Euler
// angles (EOM, 5.4.1, 5.4.3), the AUTOP1 body-difference transform (5.7.2), the guidance
// plumbline (GUIDAN/TARGET, 5.3.3, 5.9.2), thrust plane (AERO, 5.5.2), local vertical and wind
// axes (PBC, 5.9.3), READO's local frame (5.10.1) and geodetic NED (NESC check cases).
//
// Matrix convention, everywhere in this file: a function named a_to_b returns the direction-cosine
// matrix M whose ROWS are b's unit axes expressed in a, so v_b = M * v_a and v_a = M^T * v_b.
// Frames built from vectors (plumbline, thrust plane, ...) are undefined when their defining cross
// product vanishes (noted per function); the row is then zero and the matrix not orthonormal.
// Derivations and the OCR sign questions: docs/models/earth-and-frames.md.

#include <Eigen/Core>

namespace lass {

// Passive (frame) rotations: the frame turns by +a about axis 1, 2 or 3 (right-handed); the
// matrix maps a fixed vector's old components to its new ones.
//   rot1(a) = [[1,0,0],[0,c,s],[0,-s,c]], rot2(a) = [[c,0,-s],[0,1,0],[s,0,c]],
//   rot3(a) = [[c,s,0],[-s,c,0],[0,0,1]].
Eigen::Matrix3d rot1(double a);
Eigen::Matrix3d rot2(double a);
Eigen::Matrix3d rot3(double a);
// Passive rotation by a about the unit axis n: cos a I + (1 - cos a) n n^T - sin a [n x].
Eigen::Matrix3d rot_axis(const Eigen::Vector3d& n_unit, double a);

// TIP (INITIA, 5.2.3): r_P = TIP * r_F. Rows: X_P = up through the pad at t = 0 (geocentric
// radial), Y_P = Z_P x X_P (right of the launch plane), Z_P = downrange horizontal at azimuth A_Z
// (from north, positive east). Equal to rot1(-A_Z) * rot2(-lat) * rot3(lon).
Eigen::Matrix3d inertial_to_platform(double pad_geocentric_latitude_rad, double pad_longitude_rad,
                                     double launch_azimuth_rad);

// WEP (INITIA, 5.2.4): the earth rate in platform coordinates, = TIP * (omega_e Z_F):
// omega_e [sin lat, -sin A_Z cos lat, cos A_Z cos lat].
Eigen::Vector3d earth_rate_platform(double rotation_rad_s, double pad_geocentric_latitude_rad,
                                    double launch_azimuth_rad);

// Earth-fixed (Greenwich, ECEF) to F at time t since launch: rot3(-omega_e t), so
// r_F = M * r_E. (READO 5.10.1 prints R_LSI = R_LSE [M]; read as M * R_LSE, a column vector.)
Eigen::Matrix3d earth_fixed_to_inertial(double rotation_rad_s, double time_s);

// Euler angles of EOM (5.4.1, 5.4.3): theta about Y_P first ("Y platform rotation", nose up
// positive), psi about the new Z ("Z line of nodes", nose right), phi about body X (right wing
// down). Body = platform when all are 0 (at launch the nose points up along X_P).
struct EulerAngles {
  double theta_rad = 0;  // ETHETA
  double psi_rad = 0;    // EPSI
  double phi_rad = 0;    // EPHI
};

struct EulerRates {
  double theta_rad_s = 0;
  double psi_rad_s = 0;
  double phi_rad_s = 0;
};

// sin and cos of the three Euler angles, formed once per attitude for C_bp and the Euler rates
// (which then skip the work they would repeat, with the same values); the Euler-rate matrix of
// AUTOP1's body-angle errors takes the same ones.
struct EulerTrig {
  double st = 0, ct = 1;  // theta
  double sp = 0, cp = 1;  // psi
  double sf = 0, cf = 1;  // phi
};
EulerTrig euler_trig(const EulerAngles& e);

// C_bp = rot1(phi) * rot3(psi) * rot2(theta): v_body = C_bp * v_platform.
Eigen::Matrix3d platform_to_body(const EulerAngles& e);
Eigen::Matrix3d platform_to_body_from_trig(const EulerTrig& t);  // the same, t = euler_trig(e)
// EB(3,3) of 5.4.1: body -> platform, = C_bp^T; its columns are the body axes in platform.
Eigen::Matrix3d body_to_platform(const EulerAngles& e);

// Inverse of platform_to_body (PUC extraction of 5.9.3): sin psi = C_bp(1,2),
// -tan theta = C_bp(1,3) / C_bp(1,1), -tan phi = C_bp(3,2) / C_bp(2,2) (1-based), with atan2.
// theta, phi in (-pi, pi], psi in [-pi/2, pi/2]; singular at psi = +-pi/2 (theta, phi then share
// one axis and the split returned is arbitrary).
EulerAngles euler_from_platform_to_body(const Eigen::Matrix3d& c_bp);
// The same from EB (body -> platform).
EulerAngles euler_from_body_to_platform(const Eigen::Matrix3d& eb);

// Body rates [P, Q, R] = M * [theta_dot, psi_dot, phi_dot]:
//   M = [[sin psi, 0, 1], [cos phi cos psi, sin phi, 0], [-sin phi cos psi, cos phi, 0]].
Eigen::Matrix3d euler_rate_matrix(const EulerAngles& e);
// 5.4.3: theta_dot = (Q cos phi - R sin phi) / cos psi, psi_dot = Q sin phi + R cos phi,
// phi_dot = P - Q tan psi cos phi + R tan psi sin phi (formed as P - sin psi theta_dot).
// Singular at psi = +-pi/2.
EulerRates euler_rates(const EulerAngles& e, const Eigen::Vector3d& body_rates_rad_s);
// The same from t = euler_trig(e) (identical results).
EulerRates euler_rates(const EulerTrig& t, const Eigen::Vector3d& body_rates_rad_s);
Eigen::Vector3d body_rates(const EulerAngles& e, const EulerRates& rates);

// AUTOP1 (5.7.2): desired body-angle changes from Euler-angle differences at the current
// attitude e, returned as a body-axis vector [phi_err (X, roll), theta_err (Y, pitch),
// psi_err (Z, yaw)]:
//   theta_err = d_theta cos phi cos psi + d_psi sin phi,
//   psi_err = -d_theta sin phi cos psi + d_psi cos phi,  phi_err = d_theta sin psi + d_phi;
// i.e. euler_rate_matrix(e) * [d_theta, d_psi, d_phi], exact to first order in the differences.
Eigen::Vector3d body_angle_error(const EulerAngles& e, const EulerAngles& delta);

// Plumbline / guidance frame (GUIDAN 5.3.1, 5.3.3): rows U_RP = unit(R_P),
// U_YP = U_ZP x U_RP, U_ZP = unit(U_RP x U_q) (X_G up, Y_G, Z_G downrange). The seed writes
// U_ZP = U_RP x U_q without UNIT; it is normalised here because R_P is not exactly normal to
// U_q off the orbit plane. Undefined when R_P is parallel to U_q.
Eigen::Matrix3d platform_to_plumbline(const Eigen::Vector3d& r_p, const Eigen::Vector3d& u_q);

// Thrust-plane frame (AERO 5.5.2): rows U_XTP = unit(R_P), U_YTP = unit(V_P x R_P),
// U_ZTP = U_XTP x U_YTP (radial, orbit normal to the right, horizontal along V_P).
// Undefined when V_P is parallel to R_P.
Eigen::Matrix3d platform_to_thrust_plane(const Eigen::Vector3d& r_p, const Eigen::Vector3d& v_p);

// Local vertical (PBC 5.9.3, [LV]): rows LV1 = LV2 x LV3 (north), LV2 = unit(LV3 x W_EP)
// (east), LV3 = -unit(R_P) (down, geocentric). Undefined on the rotation axis.
Eigen::Matrix3d platform_to_local_vertical(const Eigen::Vector3d& r_p, const Eigen::Vector3d& w_ep);

// Wind axes (PBC 5.9.3, [PU]): rows PU1 = unit(V_A), PU2 = unit(LV3 x PU1) (right of the
// airspeed), PU3 = PU1 x PU2 (down in level flight), with LV3 = -unit(R_P). The OCR prints
// PU2 = PU1 x LV3, which points left and makes PU3 point up, so that [alpha][theta_B][PU] = body
// would need a 180 deg bank for wings level; the consistent form is used. Undefined when V_A is
// parallel to R_P (or zero, as at liftoff).
Eigen::Matrix3d platform_to_wind(const Eigen::Vector3d& v_a, const Eigen::Vector3d& r_p);

// READO local frame (5.10.1): rows L1 = unit(R_P) (up), L2 = unit(V_A x L1) (horizontal, right
// of the airspeed), L3 = L1 x L2 (horizontal, along the airspeed). Undefined when V_A is parallel
// to R_P.
Eigen::Matrix3d platform_to_readout_local(const Eigen::Vector3d& r_p, const Eigen::Vector3d& v_a);
// READO U_E = unit(W_EP x L1): local east (any frame, W_EP and R_P in the same one).
Eigen::Vector3d east_unit(const Eigen::Vector3d& w_ep, const Eigen::Vector3d& r_p);

// Geodetic north-east-down at geodetic latitude / longitude: rows N, E, D in earth-fixed axes,
// v_ned = M * v_ecef.
Eigen::Matrix3d ecef_to_ned(double geodetic_latitude_rad, double longitude_rad);

// Yaw-pitch-roll (3-2-1) attitude of the body relative to a local north-east-down frame:
// local_to_body = rot1(roll) rot2(pitch) rot3(yaw). READO's flight attitudes (5.10.1),
// theta = asin(X_b . up), Phi = asin(-Y_b . up / cos theta), Psi = asin(X_b . U_E / cos theta),
// are this set relative to the local vertical [LV] (geocentric NED), so
// yaw_pitch_roll_from_local_to_body(C_bp * LV^T) gives them, with atan2 keeping the quadrants
// the seed's arcsines lose. Also the NESC check-case attitude output (geodetic NED).
struct YawPitchRoll {
  double yaw_rad = 0;    // heading, (-pi, pi]
  double pitch_rad = 0;  // [-pi/2, pi/2]
  double roll_rad = 0;   // (-pi, pi]
};
Eigen::Matrix3d local_to_body(const YawPitchRoll& a);
YawPitchRoll yaw_pitch_roll_from_local_to_body(const Eigen::Matrix3d& c_bl);

}  // namespace lass
