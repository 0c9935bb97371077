#pragma once
// Engine gimbal model of AUTOPI (5.7.3.4): the pitch, yaw and differential-pitch (roll) gimbal
// angles that make the engines' thrust produce a commanded body moment about the CG, and the
// thrust-through-CG bias of AUTOP2 (5.8.1). Shared by both autopilots.
//
// Signs follow core/propulsion.h exactly: engine force T (cos bP cos bY, sin bY, -sin bP cos bY)
// at the gimbal point L_i, moment (L_i - CG) x F. With r = L_i - CG = (-d_i, y'_i, z'_i)
// (d_i = X_CG - x_i > 0, the CG ahead of the gimbal plane):
//   M_X = -T y'_i sin bP cos bY - T z'_i sin bY
//   M_Y =  T cos bY (z'_i cos bP - d_i sin bP)
//   M_Z = -T d_i sin bY - T y'_i cos bP cos bY
// A positive pitch gimbal pitches the nose down, a positive yaw gimbal yaws it left, and a
// positive roll differential (+bR right of the X-Z plane, -bR left) rolls it left wing down.
// Derivations and the OCR sign notes: docs/models/autopilots.md.
//
// No heap allocation: per-engine results live in fixed arrays of kMaxEngines.

#include <Eigen/Core>
#include <array>
#include <span>

#include "core/vehicle.h"

