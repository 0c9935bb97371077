#pragma once
// EOM (5.4.3): rigid-body equations of motion of a non-symmetric vehicle with the product of
// inertia I_XZ, in platform coordinates (translation) and body axes (rotation), and the
// integrators that step them. Forces and moments come in from outside (AERO, propulsion, pseudo
// RCS); gravity is evaluated here because both integrators need it at their own points.
//
// Integrators (the integrator owns stepping; the model gives derivatives):
//  - kSeed: the seed's scheme at its minor cycle: body rates by an Euler step, Euler angles by
//    the trapezoid of the last and present angle rates, velocity by the two-step predictor
//    V = V0 + dt/2 (3 A_present - A_past + 3 G_present - G_past), position by the trapezoid of
//    the present and past velocity. One load evaluation per step.
//  - kRk4: classical fourth-order Runge-Kutta over the whole state, loads re-evaluated at the
//    four stages with the controls (gimbals, throttle) held over the step.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/earth.h"
#include "core/frames.h"
#include "core/vehicle.h"

namespace lass {

struct RigidBodyState {
  Eigen::Vector3d position_ft = Eigen::Vector3d::Zero();       // R_P (ERP)
  Eigen::Vector3d velocity_fps = Eigen::Vector3d::Zero();      // V_P (EVP), inertial
  Eigen::Vector3d body_rates_rad_s = Eigen::Vector3d::Zero();  // P_B, Q_B, R_B (EPB, EQB, ERB)
  EulerAngles euler;                                           // ETHETA, EPSI, EPHI
};

// Non-gravitational loads in body axes about the CG.
struct BodyLoads {
  Eigen::Vector3d force_lbf = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_ftlbf = Eigen::Vector3d::Zero();
};

struct RigidBodyDerivative {
  Eigen::Vector3d velocity_fps = Eigen::Vector3d::Zero();
  Eigen::Vector3d specific_force_fps2 = Eigen::Vector3d::Zero();   // A_VP: (T + F_A)/M, platform
  Eigen::Vector3d gravity_fps2 = Eigen::Vector3d::Zero();          // G, platform
  Eigen::Vector3d body_rate_dot_rad_s2 = Eigen::Vector3d::Zero();  // P-dot, Q-dot, R-dot
  EulerRates euler_rates;
};

// Gravity in platform coordinates: the earth model and the pole direction there (unit W_EP).
struct GravityField {
  EarthModel earth;
  Eigen::Vector3d pole_unit = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d at(const Eigen::Vector3d& r_ft) const {
    return gravity_acceleration(earth, r_ft, pole_unit);
  }
};

// Angular accelerations of 5.4.3 (Euler's equations with I_XZ, solved for P-dot and R-dot).
Eigen::Vector3d body_angular_acceleration(const Eigen::Vector3d& rates_rad_s,
                                          const Eigen::Vector3d& moment_ftlbf,
                                          const MassPoint& inertia);

RigidBodyDerivative rigid_body_derivative(const RigidBodyState& s, const BodyLoads& loads,
                                          double mass_slug, const MassPoint& inertia,
                                          const GravityField& gravity);

// The same derivative for a caller that already holds EB = body_to_platform(s.euler) (the
// sequencer builds C_bp for AERO at this very state). Without `with_euler_rates` the Euler-angle
// rates are left zero: SeedIntegrator::step reads them only before it is primed.
RigidBodyDerivative rigid_body_derivative(const RigidBodyState& s, const BodyLoads& loads,
                                          double mass_slug, const MassPoint& inertia,
                                          const GravityField& gravity,
                                          const Eigen::Matrix3d& body_to_platform,
                                          bool with_euler_rates);

enum class Integrator { kSeed, kRk4 };

// The seed's multi-step scheme keeps the "past" values between steps.
class SeedIntegrator {
 public:
  // Advances `s` by dt from its derivative `d` at the start of the step.
  // `trig`: euler_trig(s.euler) when the caller holds it (identical results).
  void step(RigidBodyState& s, const RigidBodyDerivative& d, double dt,
            const EulerTrig* trig = nullptr);
  void reset() { primed_ = false; }
  // Whether the past values are set, i.e. step() no longer reads d.euler_rates.
  bool primed() const { return primed_; }

