#pragma once
// GUIDAN (5.3): launch guidance, called once per major cycle (1 s). A canned inertial pitch
// profile (5.3.2, Table V) until the pitch-profile cut-off GTPPCO, then E-guidance (5.3.3) to the
// INITIA insertion targets in the plumbline frame (5.3.1). Outputs the desired Euler angles of
// EOM (5.4.1; theta about Y_P, nose up positive, then psi, then phi) for the autopilot.
// Derivations and OCR corrections: docs/models/targeting-and-guidance.md.

#include <Eigen/Core>

#include "core/frames.h"
#include "core/initia.h"
#include "core/table.h"

namespace lass {

enum class GuidanceMode {
  kPitchProfile,                   // t < GTPPCO: Table V
  kEGuidanceConstantThrust,        // full thrust all the way to insertion
  kEGuidanceMixed,                 // full thrust until A_T reaches A_L, then throttled
  kEGuidanceConstantAcceleration,  // throttled to A_L (A_T >= A_L)
};

const char* to_string(GuidanceMode mode);

// Steering integrals of 5.3.3 over [0, T_GO] for the thrust-acceleration history A_T(s):
// A11 = int A_T, A12 = int A_T s, A21 = int_0^T int_0^t A_T, A22 = int_0^T int_0^t A_T s.
struct SteeringIntegrals {
  double a11 = 0, a12 = 0, a21 = 0, a22 = 0;
};

// Constant thrust: A_T(s) = V_e / (tau - s), tau = V_e / A_T(0) > t_go.
SteeringIntegrals steering_integrals_constant_thrust(double v_e, double tau, double t_go);
// Constant thrust for t_fl seconds, then A_L to t_go (t_fl <= t_go, t_fl < tau): the
// closed forms printed in 5.3.3.
SteeringIntegrals steering_integrals_mixed(double v_e, double tau, double t_fl, double a_l,
                                           double t_go);
// Constant acceleration A_L.
SteeringIntegrals steering_integrals_constant_acceleration(double a_l, double t_go);

// Time-to-go for a velocity to be gained |V_G| (5.3.2, 5.3.3), from the characteristic-velocity
// (rocket) equation.
struct TimeToGo {
  double t_go_s = 0;
  double tau_s = 0;      // V_e / A_T (0 in constant acceleration)
  double t_fl_s = 0;     // time until A_T reaches A_L (0 in constant acceleration)
  double dv_fl_fps = 0;  // velocity gained in t_fl at full thrust, -V_e ln(1 - t_fl / tau)
  GuidanceMode mode = GuidanceMode::kEGuidanceConstantAcceleration;
};

// a_t: unlimited thrust acceleration now; a_l: acceleration limit (> 0; +inf = no limit).
// A_T >= A_L: |V_G| / A_L. Otherwise T_FL = V_e/A_T - V_e/A_L and, if |V_G| > dV_FL,
// T_FL + (|V_G| - dV_FL) / A_L, else tau (1 - exp(-|V_G| / V_e)). Requires a_t > 0, v_e > 0.
TimeToGo time_to_go(double v_g_fps, double a_t, double a_l, double v_e);

// What GUIDAN needs each major cycle.
struct GuidanceInput {
  double time_s = 0;
  Eigen::Vector3d r_p_ft = Eigen::Vector3d::Zero();   // ERP, inertial position, platform
  Eigen::Vector3d v_p_fps = Eigen::Vector3d::Zero();  // EVP, inertial velocity, platform
  double thrust_accel_fps2 = 0;     // EATT: unlimited thrust acceleration of the configuration
  double accel_limit_fps2 = 0;      // A_LB = 2.5 g (mated) or A_LO = 3 g (orbiter)
  double exhaust_velocity_fps = 0;  // GEGVEL, V_e
  bool engines_on = true;           // IES
  Eigen::Vector3d cg_ft = Eigen::Vector3d::Zero();  // X_CG, Y_CG, Z_CG, vehicle coordinates
  double z_cf_ft = 0;  // AZCF: thrust centre line (engine cluster) Z, vehicle coordinates
  double mu_ft3_s2 = 0;
};

struct GuidanceOutput {
  EulerAngles attitude;                                 // GTHED, GPSID, GPHID (phi always 0)
  Eigen::Vector3d a_dp_fps2 = Eigen::Vector3d::Zero();  // desired acceleration, platform
  double t_go_s = 0;
  Eigen::Vector3d v_g_fps = Eigen::Vector3d::Zero();  // velocity to be gained, platform
  GuidanceMode mode = GuidanceMode::kPitchProfile;
  double coef_a = 0, coef_b = 0, coef_c = 0, coef_d = 0;  // A, B, C, D of 5.3.3
  double g_eff_fps2 = 0;              // signed radial effective gravity (< 0 below orbit speed)
  bool coefficients_frozen = false;   // T_GO below the freeze threshold
  bool acceleration_limited = false;  // A_R^2 + A_Y^2 > A_T^2: A_R, A_Y scaled, A_H = 0
  bool attitude_held = false;         // engines off: last attitude held
};

struct LaunchGuidanceConfig {
  Table1D pitch_profile;                // GMT/GTA (Table V): time s -> inertial pitch rad
  double pitch_profile_cutoff_s = 212;  // GTPPCO
  double tgo_init_lead_s = 6;           // T_GO initialised this long before GTPPCO (5.3.2)
  // Below this T_GO the coefficients A..D are frozen and flown open loop (the solution becomes
  // singular as T_GO -> 0). 5 s, as ABGUID switches its constraints (5.9.1).
  double tgo_freeze_s = 5;
  int max_tgo_iterations = 10;  // V_G <-> T_GO fixed point, per cycle
  double tgo_tolerance_s = 1e-3;
};

// The Table V profile of the seed (time s, pitch rad), for scenarios and tests.
Table1D seed_pitch_profile();

class LaunchGuidance {
 public:
  LaunchGuidance(LaunchGuidanceConfig config, const LaunchTargets& targets,
                 const Eigen::Vector3d& u_q);