namespace lass {

// The largest engine set the autopilots handle (the booster's EL(12,3)).
inline constexpr int kMaxEngines = 12;

// Which side of the body X-Z plane an engine sits on, the roll sign of 5.7.3.4.3: +1 right
// (y > 0), -1 left (y < 0), 0 on the plane (within 1e-6 ft; such an engine takes no roll
// differential). For the built-in booster ring this is the seed's list + - + + - - + + - - + -.
int roll_sign(const Eigen::Vector3d& engine_position_ft);

// The engines by roll-sign group (g = roll_sign + 1: 0 left, 1 on the plane, 2 right) with the
// running engines' thrust factors P_E(i) (5.7.3.1): the sums the gimbal model and the thrust
// moments take when every engine gives the same thrust times its factor. They change only with
// the configuration or an engine failure, so the sequencer forms them then, not every pass.
struct EngineGroups {
  int count = 0;                                 // engines; 0 when above kMaxEngines (unused)
  std::array<signed char, kMaxEngines> group{};  // g of each engine
  unsigned present = 0;                          // bit g set: some engine is in group g
  std::array<int, 3> first = {-1, -1, -1};       // the group's first engine, -1 for none
  std::array<double, 3> weight{};                // sum of P_E(i) over the group
  std::array<Eigen::Vector3d, 3> weighted_position_ft{
      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // sum P_E L_i
  double running = 0;  // sum of P_E(i) over all engines, in engine order
  int lone = -1;       // lone_running_engine of the factors: the only one of two or more running
};

// engine_factor: P_E(i), count() entries, or empty (all 1).
EngineGroups engine_groups(const EngineSet& engines, std::span<const double> engine_factor = {});

struct GimbalOptions {
  // Most sweeps of the pitch -> yaw -> roll sequence. 1 is the seed's single pass (pitch
  // ignoring cos bY and the roll differential, yaw with the pitch just found, roll with both);
  // each further sweep re-solves every axis exactly with the others' latest angles, removing
  // the second-order cross-coupling (the error falls ~50-100x per sweep). Sweeps stop early
  // once no angle moves by more than tolerance_rad (1e-8 rad = 6e-7 deg: far below any gimbal
  // actuator; tighter only costs sweeps on the 5 Hz path).
  int iterations = 8;
  double tolerance_rad = 1e-8;
  // The OCR of 5.7.3.4.2 reads "bY / .95 = ..."; 0.95 reproduces that under-deflection. Default
  // 1: the ACC gain logic (5.7.3.3) already absorbs any shortfall in achieved acceleration, and
  // the model should produce the moment it is asked for.
  double yaw_factor = 1.0;
  // With a starting point (solve_gimbals' `start`), the coupled three-axis equations are solved
  // by Newton's method instead: from the last minor cycle's angles carried to the new moment
  // (GimbalAngles) it converges in one iteration, two at a step of the command or the thrust
  // (1.13 a solve over the nominal flight; 1.8 from the bare angles), where the sweeps need ~4
  // with three arcsines and arctangents each. It stops once no angle moves by more than
  // newton_step_rad: convergence is quadratic, the error left
  // is K step^2 with K <= 0.12 over the nominal flight's solves (median 1e-4), so
  // < 1.2e-11 rad after a step of 1e-5. It falls back to the sweeps after newton_iterations,
  // for a singular Jacobian, or when the moment cannot be reached exactly (the sweeps clamp and
  // report that).
  int newton_iterations = 6;
  double newton_step_rad = 1e-5;
};

// The common angles of a previous solution: Newton's starting point. Where Newton found them it
// also gives the moment they were solved for and the inverse Jacobian there (rows bP, bY, bR;
// columns M_X, M_Y, M_Z), and the next solve starts from the angles carried to its own moment to
// first order: its first step is then the second-order remainder, not the cycle's whole change.
// Zero (the sweeps' answers, a caller's own start): from the angles as they are.
struct GimbalAngles {
  double pitch_rad = 0;
  double yaw_rad = 0;
  double roll_rad = 0;
  Eigen::Vector3d moment_ftlbf = Eigen::Vector3d::Zero();
  Eigen::Matrix3d angles_per_moment = Eigen::Matrix3d::Zero();  // rad per ft-lbf
};

struct GimbalSolution {
  int count = 0;                                // engines filled in below
  std::array<double, kMaxEngines> pitch_rad{};  // bPT(i) = bP + roll_sign(i) bR, limited
  std::array<double, kMaxEngines> yaw_rad{};    // bY(i), limited
  double pitch_common_rad = 0;                  // bP, before the limit
  double yaw_common_rad = 0;                    // bY, before the limit
  double roll_differential_rad = 0;             // bR, before the limit
  bool pitch_saturated = false;                 // some |bPT(i)| hit the gimbal limit
  bool yaw_saturated = false;                   // |bY| hit the gimbal limit
  // The commanded moment exceeds what the thrust can give on some axis (|M| > sqrt(A^2 + B^2)):
  // the arcsine argument was clamped to +-1. Index 0 roll (X), 1 pitch (Y), 2 yaw (Z).
  std::array<bool, 3> moment_unreachable{};
  bool too_many_engines = false;  // count() > kMaxEngines: nothing computed, angles zero
  int newton_iterations = 0;      // Newton iterations that solved it; 0: solved by the sweeps
  GimbalAngles next_start;        // the common angles, with Newton's first-order carry (above)
};

// The one engine of a cluster of two or more still giving thrust (the others out), or -1. A lone
// engine off the X-Z plane has two gimbal angles for three moments: the autopilots then make
// roll with the RCS (autopilot_ideal.cpp, autopilot_conventional.cpp).
int lone_running_engine(std::span<const double> thrust_lbf);

// Gimbal angles for the body moment `moment_ftlbf` (M_X, M_Y, M_Z about the CG). thrust_lbf
// holds each engine's thrust T_i (engines.count() entries; a missing entry counts as 0). Angles
// are limited to +-engines.gimbal_limit_rad (no limit when that is <= 0). Total thrust <= 0
// gives zero angles. `start` (optional): the previous solution's common angles, for Newton's
// method (used only with options.iterations > 1 and yaw_factor == 1, i.e. when the converged
// solution of the coupled equations is asked for).
GimbalSolution solve_gimbals(const EngineSet& engines, std::span<const double> thrust_lbf,
                             const Eigen::Vector3d& cg_ft, const Eigen::Vector3d& moment_ftlbf,
                             const GimbalOptions& options = {},
                             const GimbalAngles* start = nullptr);

// The same for engines that each give thrust_lbf times their factor in `groups` (formed from
// `engines` by engine_groups): the thrust-weighted lever arms from the groups' sums, no
// per-engine pass. Precondition: groups.count == engines.count() (asserted in debug).
GimbalSolution solve_gimbals(const EngineSet& engines, const EngineGroups& groups,
                             double thrust_lbf, const Eigen::Vector3d& cg_ft,
                             const Eigen::Vector3d& moment_ftlbf, const GimbalOptions& options = {},
                             const GimbalAngles* start = nullptr);

// The common gimbal angles that point the cluster's resultant thrust line through the CG (zero
// moment): pitch atan2(sum T_i (z_i - Z_CG), sum T_i d_i), yaw -atan2(sum T_i (y_i - Y_CG),
// sum T_i d_i). The pitch one is AUTOP2's beta_P0 (5.8.1); the yaw one is zero for the seed's
// Y_CG = 0 (4.0 item 1). Equal weights when the thrust sums to zero.
struct ThrustThroughCg {
  double pitch_rad = 0;
  double yaw_rad = 0;
};
ThrustThroughCg thrust_through_cg(const EngineSet& engines, std::span<const double> thrust_lbf,
                                  const Eigen::Vector3d& cg_ft);

}  // namespace lass