 private:
  bool primed_ = false;
  EulerRates euler_rates_past_;
  Eigen::Vector3d specific_force_past_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_past_ = Eigen::Vector3d::Zero();
};

// One RK4 step; `loads_of(state)` gives the loads at a trial state.
// `inertia` is a MassPoint (I_XZ only, 5.4.3) or the full 3x3 tensor (inertia_tensor).
template <class Inertia, class LoadsOf>
void rk4_step(RigidBodyState& s, double dt, double mass_slug, const Inertia& inertia,
              const GravityField& gravity, const LoadsOf& loads_of) {
  auto deriv = [&](const RigidBodyState& x) {
    return rigid_body_derivative(x, loads_of(x), mass_slug, inertia, gravity);
  };
  auto advance = [](const RigidBodyState& x, const RigidBodyDerivative& d, double h) {
    RigidBodyState y = x;
    y.position_ft += h * d.velocity_fps;
    y.velocity_fps += h * (d.specific_force_fps2 + d.gravity_fps2);
    y.body_rates_rad_s += h * d.body_rate_dot_rad_s2;
    y.euler.theta_rad += h * d.euler_rates.theta_rad_s;
    y.euler.psi_rad += h * d.euler_rates.psi_rad_s;
    y.euler.phi_rad += h * d.euler_rates.phi_rad_s;
    return y;
  };
  const RigidBodyDerivative k1 = deriv(s);
  const RigidBodyDerivative k2 = deriv(advance(s, k1, dt / 2));
  const RigidBodyDerivative k3 = deriv(advance(s, k2, dt / 2));
  const RigidBodyDerivative k4 = deriv(advance(s, k3, dt));
  auto blend = [](const auto& a, const auto& b, const auto& c, const auto& d) {
    return (a + 2.0 * b + 2.0 * c + d) / 6.0;
  };
  s.position_ft += dt * blend(k1.velocity_fps, k2.velocity_fps, k3.velocity_fps, k4.velocity_fps);
  s.velocity_fps +=
      dt * blend(k1.specific_force_fps2 + k1.gravity_fps2, k2.specific_force_fps2 + k2.gravity_fps2,
                 k3.specific_force_fps2 + k3.gravity_fps2,
                 k4.specific_force_fps2 + k4.gravity_fps2);
  s.body_rates_rad_s += dt * blend(k1.body_rate_dot_rad_s2, k2.body_rate_dot_rad_s2,
                                   k3.body_rate_dot_rad_s2, k4.body_rate_dot_rad_s2);
  s.euler.theta_rad += dt * blend(k1.euler_rates.theta_rad_s, k2.euler_rates.theta_rad_s,
                                  k3.euler_rates.theta_rad_s, k4.euler_rates.theta_rad_s);
  s.euler.psi_rad += dt * blend(k1.euler_rates.psi_rad_s, k2.euler_rates.psi_rad_s,
                                k3.euler_rates.psi_rad_s, k4.euler_rates.psi_rad_s);
  s.euler.phi_rad += dt * blend(k1.euler_rates.phi_rad_s, k2.euler_rates.phi_rad_s,
                                k3.euler_rates.phi_rad_s, k4.euler_rates.phi_rad_s);
}

// Specific mechanical energy v^2/2 - mu/r (two-body invariant), ft^2/s^2.
double specific_energy(const RigidBodyState& s, double mu_ft3_s2);

// ---- Full inertia tensor and quaternion attitude (not in the seed; NESC check cases) ----

// Inertia tensor in body axes from the moments and the products of inertia, the products being
// the positive integrals I_xy = sum(x y dm) as the seed's I_XZ is: off-diagonal terms -I_xy.
Eigen::Matrix3d inertia_tensor(double ixx, double iyy, double izz, double ixy, double ixz,
                               double iyz);
Eigen::Matrix3d inertia_tensor(const MassPoint& inertia);

// Euler's equations with every product of inertia, I w-dot = M - w x (I w), solved for w-dot.
// Equal to the I_XZ form of 5.4.3 when I_xy = I_yz = 0 (tests).
Eigen::Vector3d body_angular_acceleration(const Eigen::Vector3d& rates_rad_s,
                                          const Eigen::Vector3d& moment_ftlbf,
                                          const Eigen::Matrix3d& inertia);

// rigid_body_derivative with the full tensor (the seed's Euler-angle state; feeds SeedIntegrator).
RigidBodyDerivative rigid_body_derivative(const RigidBodyState& s, const BodyLoads& loads,
                                          double mass_slug, const Eigen::Matrix3d& inertia,
                                          const GravityField& gravity);

// The rigid body with its attitude as a unit quaternion, singular nowhere (any Euler set is
// singular somewhere, the seed's 2-3-1 set at psi = +-90 deg). attitude maps body to platform
// components: v_platform = attitude * v_body (the EB matrix of 5.4.1).
struct QuaternionBodyState {
  Eigen::Vector3d position_ft = Eigen::Vector3d::Zero();       // platform, inertial
  Eigen::Vector3d velocity_fps = Eigen::Vector3d::Zero();      // platform, inertial
  Eigen::Vector3d body_rates_rad_s = Eigen::Vector3d::Zero();  // relative to inertial space
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
};

struct QuaternionBodyDerivative {
  Eigen::Vector3d velocity_fps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_fps2 = Eigen::Vector3d::Zero();  // (F_body)/M in platform + G
  Eigen::Vector3d body_rate_dot_rad_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector4d attitude_dot = Eigen::Vector4d::Zero();  // d/dt of attitude.coeffs() (x,y,z,w)
};

// Same translation and rotation dynamics as rigid_body_derivative; kinematics q-dot = q (0, w)/2.
QuaternionBodyDerivative rigid_body_derivative(const QuaternionBodyState& s, const BodyLoads& loads,
                                               double mass_slug, const Eigen::Matrix3d& inertia,
                                               const GravityField& gravity);

// One classical RK4 step of the quaternion state; the quaternion is renormalised after the step
// (the stages use it unnormalised, which RK4's error already bounds).
template <class LoadsOf>
void rk4_step(QuaternionBodyState& s, double dt, double mass_slug, const Eigen::Matrix3d& inertia,
              const GravityField& gravity, const LoadsOf& loads_of) {
  auto deriv = [&](const QuaternionBodyState& x) {
    return rigid_body_derivative(x, loads_of(x), mass_slug, inertia, gravity);
  };
  auto advance = [](const QuaternionBodyState& x, const QuaternionBodyDerivative& d, double h) {
    QuaternionBodyState y = x;
    y.position_ft += h * d.velocity_fps;
    y.velocity_fps += h * d.acceleration_fps2;
    y.body_rates_rad_s += h * d.body_rate_dot_rad_s2;
    y.attitude.coeffs() += h * d.attitude_dot;
    return y;
  };
  const QuaternionBodyDerivative k1 = deriv(s);
  const QuaternionBodyDerivative k2 = deriv(advance(s, k1, dt / 2));
  const QuaternionBodyDerivative k3 = deriv(advance(s, k2, dt / 2));
  const QuaternionBodyDerivative k4 = deriv(advance(s, k3, dt));
  auto blend = [dt](const auto& a, const auto& b, const auto& c, const auto& d) {
    return (dt / 6.0) * (a + 2.0 * b + 2.0 * c + d);
  };
  s.position_ft += blend(k1.velocity_fps, k2.velocity_fps, k3.velocity_fps, k4.velocity_fps);
  s.velocity_fps +=
      blend(k1.acceleration_fps2, k2.acceleration_fps2, k3.acceleration_fps2, k4.acceleration_fps2);
  s.body_rates_rad_s += blend(k1.body_rate_dot_rad_s2, k2.body_rate_dot_rad_s2,
                              k3.body_rate_dot_rad_s2, k4.body_rate_dot_rad_s2);
  s.attitude.coeffs() += blend(k1.attitude_dot, k2.attitude_dot, k3.attitude_dot, k4.attitude_dot);
  s.attitude.normalize();
}

}  // namespace lass
