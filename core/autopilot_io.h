#pragma once
// What an autopilot pass (AUTOPI 5.7 or AUTOP2 5.8) takes from the sequencer, EOM and guidance,
// and what it hands back to EOM and the telemetry. One pair of structs for both autopilots.
// Body-axis vectors are ordered X, Y, Z = roll, pitch, yaw: the order of body_angle_error
// (core/frames.h) and of the body rates p, q, r.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <span>

#include "core/frames.h"
#include "core/gimbal.h"
#include "core/vehicle.h"

namespace lass {

// One minor-cycle pass. The sequencer owns the mass bookkeeping of 5.7.3.1 and passes the
// current mass point; the autopilots integrate nothing but their own control states.
struct AutopilotInput {
  int pass = 1;          // J = 1..5; 1 when guidance has issued a new command
  double time_s = 0;     // ground elapsed time T (AUTOP2's gain schedule)
  EulerAngles attitude;  // theta_E, psi_E, phi_E from EOM
  EulerAngles command;   // theta_G, psi_G, phi_G from guidance (read when J = 1)
  Eigen::Vector3d body_rates_rad_s = Eigen::Vector3d::Zero();  // p, q, r from EOM
  MassPoint mass;  // CG and inertias at the current mass (FAT)
  // Each engine's thrust T_i = engine_thrust_lbf * P_E(i) (5.7.3.1), given by its two factors
  // (engine_thrusts below forms the T_i).
  double engine_thrust_lbf = 0;           // ATENG * EPT: one running engine of factor 1
  std::span<const double> engine_factor;  // P_E(i), engines.count() entries; empty: all 1
  // Optional: engine_groups(engines, engine_factor) (core/gimbal.h), kept by the sequencer from
  // one change of the factors to the next; the ideal autopilot forms them when absent (or when
  // they count another configuration's engines).
  const EngineGroups* engine_groups = nullptr;
  bool engines_on = false;  // I_ES
  bool separated = false;   // I_SEP
  double pressure_psf = 0;  // ambient pressure P (ATMOS3)
  // For the aerosurface trim: the static aerodynamic moment about the CG (AERO's M_AB without
  // the damping terms), body, ft*lbf, and the dynamic pressure and Mach it was formed at.
  Eigen::Vector3d aero_moment_ftlbf = Eigen::Vector3d::Zero();
  double q_psf = 0;
  double mach = 0;
  // Optional: where the surfaces' Mach segment search starts, updated (any value gives the same
  // trim; Environment::surface_hint carries it from one minor cycle to the next).
  std::size_t* surface_mach_hint = nullptr;
};

// Euler-angle difference to - from, each component wrapped to [-pi, pi] so that a command of
// +179.5 deg against an attitude of -179.5 deg is a 1 deg error (5.8.1's quadrant transition).
EulerAngles wrapped_difference(const EulerAngles& to, const EulerAngles& from);

// The input's T_i in engine order: engines.count() of them, at most kMaxEngines (a factor
// missing from a short span counts as 0).
struct EngineThrusts {
  std::array<double, kMaxEngines> lbf{};
  std::size_t count = 0;
  std::span<const double> span() const& { return {lbf.data(), count}; }
  std::span<const double> span() const&& = delete;  // would outlive its array
};
EngineThrusts engine_thrusts(const EngineSet& engines, const AutopilotInput& in);

struct AutopilotOutput;
// Both autopilots: the configuration's aerosurfaces trim the input's static aero moment;
// sets surface_moment_ftlbf and trim_saturated.
void trim_with_surfaces(const Configuration& config, const AutopilotInput& in,
                        AutopilotOutput& out);

struct AutopilotOutput {
  int engine_count = 0;
  // EBP(i), EBY(i): each engine's total pitch gimbal (bP plus its roll differential) and yaw
  // gimbal, rad, within the gimbal limit. Zero with engines off or thrust below T_MIN.
  std::array<double, kMaxEngines> pitch_gimbal_rad{};
  std::array<double, kMaxEngines> yaw_gimbal_rad{};
  // M_XRCS, M_YRCS, M_ZRCS of EOM (5.4.3): the pseudo-RCS torque, body, ft*lbf. Non-zero only
  // when the engines are off (4.0 item 14).
  Eigen::Vector3d rcs_torque_ftlbf = Eigen::Vector3d::Zero();
  // The aerosurfaces' moment, body, ft*lbf: the static aero moment cancelled up to the surfaces'
  // authority (core/aero_surfaces.h), engines on or off; zero without surfaces.
  Eigen::Vector3d surface_moment_ftlbf = Eigen::Vector3d::Zero();
  // The moment the autopilot asked for (M = I alpha), body, ft*lbf; zero for AUTOP2, which
  // commands angles directly.
  Eigen::Vector3d commanded_moment_ftlbf = Eigen::Vector3d::Zero();
  // alpha_phiCOM, alpha_thetaCOM, alpha_psiCOM (ALPHRO, ALPHPI, ALPHYA), rad/s^2; zero for AUTOP2.
  Eigen::Vector3d commanded_accel_rad_s2 = Eigen::Vector3d::Zero();
  // Body attitude errors [d_phi_D, d_theta_D, d_psi_D] (ADRDES, ADPDES, ADYDES): desired minus
  // actual, after the 5.7.2 transform; the telemetry's roll, pitch and yaw error, rad.
  Eigen::Vector3d attitude_error_rad = Eigen::Vector3d::Zero();

  // Saturation and mode flags.
  bool engines_on = false;
  bool thrust_below_min = false;             // engines on but T_T < T_MIN: gimbals held at zero
  bool pitch_gimbal_saturated = false;       // some engine's pitch gimbal at its limit
  bool yaw_gimbal_saturated = false;         // yaw gimbal at its limit
  std::array<bool, 3> moment_unreachable{};  // gimbal model could not reach M on X, Y, Z
  std::array<bool, 3> accel_limited{};       // ACC's angular acceleration limit bound (X, Y, Z)
  std::array<bool, 3> rcs_limited{};         // pseudo-RCS torque limit bound (X, Y, Z)
  std::array<bool, 3> trim_saturated{};      // aero moment beyond the surfaces' authority (X, Y, Z)
  std::array<bool, 3> error_limited{};       // AUTOP2's 2 / 2.5 deg error limit bound (X, Y, Z)
  bool too_many_engines = false;             // configuration has more than kMaxEngines engines
  // Every engine's pair of angles is that of its roll-sign group (core/gimbal.h): both
  // autopilots' solutions for two or more engines, whose angles differ only by roll_sign. The
  // thrust sum then takes the groups' pairs without comparing every engine's (EngineCommand).
  bool gimbals_by_group = false;

  std::span<const double> pitch_gimbals() const {
    return {pitch_gimbal_rad.data(), static_cast<std::size_t>(engine_count)};
  }
  std::span<const double> yaw_gimbals() const {
    return {yaw_gimbal_rad.data(), static_cast<std::size_t>(engine_count)};
  }
};

}  // namespace lass
