#pragma once
// ABGUID (5.9.1): powered abort guidance, called once per major cycle from the abort command to
// orbiter engine cut-off. Calls TARGET (5.9.2) each pass with its time-to-go. Weighted open-loop
// guidance for TTDI seconds after the abort, then closed-loop explicit guidance (equations 11-15),
// the VC rotation of Figure 19 for return-to-launch-site pitch-arounds, desired Euler attitudes
// with roll 0 or 180 deg, attitude hold without thrust, and the T_GO < 1 s cut-off request.
// Derivations and OCR corrections: docs/models/abort-guidance.md.

#include <Eigen/Core>

#include "core/abort_targeting.h"
#include "core/frames.h"
#include "core/guidance.h"

namespace lass {

enum class AbortGuidanceMode {
  kOpenLoop,    // weighted open loop, t - t_abort < TTDI
  kClosedLoop,  // explicit guidance, equations 11 (12) - 15
};

const char* to_string(AbortGuidanceMode mode);

struct AbortGuidanceConfig {
  TargetingConfig targeting;
  double abort_time_s = 0;  // ABTT: time since launch the abort was commanded
  double open_loop_s = 0;   // TTDI: weighted open loop this long after the abort
  // 5.9.1 "until the orbiter can reach abort targeted terminal conditions coincident with
  // propellant depletion": > 0 keeps the open loop (at least open_loop_s) until the closed loop's
  // velocity to be gained |V_GG| reaches this fraction of the velocity the remaining propellant
  // gives (1: the ideal match; less leaves the steering losses of the closed loop). 0: TTDI only.
  double open_loop_propellant_fraction = 0;
  bool vc_enabled = false;        // Figure 19 VC rotation (return to launch site)
  double vc_rate_rad_s = 0;       // theta_m (GOTM) per second
  bool vc_via_platform_x = true;  // 5.9.1: X_P substituted for A_DP at first (pitch through up)
  double roll_rad = 0;            // commanded Euler roll: 0 or pi
  // Seed eq 16 sets the open-loop [R-dd, Y-dd, Z-dd] equal to the platform components (X_P up at
  // the pad, Z_P downrange). false: apply them along the local radial / launch-plane horizontal
  // (the plumbline frame with U_q = Y_P), the same law without the pad-vertical approximation.
  bool open_loop_platform_axes = true;
  double closed_loop_short_tgo_s = 5;  // below this T_GO equation 12 replaces 11
  // Below closed_loop_short_tgo_s: true holds the last steering (A_DP direction and attitude) to
  // cut-off and counts T_GO down from the velocity to be gained along that thrust; false flies
  // eq 12, whose 1/T_GO rate gain turns the thrust toward the radial as T_GO -> 0 (see the doc).
  bool freeze_short_tgo_steering = true;
  double cutoff_tgo_s = 1;      // engine cut-off request below this T_GO (5.1)
  int max_tgo_iterations = 10;  // TARGET <-> V_GG <-> T_GO fixed point per pass
  double tgo_tolerance_s = 1e-3;
  double major_cycle_s = 1;
  // Closed loop: the radial command of eqs 11/12 limited to this fraction of A_T, so that some
  // thrust always works on the downrange velocity (eq 14 gets the rest). 1: the seed's law, under
  // which a vehicle far above R_D spends all its thrust on the altitude error.
  double max_radial_fraction = 1.0;  // ABGUID call interval: the VC turn per pass is theta_m * this
  // Eq 14's sign follows the downrange velocity to be gained; near cut-off that component passes
  // through zero and the commanded pitch jumps by ~120 deg. true: a sign change of Z V_GG in the
  // closed loop latches the short-T_GO steering hold (with freeze_short_tgo_steering).
  bool freeze_on_downrange_sign_change = true;
  // ... only this near cut-off (T_GO below it): a flip with more time to go is an overshoot the
  // closed loop turns to correct.
  double sign_change_freeze_max_tgo_s = 15;
  // High-q phase (atmospheric part of the abort, docs/models/abort-guidance.md): while the
  // dynamic pressure exceeds high_q_psf (> 0) and the loop has not closed, body X is flown
  // along the weighted open loop's direction turned back to within max_q_alpha / q of the
  // air-relative velocity (max_q_alpha 0: alpha = beta = 0), at the roll held from the abort
  // command; the commanded roll and the VC pitch-around wait until q, past its peak, falls under
  // it (or under a tenth of it; TTDI counted from then). 0: off (the seed's law).
  double high_q_psf = 0;
  double max_q_alpha_psf_rad = 0;  // q x total angle of attack allowed in the high-q phase
  // Throttle to hold q at or below this (> 0) during the abort burn, never below min_throttle.
  double max_q_psf = 0;
  double q_hold_time_constant_s = 5;  // q driven back to max_q_psf with this time constant
  double min_throttle = 0;            // the engines' lowest EPT
};

// What the q-limit throttle law needs (all along the air-relative velocity).
struct QLimitInput {
  double q_psf = 0, max_q_psf = 0;
  double airspeed_fps = 0;
  double climb_rate_fps = 0;      // d(altitude)/dt
  double scale_height_ft = 0;     // density scale height -rho / (d rho / dh) here
  double drag_accel_fps2 = 0;     // aerodynamic acceleration against the air velocity
  double gravity_along_fps2 = 0;  // gravity's component along the air velocity (< 0 climbing)
  double thrust_along_fps2 = 0;   // full-throttle thrust acceleration along the air velocity
  double time_constant_s = 5;
  double min_throttle = 0;
};

// q = rho V^2 / 2 gives dq/dt = q (2 V-dot / V - h-dot / H). The throttle whose V-dot makes
// dq/dt = (q_max - q) / tau, clamped to [min_throttle, 1]; 1 while q < q_max / 2 or when the
// thrust does not act along the air velocity.
double q_limit_throttle(const QLimitInput& in);

// What ABGUID needs each major cycle (Table XXI).
struct AbortGuidanceInput {
  double time_s = 0;                                  // T, since launch
  Eigen::Vector3d r_p_ft = Eigen::Vector3d::Zero();   // ERP
  Eigen::Vector3d v_p_fps = Eigen::Vector3d::Zero();  // EVP, inertial
  double thrust_accel_fps2 = 0;     // EATT: unlimited thrust acceleration (0: engines off)
  double accel_limit_fps2 = 0;      // A_L (AALLM, orbiter 3 g); <= 0 or inf: none
  double exhaust_velocity_fps = 0;  // GEGVEL
  double propellant_dv_fps = 0;     // V_e ln(m / (m - m_propellant)): what the burn can still give
  // Direction of the present thrust acceleration (or body X), platform: the VC rotation's A_T on
  // its first pass. Zero: body X of `attitude` is used.
  Eigen::Vector3d thrust_direction_p = Eigen::Vector3d::Zero();
  EulerAngles attitude;  // present Euler angles (held on the first pass without thrust)
  Eigen::Vector3d cg_ft = Eigen::Vector3d::Zero();  // X_CG, Y_CG, Z_CG, vehicle coordinates
  double z_cf_ft = 0;                               // AZCF
  // The air (high-q phase, q-limit throttle): dynamic pressure, air-relative velocity (platform),
  // and the terms of q_limit_throttle other than the thrust.
  double q_psf = 0;
  Eigen::Vector3d v_air_p_fps = Eigen::Vector3d::Zero();
  double climb_rate_fps = 0;
  double scale_height_ft = 0;
  double drag_accel_fps2 = 0;
  double gravity_along_fps2 = 0;
};

struct AbortGuidanceOutput {
  EulerAngles attitude;                                 // GTHED, GPSID, GPHID
  Eigen::Vector3d a_dp_fps2 = Eigen::Vector3d::Zero();  // GADP: commanded, after VC, platform
  Eigen::Vector3d a_dp_unmodified_fps2 = Eigen::Vector3d::Zero();  // eq 15 / 16, before VC
  Eigen::Vector3d tag_fps2 = Eigen::Vector3d::Zero();              // TAG: [R-dd_G, Y-dd_G, Z-dd_G]
  Eigen::Vector3d tdvg_fps = Eigen::Vector3d::Zero();              // TDVG: V_GG, guidance axes
  double t_go_s = 0;                                               // TGOT
  TimeToGo tgo;                                                    // mode, tau, T_FL (TTL) of T_GO
  bool tgo_converged = false;  // the TARGET <-> V_GG <-> T_GO fixed point met its tolerance
  AbortGuidanceMode mode = AbortGuidanceMode::kOpenLoop;
  double g_eff_fps2 = 0;               // signed radial effective gravity now
  double g_av_fps = 0;                 // gravity velocity loss over T_GO, 1/2 (g_eff + g_fin) T_GO
  double k1 = 0, k2 = 0;               // open-loop gains used (0 in closed loop)
  bool propellant_matched = false;     // |V_GG| >= fraction x propellant dV: open loop may end
  bool short_tgo = false;              // equation 12 used (or the steering held below it)
  bool steering_frozen = false;        // short T_GO: the latched thrust direction flown
  bool acceleration_limited = false;   // R-dd^2 + Y-dd^2 > A_T^2: scaled, Z-dd = 0
  bool vc_active = false;              // A_DP turned by the VC rotation this pass
  bool vc_via_x = false;               // ... toward X_P (first phase)
  bool attitude_held = false;          // no thrust: last attitude held
  bool cutoff_requested = false;       // T_GO < cutoff_tgo_s while thrusting
  bool high_q = false;                 // high-q phase: thrust along the air-relative velocity
  bool downrange_sign_change = false;  // Z V_GG changed sign since the last closed-loop pass
  double throttle = 1;                 // commanded EPT (the q limit); 1: full
  AbortTarget target;                  // THETB, THETC, THETR, TVBO, TVDG, TGFIN, frame
};

class AbortGuidance {
 public:
  explicit AbortGuidance(AbortGuidanceConfig config);

