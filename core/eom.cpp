#include "core/eom.h"

#include <Eigen/Dense>

namespace lass {

Eigen::Vector3d body_angular_acceleration(const Eigen::Vector3d& w, const Eigen::Vector3d& m,
                                          const MassPoint& in) {
  const double p = w.x(), q = w.y(), r = w.z();
  // 5.4.3: L' and N' collect the applied moments and the gyroscopic terms; then
  //   P-dot = (L' I_ZZ + N' I_XZ) / (I_XX I_ZZ - I_XZ^2),  R-dot = (L' I_XZ + N' I_XX) / (same).
  // (The OCR prints P-dot's numerator as "M_ZZ + N I_XZ" and loses the square; these are the
  // solutions of Euler's equations for a body symmetric in its X-Z plane.)
  const double l = m.x() + q * r * (in.iyy - in.izz) + p * q * in.ixz;
  const double n = m.z() + p * q * (in.ixx - in.iyy) - q * r * in.ixz;
  const double det = in.ixx * in.izz - in.ixz * in.ixz;
  const double q_dot = (m.y() + p * r * (in.izz - in.ixx) + (r * r - p * p) * in.ixz) / in.iyy;
  return {(l * in.izz + n * in.ixz) / det, q_dot, (l * in.ixz + n * in.ixx) / det};
}

namespace {

// The derivative for either inertia form (the seed's I_XZ-only MassPoint or a full tensor).
template <class Inertia>
RigidBodyDerivative derivative(const RigidBodyState& s, const BodyLoads& loads, double mass_slug,
                               const Inertia& inertia, const GravityField& gravity) {
  RigidBodyDerivative d;
  d.velocity_fps = s.velocity_fps;
  // Body to platform with EB = C_bp^T (5.4.1).
  d.specific_force_fps2 = body_to_platform(s.euler) * loads.force_lbf / mass_slug;
  d.gravity_fps2 = gravity.at(s.position_ft);
  d.body_rate_dot_rad_s2 =
      body_angular_acceleration(s.body_rates_rad_s, loads.moment_ftlbf, inertia);
  d.euler_rates = euler_rates(s.euler, s.body_rates_rad_s);
  return d;
}

}  // namespace

RigidBodyDerivative rigid_body_derivative(const RigidBodyState& s, const BodyLoads& loads,
                                          double mass_slug, const MassPoint& inertia,
                                          const GravityField& gravity) {
  return derivative(s, loads, mass_slug, inertia, gravity);
}

// The expressions of derivative() term for term, EB supplied (identical results).
RigidBodyDerivative rigid_body_derivative(const RigidBodyState& s, const BodyLoads& loads,
                                          double mass_slug, const MassPoint& inertia,
                                          const GravityField& gravity, const Eigen::Matrix3d& eb,
                                          bool with_euler_rates) {
  RigidBodyDerivative d;
  d.velocity_fps = s.velocity_fps;
  d.specific_force_fps2 = eb * loads.force_lbf / mass_slug;
  d.gravity_fps2 = gravity.at(s.position_ft);
  d.body_rate_dot_rad_s2 =
      body_angular_acceleration(s.body_rates_rad_s, loads.moment_ftlbf, inertia);
  if (with_euler_rates) d.euler_rates = euler_rates(s.euler, s.body_rates_rad_s);
  return d;
}

void SeedIntegrator::step(RigidBodyState& s, const RigidBodyDerivative& d, double dt,
                          const EulerTrig* trig) {
  if (!primed_) {  // first step: the past equals the present
    euler_rates_past_ = d.euler_rates;
    specific_force_past_ = d.specific_force_fps2;
    gravity_past_ = d.gravity_fps2;
    primed_ = true;
  }
  // Body rates by a simple Euler step: P_B = P_B + .2 P-dot.
  s.body_rates_rad_s += dt * d.body_rate_dot_rad_s2;
  // Euler angles by the trapezoid of the past rates and the present ones (with the new body rates).
  const EulerRates present =
      trig ? euler_rates(*trig, s.body_rates_rad_s) : euler_rates(s.euler, s.body_rates_rad_s);
  s.euler.theta_rad += 0.5 * dt * (euler_rates_past_.theta_rad_s + present.theta_rad_s);
  s.euler.psi_rad += 0.5 * dt * (euler_rates_past_.psi_rad_s + present.psi_rad_s);
  s.euler.phi_rad += 0.5 * dt * (euler_rates_past_.phi_rad_s + present.phi_rad_s);
  euler_rates_past_ = present;
  // Velocity by the two-step predictor, position by the trapezoid of new and old velocity.
  const Eigen::Vector3d v_past = s.velocity_fps;
  s.velocity_fps +=
      0.5 * dt *
      (3.0 * d.specific_force_fps2 - specific_force_past_ + 3.0 * d.gravity_fps2 - gravity_past_);
  s.position_ft += 0.5 * dt * (s.velocity_fps + v_past);
  specific_force_past_ = d.specific_force_fps2;
  gravity_past_ = d.gravity_fps2;
}

double specific_energy(const RigidBodyState& s, double mu_ft3_s2) {
  return 0.5 * s.velocity_fps.squaredNorm() - mu_ft3_s2 / s.position_ft.norm();
}

Eigen::Matrix3d inertia_tensor(double ixx, double iyy, double izz, double ixy, double ixz,
                               double iyz) {
  Eigen::Matrix3d i;
  i << ixx, -ixy, -ixz, -ixy, iyy, -iyz, -ixz, -iyz, izz;
  return i;
}

Eigen::Matrix3d inertia_tensor(const MassPoint& in) {
  return inertia_tensor(in.ixx, in.iyy, in.izz, 0.0, in.ixz, 0.0);
}

Eigen::Vector3d body_angular_acceleration(const Eigen::Vector3d& w, const Eigen::Vector3d& m,
                                          const Eigen::Matrix3d& inertia) {
  return inertia.ldlt().solve(m - w.cross(inertia * w));
}

RigidBodyDerivative rigid_body_derivative(const RigidBodyState& s, const BodyLoads& loads,
                                          double mass_slug, const Eigen::Matrix3d& inertia,
                                          const GravityField& gravity) {
  return derivative(s, loads, mass_slug, inertia, gravity);
}

QuaternionBodyDerivative rigid_body_derivative(const QuaternionBodyState& s, const BodyLoads& loads,
                                               double mass_slug, const Eigen::Matrix3d& inertia,
                                               const GravityField& gravity) {
  QuaternionBodyDerivative d;
  d.velocity_fps = s.velocity_fps;
  d.acceleration_fps2 = s.attitude * (loads.force_lbf / mass_slug) + gravity.at(s.position_ft);
  d.body_rate_dot_rad_s2 =
      body_angular_acceleration(s.body_rates_rad_s, loads.moment_ftlbf, inertia);
  const Eigen::Vector3d& w = s.body_rates_rad_s;
  const Eigen::Quaterniond w_q(0.0, w.x(), w.y(), w.z());
  d.attitude_dot = 0.5 * (s.attitude * w_q).coeffs();
  return d;
}

}  // namespace lass
