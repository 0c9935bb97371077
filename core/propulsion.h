#pragma once
// Propulsion of EOM (thrust, 5.4.2; thrust moments, 5.4.3), the thrust-limiting throttle EPT
// (5.4.2) and AUTOPI's propellant flow (5.7.3.1). The EngineSet methods of core/vehicle.h are
// defined in propulsion.cpp.
//
// Nothing here allocates: per-engine inputs come in caller-owned storage (std::span), sized to
// EngineSet::count(). EOM calls this five times per simulated second.

#include <Eigen/Core>
#include <span>

#include "core/vehicle.h"

namespace lass {

// Thrust of one engine at ambient pressure P (5.4.2): T = T_SL + A_e (P_SL - P) = T_vac - A_e P.
double engine_thrust_lbf(const EngineSet& engines, double pressure_psf);

// Body components of one engine's thrust for pitch and yaw gimbal angles (5.4.2, 5.7.3.4):
// (T cos bP cos bY, T sin bY, -T sin bP cos bY). A positive pitch gimbal gives force in -Z.
Eigen::Vector3d gimbaled_thrust_body(double thrust_lbf, double pitch_gimbal_rad,
                                     double yaw_gimbal_rad);

// Moment about the CG of a force applied at an engine's gimbal point: (L - CG) x F (5.4.3).
Eigen::Vector3d thrust_moment_about_cg(const Eigen::Vector3d& engine_position_ft,
                                       const Eigen::Vector3d& cg_ft,
                                       const Eigen::Vector3d& force_body_lbf);

struct EngineGroups;  // core/gimbal.h

// What EOM commands the engines to do on one pass.
struct EngineCommand {
  std::span<const double> pitch_gimbal_rad;  // EBP(i) (offset EBPO already added), count() long
  std::span<const double> yaw_gimbal_rad;    // EBY(i), count() long
  double throttle = 1.0;                     // EPT, fractional throttle (5.4.3: T_T = T_TA EPT)
  // P_E(i) of 5.7.3.1, "percent thrust due to engine out": 1 running, 0 out. Empty: all run.
  std::span<const double> engine_factor = {};
  // Optional: engine_groups(engines, engine_factor). When every engine of each roll-sign group has
  // the same gimbal pair (as the autopilots command), the sums come from the groups' weighted
  // positions instead of engine by engine.
  const EngineGroups* groups = nullptr;
  // With groups: every engine's pair is known to be its group's (AutopilotOutput::
  // gimbals_by_group), so the groups' first engines give them without checking each engine.
  bool by_group = false;
};

// Sum over all engines. Linear in EngineCommand::throttle.
struct ThrustSum {
  Eigen::Vector3d force_body_lbf = Eigen::Vector3d::Zero();     // sum of T_B(i)
  Eigen::Vector3d moment_body_ftlbf = Eigen::Vector3d::Zero();  // M_TXB, M_TYB, M_TZB about CG
  double thrust_per_engine_lbf = 0;  // ATENG: one running engine at this throttle and pressure
  double thrust_total_lbf = 0;       // T_T: sum of the engines' thrust magnitudes
  double mass_flow_slug_s = 0;       // propellant flow of all engines at this throttle
};

// Total thrust force and moment about `cg_ft` at ambient pressure `pressure_psf`.
// Precondition: the gimbal spans (and engine_factor, when given) hold count() entries; entries
// missing from a shorter span are taken as zero gimbal / engine running (asserted in debug).
ThrustSum total_thrust(const EngineSet& engines, double pressure_psf, const Eigen::Vector3d& cg_ft,
                       const EngineCommand& command);

// Propellant mass flow of all engines at fractional throttle EPT (5.7.3.1:
// dM = W-dot * P_T * P_E(i) * dt per engine), slug/s.
double mass_flow_slug_s(const EngineSet& engines, double throttle,
                        std::span<const double> engine_factor = {});

// The thrust-limiting throttle of 5.4.2.
struct ThrottleLimit {
  double throttle = 1.0;         // EPT actually to be flown
  double unlimited_accel_g = 0;  // |A_BA| in g: (T_BA + F_AB) / M
  bool limited = false;          // |A_BA| exceeded A_L, so EPT < 1 was computed
  bool floor_binds = false;      // A_L / |A_BA| fell below min_throttle; EPT held at the floor
};

// EPT = A_L / |A_BA| with A_BA = (T_BA + F_AB) / M_T the non-gravitational acceleration at full
// throttle (T_BA: thrust at EPT = 1, F_AB: aerodynamic force, both body axes). EPT = 1 when
// |A_BA| <= A_L; EPT never below engines.min_throttle (floor_binds reports it). A limit
// accel_limit_g <= 0 means "no limit" (EPT = 1).
ThrottleLimit thrust_limit_throttle(const EngineSet& engines,
                                    const Eigen::Vector3d& thrust_unlimited_body_lbf,
                                    const Eigen::Vector3d& aero_force_body_lbf, double mass_slug,
                                    double accel_limit_g);

}  // namespace lass