  // One major cycle.
  AbortGuidanceOutput update(const AbortGuidanceInput& in);

  const AbortGuidanceOutput& last() const { return last_; }
  const AbortGuidanceConfig& config() const { return config_; }

 private:
  // Velocity to be gained in guidance axes for a target, velocity and T_GO.
  Eigen::Vector3d velocity_to_be_gained(const AbortTarget& tg, const Eigen::Vector3d& v_g,
                                        double g_eff, double t_go) const;
  // Figure 19 on this pass's A_DP; sets *active (A_DP turned) and *via_x (toward X_P).
  Eigen::Vector3d vc_rotate(const Eigen::Vector3d& a_dp, const AbortGuidanceInput& in,
                            double max_angle_rad, bool* active, bool* via_x);

  AbortGuidanceConfig config_;
  double t_go_ = 0;
  double t_go_time_s_ = 0;
  bool t_go_initialised_ = false;
  double v_bo_ = 0;
  // Short-T_GO steering hold: latched A_DP (platform) and attitude.
  bool closed_loop_started_ = false;  // once closed, the loop stays closed
  bool frozen_ = false;
  Eigen::Vector3d frozen_a_dp_ = Eigen::Vector3d::Zero();
  EulerAngles frozen_attitude_;
  // VC state: the previous pass's A_D (the A_T of the next), the phase toward X_P.
  bool vc_started_ = false;
  bool vc_phase_x_ = false;
  Eigen::Vector3d vc_a_prev_ = Eigen::Vector3d::Zero();
  bool have_output_ = false;
  AbortGuidanceOutput last_;
  // High-q phase: the roll held (from the first pass), the time it last flew.
  bool roll_latched_ = false;
  double held_roll_rad_ = 0;
  bool high_q_seen_ = false;
  double high_q_end_s_ = 0;
  bool high_q_released_ = false;  // q fell under high_q_psf after its peak: for good
  double q_prev_psf_ = -1;        // q of the last thrusting pass (< 0: none)
};

// Figure 19 VC step: turn a (|a| kept) toward `toward` by at most max_angle_rad, in their common
// plane. Returns `toward` scaled to |a| when within max_angle_rad. When a and `toward` are
// antiparallel the turn is made about `fallback_axis` (unit, normal to a).
Eigen::Vector3d vc_rotation_step(const Eigen::Vector3d& a, const Eigen::Vector3d& toward,
                                 double max_angle_rad, const Eigen::Vector3d& fallback_axis);

// attitude_for_acceleration (5.3.1) with the Euler roll phi (0 or pi in ABGUID): rolling by phi
// about body X turns the thrust's CG offset with the body, so the CG correction is solved with
// the offset (cg - cluster) carried through rot1(phi)^T, then phi is set. As exact as the phi = 0
// form.
EulerAngles attitude_for_acceleration_rolled(const Eigen::Vector3d& a_dp,
                                             const Eigen::Vector3d& cg_ft, double z_cf_ft,
                                             double roll_rad);

}  // namespace lass
