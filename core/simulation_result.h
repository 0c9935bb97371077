#pragma once
// What a LASS run produces: the event list, the READO time history and the summary the seed's
// printout gave (insertion state, targets, peaks). Plain data; api/ renders it as JSON.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/initia.h"
#include "core/scenario.h"

namespace lass {

enum class Phase {
  kBoost,         // mated vehicle, booster engines burning
  kStaging,       // booster engines off, before separation (KC11)
  kOrbiterCoast,  // separated, before orbiter ignition (KC12)
  kOrbiterBurn,   // orbiter engines burning to insertion
  kOrbitCoast,    // after insertion cut-off
  kAbortBurn,     // orbiter engines burning under abort guidance (ABGUID)
  kAbortCoast,    // after the abort cut-off: post-burnout control (PBC)
};
const char* to_string(Phase p);

// How a run ended. The api layer spells these for JSON (api/result_strings.h).
enum class RunStatus {
  kCompleted,  // ran to a planned end (an abort run that reached any end completed)
  kFailed,     // ended short of one: impact, divergence, time limit, depletion, INITIA
};

enum class TerminationReason {
  kNone,                 // still flying
  kCoastComplete,        // the post-insertion coast has run its length
  kGroundImpact,         // altitude below zero after the liftoff clearance time
  kTimeLimit,            // max_time_s reached
  kLossOfControl,        // attitude error beyond the limit and not closing, or a tumble
  kNonFiniteState,       // the state diverged (NaN or infinity)
  kPropellantDepleted,   // the orbiter ran dry before the insertion velocity
  kTerminalEnergyState,  // an abort's PBC reached the terminal energy state
  kInitiaFailed,         // INITIA found no solution (SimulationResult::initia_error says why)
};
// The reason's name, also the detail of the "end" event and an abort's fallback outcome reason.
const char* to_string(TerminationReason r);

enum class CutoffReason { kNone, kTgo, kFuel };                // an abort's engine cut-off
enum class AbortOutcome { kPending, kSuccess, kMiss, kLoss };  // judged at the run's end

struct Event {
  double t_s = 0;
  std::string kind;    // liftoff, thrust_limit_start, pitch_profile_cutoff, booster_cutoff, ...
  std::string detail;  // human-readable note
};

// One READO sample (5.10); angles in rad, rates in rad/s; the api layer converts to the
// telemetry dictionary's units.
struct Sample {
  double t_s = 0;
  Phase phase = Phase::kBoost;
  double altitude_ft = 0, altitude_rate_fps = 0;
  double inertial_velocity_fps = 0, relative_velocity_fps = 0;
  double inertial_flight_path_rad = 0, relative_flight_path_rad = 0;
  double lat_rad = 0, lon_rad = 0;  // geocentric latitude, earth-fixed longitude
  double mach = 0, q_psf = 0, alpha_rad = 0, beta_rad = 0;
  double total_alpha_rad = 0;  // body X to the air-relative velocity (monitors.h): q-alpha's angle
  double accel_g = 0, thrust_accel_g = 0, throttle = 0;
  double weight_lb = 0, fuel_remaining_lb = 0;
  double theta_rad = 0, psi_rad = 0, phi_rad = 0;              // Euler angles (EOM)
  double theta_cmd_rad = 0, psi_cmd_rad = 0, phi_cmd_rad = 0;  // guidance command
  double pitch_error_rad = 0, yaw_error_rad = 0, roll_error_rad = 0;
  double p_rad_s = 0, q_rad_s = 0, r_rad_s = 0;
  double pitch_gimbal_rad = 0, yaw_gimbal_rad = 0;  // engine 1
  double tgo_s = 0;
  double heating_btu_ft2_s = 0;
  double range_from_pad_nmi = 0, range_to_site_nmi = 0;
  // READO display angles (5.10.1).
  double compass_heading_rad = 0, range_heading_rad = 0, bank_rad = 0;
  double pitch_lv_rad = 0, yaw_lv_rad = 0, roll_lv_rad = 0;
  // Study parameters: guidance's desired acceleration (TAG) and velocity to be gained, in the
  // guidance frame (radial, cross, downrange), aerodynamic loads in body axes.
  double tag_r_fps2 = 0, tag_y_fps2 = 0, tag_z_fps2 = 0, vg_fps = 0;
  double aero_fx_lbf = 0, aero_fy_lbf = 0, aero_fz_lbf = 0;
  double aero_mx_ftlbf = 0, aero_my_ftlbf = 0, aero_mz_ftlbf = 0;
  double pitch_gimbal_2_rad = 0, yaw_gimbal_2_rad = 0;  // engine 2
  double surface_my_ftlbf = 0;                          // aerosurfaces' pitch trim moment
  bool trim_saturated = false;  // aero moment beyond the surfaces' authority, some axis
  const char* guidance_mode = "pitch_profile";
};

// Orbit of a state vector; altitudes above the mean radius, as INITIA defines its targets.
struct OrbitSummary {
  double radius_ft = 0, altitude_ft = 0, velocity_fps = 0, flight_path_rad = 0;
  double perigee_alt_ft = 0, apogee_alt_ft = 0, inclination_rad = 0;
  double semi_major_axis_ft = 0, eccentricity = 0;
};
OrbitSummary orbit_summary(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double mu,
                           double mean_radius_ft, const Eigen::Vector3d& pole_unit);

struct InsertionSummary {
  double t_s = 0;
  Eigen::Vector3d r_eci_ft = Eigen::Vector3d::Zero(), v_eci_fps = Eigen::Vector3d::Zero();
  OrbitSummary orbit;
  double propellant_remaining_lb = 0;
  double velocity_error_fps = 0;  // |V| - target |V| at cut-off
};

struct Peaks {
  double max_q_psf = 0, max_q_t_s = 0;
  double max_accel_g = 0, max_accel_mated_g = 0, max_accel_orbiter_g = 0;
  double max_alpha_rad = 0, max_heating_btu_ft2_s = 0;
  double max_attitude_error_after_eguidance_rad = 0;  // settled: 15 s after each commanded step
  double max_attitude_error_transient_rad = 0;        // including the steps' transients
  // q times the total angle of attack while the engines burn (the structural load of the stack
  // under thrust; winds raise it), and when.
  double max_q_alpha_psf_deg = 0, max_q_alpha_t_s = 0;
};

// The first of the orbiter's limits (OrbiterLimits) an abort broke.
struct LimitBreach {
  std::string limit;       // the limit's field name: max_q_psf, max_heating_rate_btu_ft2_s, ...
  double value = 0;        // the value that broke it, in the limit's unit
  double limit_value = 0;  // the limit
  double t_s = 0;
};

// Every criterion's fractional margin of a judged abort, smallest first (abort_margins,
// core/abort_modes.h): the first is the abort's margin.
struct AbortMargins {
  static constexpr std::size_t kMaxCriteria = 8;
  std::array<double, kMaxCriteria> smallest_first{};
  std::size_t count = 0;
};

// One candidate the abort-mode determinator flew in fast time (core/abort_modes.h).
struct AbortCandidate {
  AbortConfig config;  // the fixed-mode abort block flown (mode, site, searched parameters)
  // What made it from the request: the site (into the request's sites) and the profile (into
  // abort_profiles()); empty for the abort to orbit.
  std::optional<std::size_t> site_index, profile_index;
  AbortOutcome outcome = AbortOutcome::kPending;
  std::string outcome_reason;
  double range_to_site_nmi = 0, terminal_altitude_ft = 0;  // NaN: no terminal state
  double margin = 0;     // margins' first: > 0 inside every criterion, < 0 short of one
  AbortMargins margins;  // every criterion's (the choice's ties)
};

// The determinator's decision: every candidate flown and the one picked.
struct AbortDecision {
  std::vector<AbortCandidate> candidates;
  std::size_t chosen = 0;
};

// The abort of 5.1 / 5.9 and how it ended (study objective 2.2 d).
struct AbortSummary {
  double commanded_t_s = 0;
  AbortMode mode_flown = AbortMode::kLaunchSite;  // never kAuto: what was flown
  AbortFailure failure = AbortFailure::kBoosterShutdown;
  std::string site_name;                  // flown to; empty for an abort to orbit
  std::optional<AbortDecision> decision;  // mode auto: the candidates weighed
  std::optional<OrbitSummary> orbit;      // abort to orbit: the orbit at the end of the burn
  double orbit_propellant_fraction = 0;   // ... and the orbiter's propellant left, of its load
  double margin = 0;                      // margins' first, of this outcome
  AbortMargins margins;                   // every criterion's, smallest first
  std::optional<double> cutoff_t_s;
  CutoffReason cutoff_reason = CutoffReason::kNone;
  bool terminal_reached = false;
  double terminal_t_s = 0, terminal_altitude_ft = 0, terminal_relative_velocity_fps = 0;
  double terminal_lat_rad = 0, terminal_lon_rad = 0, terminal_range_to_site_nmi = 0;
  double terminal_alpha_rad = 0, terminal_relative_flight_path_rad = 0, terminal_weight_lb = 0;
  // Peaks from the abort command to the end.
  double max_q_psf = 0, max_accel_g = 0, max_alpha_rad = 0, max_heating_btu_ft2_s = 0;
  double max_normal_load_g = 0;             // aerodynamic, -F_z / (m g0)
  double max_q_alpha_psf_deg = 0;           // q times total angle of attack, abort engines burning
  std::optional<LimitBreach> limit_broken;  // the first limit broken, judged at the end
  AbortOutcome outcome = AbortOutcome::kPending;
  std::string outcome_reason;  // why, for a reader
  const char* cause = "";      // a miss's or loss's physical cause (abort_outcome.h), "" success
};

struct SimulationResult {
  RunStatus status = RunStatus::kCompleted;
  TerminationReason termination_reason = TerminationReason::kNone;
  std::string initia_error;  // with TerminationReason::kInitiaFailed
  std::vector<Event> events;
  std::vector<Sample> samples;
  std::optional<InsertionSummary> insertion;
  LaunchTargets targets;
  double target_inclination_rad = 0;
  double launch_azimuth_rad = 0;
  Peaks peaks;
  double end_t_s = 0;
  std::optional<AbortSummary> abort;  // when the scenario commanded one
  // The first time the flying configuration's structural q-alpha limit (Configuration::
  // max_q_alpha_psf_deg) was exceeded under thrust before any abort: the vehicle is lost there
  // (an abort commanded later inherits it as the limit its orbiter broke).
  std::optional<LimitBreach> structural_breach;
};

}  // namespace lass
