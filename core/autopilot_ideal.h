#pragma once
// The ideal autopilot: AUTOPI with its acceleration subroutine ACC (5.7). Called five times per
// major cycle (pass J = 1..5, J = 1 when guidance has issued a new command). On J = 1 it forms
// the desired body angle changes d_D (5.7.2), then on every pass and per axis commands the
// angular acceleration that achieves 95-105 % of d_D within one major cycle at no more than
// omega_LIM = 3 deg/s (5.7.3.3), and turns it into a moment M = I alpha and (engines on) the
// engine gimbal angles of 5.7.3.4 (core/gimbal.h), or (engines off) the pseudo-RCS torque of
// 4.0 item 14. Also the pseudo-RCS for AUTOP2 runs, which has no engines-off mode.
//
// Mass bookkeeping (5.7.3.1) is the sequencer's; this class keeps only the ACC histories.
// Logic and OCR notes: docs/models/autopilots.md.

#include <array>
#include <optional>

#include "core/autopilot_io.h"
#include "core/constants.h"
#include "core/gimbal.h"
#include "core/vehicle.h"

namespace lass {

struct IdealAutopilotParams {
  double minor_cycle_s = 0.2;  // t_c
  double major_cycle_s = 1.0;  // T_MAX
  // theta_DB and theta-dot_DB. The seed's data block values are not in the OCR; 0.1 deg keeps
  // the attitude well inside the 0.5 deg a guidance step is judged by, and 0.05 deg/s is the
  // residual rate that leaves less than 0.05 deg of drift over one major cycle.
  double angle_deadband_rad = 0.1 * kDegToRad;
  double rate_deadband_rad_s = 0.05 * kDegToRad;
  double rate_limit_rad_s = 3.0 * kDegToRad;  // omega_LIM
  // Angular acceleration limit: the configuration's max_angular_accel_rad_s2, this value when
  // the configuration gives none (<= 0), and low_pressure_accel_limit below low_pressure_psf.
  double accel_limit_rad_s2 = 10.0 * kDegToRad;
  double low_pressure_accel_limit_rad_s2 = 7.0 * kDegToRad;
  double low_pressure_psf = 0.75;
  // ACC gain constants (5.7.3.3).
  double g1 = 0.9;  // last command ~ 0
  double g2 = 0.7;  // actual acceleration opposed the command
  double g3 = 0.9;  // actual more than gain_ratio_max times the command
  double gain_ratio_max = 1.67;
  double g_min = 0.35;
  double alpha_csm_rad_s2 = 1e-6;  // alpha_CSM, "a constant of very small magnitude"
  // Branch constants of 5.7.3.3.1.
  double stop_fraction_low = 0.95;
  double stop_fraction_high = 1.05;
  double rate_fraction = 0.99;
  double overshoot_factor = 1.2;
  // T_MIN (T_MIN0 for the orbiter): below this total thrust the gimbals are held at zero.
  double min_thrust_lbf = 1000.0;
  // Include I_XZ in M = I alpha as EOM's moment equations do (5.4.3): M_X = I_XX a_X - I_XZ a_Z,
  // M_Z = I_ZZ a_Z - I_XZ a_X, so EOM's P-dot, R-dot return the commanded accelerations.
  bool product_of_inertia = true;
  GimbalOptions gimbal;
};

// The per-axis ACC variables of Tables XV and XVI (pitch names; yaw and roll alike).
struct AccAxisState {
  std::array<double, 5> rate{};       // Delta-dot(IJ): body rate at the start of pass IJ
  std::array<double, 5> alpha_com{};  // alpha_COM(IJ), after gain and limit (ALPHPI)
  std::array<double, 5> alpha_act{};  // alpha_ACT(IJ): rate change over the last pass (ACTPAC)
  double delta_desired = 0;           // Delta_D (ADPDES)
  double delta_impending = 0;         // Delta = Delta_D - rate * T_MAX (ADINCP)
  double delta_total = 0;             // Delta_TOT (ADPTOT)
  double delta_end = 0;               // Delta_END (ADPEND)
  double omega = 0;                   // omega (AOMEGP)
  double gain = 1;                    // G (AGAINP)
};

class IdealAutopilot {
 public:
  explicit IdealAutopilot(const IdealAutopilotParams& params = {});

  // One pass. `config` is the flying configuration (engines, limits); in.pass is J.
  AutopilotOutput step(const Configuration& config, const AutopilotInput& in);
  // The same, into `out` (reset first; `in` must not point into it): the sequencer's own
  // output without a copy of the struct.
  void step(const Configuration& config, const AutopilotInput& in, AutopilotOutput& out);

  // Forget all histories (a new run).
  void reset();

  // 0 roll (X), 1 pitch (Y), 2 yaw (Z).
  const AccAxisState& axis(int i) const { return axes_[static_cast<std::size_t>(i)]; }
  const IdealAutopilotParams& params() const { return p_; }

 private:
  // The gimbals of a lone engine (the other out) and the RCS roll (autopilot_ideal.cpp).
  void one_engine_left(const EngineSet& engines, int lone, double thrust_lbf,
                       const Eigen::Vector3d& cg_ft, const Eigen::Vector3d& moment,
                       AutopilotOutput& out) const;
  // ACC for one axis on pass index ij (0..4) with previous index prev; returns alpha_COM(IJ).
  double acc(AccAxisState& a, int ij, int prev, bool residual, bool separated, double limit,
             bool& limited) const;

  IdealAutopilotParams p_;
  std::array<AccAxisState, 3> axes_{};
  bool started_ = false;
  // The last gimbal solution's common angles, Newton's start for the next (5 Hz apart, they
  // differ by little).
  std::optional<GimbalAngles> gimbal_start_;
};

// M = I alpha with the inertias of `m` (5.7.2, 5.7.3.4), body X, Y, Z; with I_XZ coupling when
// product_of_inertia.
Eigen::Vector3d moment_for_acceleration(const MassPoint& m, const Eigen::Vector3d& alpha_rad_s2,
                                        bool product_of_inertia);

}  // namespace lass
