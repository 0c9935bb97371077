#pragma once
// FUN's termination monitors (5.1), each a small pure unit over the state it watches. The
// sequencer asks them after every minor cycle, in the order of `first_termination`.

#include <Eigen/Core>
#include <optional>

#include "core/aero.h"
#include "core/constants.h"
#include "core/eom.h"
#include "core/simulation_result.h"
#include "core/vehicle.h"

namespace lass {

// Ground impact is not tested before this time: the pad itself can sit below the ellipsoid.
inline constexpr double kLiftoffClearanceS = 5.0;

// NaN or infinity in the position, velocity, body rates or altitude.
bool non_finite_state(const RigidBodyState& s, double altitude_ft);
// Below the ellipsoid after the liftoff clearance time (false for a NaN altitude).
bool ground_impact(double t_s, double altitude_ft);
// The post-insertion coast has run its length (never before insertion).
bool coast_complete(double t_s, std::optional<double> insertion_t_s, double coast_s);
bool time_limit(double t_s, double max_time_s);
// The orbiter's engines went out before the insertion velocity was reached.
bool propellant_depleted(Phase phase, bool engines_cut, bool insertion_velocity_reached);

// Loss of control: the attitude error stays beyond the limit for longer than the persistence
// time without closing (a commanded manoeuvre at the autopilot's 3 deg/s rate limit keeps
// reducing the error and is not a loss), or the vehicle tumbles.
struct LossOfControlLimits {
  double error_rad = 0.5236;  // attitude error limit (any axis)
  double persist_s = 20.0;    // how long beyond it before the run ends
};
class LossOfControlMonitor {
 public:
  // Body rates this far beyond anything the autopilot commands (3 deg/s) ...
  static constexpr double kTumbleRateRadS = 20.0 * kDegToRad;
  // ... for longer than this are a tumble.
  static constexpr double kTumblePersistS = 2.0;
  // An error that has not fallen by this from its peak over the persistence time is not closing.
  static constexpr double kMinProgressRad = 10.0 * kDegToRad;

  // One minor cycle; true when control is lost.
  bool update(double t_s, const Eigen::Vector3d& body_rates_rad_s,
              const Eigen::Vector3d& attitude_error_rad, const LossOfControlLimits& limits);

 private:
  std::optional<double> tumbling_since_s_, beyond_since_s_;
  double beyond_peak_rad_ = 0;  // the window's peak error
};

// The orbiter's entry limits, watched every minor cycle from the abort command to the end
// (docs/aborts.md): dynamic pressure, heating rate, normal load; q-alpha while the abort engines
// burn. A breach does not end the run (the whole abort is flown and judged at the end).
struct EntryLimitInput {
  double t_s = 0;
  double q_psf = 0;
  double heating_btu_ft2_s = 0;
  double normal_load_g = 0;    // aerodynamic, -F_z / (m g0); its magnitude is judged
  double total_alpha_rad = 0;  // angle between body X and the air-relative velocity
  bool powered = false;        // abort engines burning: q-alpha counts
};
// The total angle of attack, body X to the air-relative velocity, from the body-axis air
// velocity: acos(V_x / |V|) (= acos(cos alpha cos beta) for alpha = atan2(V_z, V_x),
// beta = atan2(V_y, hypot(V_x, V_z))), without their cosines; 0 at rest.
double total_angle_of_attack(const Eigen::Vector3d& air_velocity_body_fps);
// The angle of one AERO output, its beta rule kept (beta zero at rest: the side velocity it
// ignored is left out here too). The one form the peaks, the abort limits and the telemetry's
// q-alpha read, so that a sample flown at the peak's time shows the peak to the last bit.
double total_angle_of_attack(const AeroOutput& aero);
// An upper bound of q times that angle, psf*deg, without the arc cosine: with c = V_x / |V|,
// acos c = 2 asin(sqrt((1 - c) / 2)) <= pi sqrt((1 - c) / 2), since asin x <= pi x / 2 on
// [0, 1]. The peaks and the limits need the angle only where this bound reaches them.
double q_alpha_bound_psf_deg(const AeroOutput& aero);
// The first limit broken, in the order q, heating, normal load, q-alpha; nothing when all hold.
std::optional<LimitBreach> entry_limit_breach(const OrbiterLimits& limits,
                                              const EntryLimitInput& in);

// What the monitors watch after a minor cycle.
struct MonitorInput {
  double t_s = 0;
  const RigidBodyState* body = nullptr;
  double altitude_ft = 0;
  Eigen::Vector3d attitude_error_rad = Eigen::Vector3d::Zero();
  std::optional<double> insertion_t_s;
  double post_insertion_coast_s = 0;
  double max_time_s = 0;
  LossOfControlLimits loss_of_control;
};
// The first monitor that fires, in this order: non-finite state, ground impact, coast complete,
// time limit, loss of control (which is updated only when none before it fired).
std::optional<TerminationReason> first_termination(const MonitorInput& in,
                                                   LossOfControlMonitor& loss_of_control);

// Whether a termination reason is a failure of the run (an abort run completes whatever it was).
RunStatus status_of(TerminationReason r, bool abort_run);

}  // namespace lass