  // One major cycle.
  GuidanceOutput update(const GuidanceInput& in);

  const GuidanceOutput& last() const { return last_; }
  const LaunchTargets& targets() const { return targets_; }

  // Abort to orbit: E-guidance to `targets` from `time_s` on (the pitch profile ends there if it
  // has not yet); the T_GO estimate is kept as the first guess of the new solution.
  void retarget(const LaunchTargets& targets, double time_s);

 private:
  // Plumbline velocity to be gained with the gravity term for t_go, in platform coordinates.
  Eigen::Vector3d velocity_to_be_gained(const Eigen::Matrix3d& plumb, const Eigen::Vector3d& v_p,
                                        double g_eff, double t_go) const;
  // Iterate V_G <-> T_GO from the current estimate.
  TimeToGo iterate_time_to_go(const Eigen::Matrix3d& plumb, const GuidanceInput& in, double g_eff,
                              Eigen::Vector3d* v_g);

  LaunchGuidanceConfig config_;
  LaunchTargets targets_;
  Eigen::Vector3d u_q_;
  double t_go_ = 0;
  double t_go_time_s_ = 0;  // time of the t_go_ estimate
  bool t_go_initialised_ = false;
  bool has_solution_ = false;
  bool frozen_ = false;
  double coef_a_ = 0, coef_b_ = 0, coef_c_ = 0, coef_d_ = 0;
  double solve_time_s_ = 0;  // time of the last A..D solution
  double solve_t_go_s_ = 0;  // T_GO at that solution
  GuidanceMode solve_mode_ = GuidanceMode::kEGuidanceConstantAcceleration;
  bool have_output_ = false;
  GuidanceOutput last_;
};

// 5.3.1 desired attitude for a desired acceleration a_dp (platform): theta_D1 = atan2(A_D3, A_D1),
// psi_D1 = asin(A_D2 / |A_D|), corrected so that the thrust of engines trimmed through the CG
// (from the cluster at (0, 0, z_cf) to cg, vehicle coordinates) lies along a_dp:
// theta_D = -theta_D1 + atan((Z_CG - Z_CF) / X_CG), psi_D = psi_D1 - atan(Y_CG / X_CG), phi_D = 0.
// No correction when X_CG <= 0. Exact for offsets in one plane, second order when both.
EulerAngles attitude_for_acceleration(const Eigen::Vector3d& a_dp, const Eigen::Vector3d& cg_ft,
                                      double z_cf_ft);

// Effective radial gravity of 5.3.3, signed along the outward radial: the radial acceleration
// of an unthrusted body, g_eff = -(mu / r^2 - v_h^2 / r), v_h the horizontal speed.
double effective_gravity(const Eigen::Vector3d& r_p, const Eigen::Vector3d& v_p, double mu);

}  // namespace lass
