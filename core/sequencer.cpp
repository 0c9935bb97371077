#include "core/sequencer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/abort_modes.h"
#include "core/abort_outcome.h"
#include "core/constants.h"
#include "core/earth.h"
#include "core/flight_forces.h"
#include "core/flight_state.h"
#include "core/frames.h"
#include "core/guidance_inputs.h"
#include "core/phase_machine.h"
#include "core/post_burnout.h"
#include "core/readout.h"

namespace lass {

const char* to_string(Phase p) {
  switch (p) {
    case Phase::kBoost:
      return "boost";
    case Phase::kStaging:
      return "staging";
    case Phase::kOrbiterCoast:
      return "orbiter_coast";
    case Phase::kOrbiterBurn:
      return "orbiter_burn";
    case Phase::kOrbitCoast:
      return "orbit_coast";
    case Phase::kAbortBurn:
      return "abort_burn";
    case Phase::kAbortCoast:
      return "abort_coast";
  }
  return "unknown";
}

const char* to_string(TerminationReason r) {
  switch (r) {
    case TerminationReason::kNone:
      return "";
    case TerminationReason::kCoastComplete:
      return "coast_complete";
    case TerminationReason::kGroundImpact:
      return "ground_impact";
    case TerminationReason::kTimeLimit:
      return "time_limit";
    case TerminationReason::kLossOfControl:
      return "loss_of_control";
    case TerminationReason::kNonFiniteState:
      return "non_finite_state";
    case TerminationReason::kPropellantDepleted:
      return "propellant_depleted";
    case TerminationReason::kTerminalEnergyState:
      return "terminal_energy_state";
    case TerminationReason::kInitiaFailed:
      return "initia";
  }
  return "unknown";
}

namespace {

// Attitude errors count as settled this long after each commanded step (GTPPCO, ignition).
constexpr double kSettleS = 15.0;
// Angle of attack is of interest (and its peak recorded) only once the air loads are felt.
constexpr double kAlphaPeakMinQPsf = 1.0;

void set_configuration(FlightState& s, const Configuration& cfg) {
  s.cfg = &cfg;
  s.z_cf_ft = 0;
  for (const auto& p : cfg.engines.positions_ft) s.z_cf_ft += p.z() / cfg.engines.count();
  s.engine_groups = engine_groups(cfg.engines, engine_factors(s));
}

// FUN over one flight state: the seed's master control (5.1), one object per call so that the
// steps read the context, the state and the callbacks by name.
class Fun {
 public:
  Fun(const FlightContext& c, FlightState& s, const std::function<void(const Sample&)>* on_sample,
      const std::function<void(const Event&)>* on_event, bool keep_samples, double& last_sample_t)
      : c_(c),
        s_(s),
        on_sample_(on_sample),
        on_event_(on_event),
        keep_samples_(keep_samples),
        last_sample_t_(last_sample_t) {}

  // One major cycle: the abort test, GUIDAN (or ABGUID / PBC), then the minor cycles.
  void major_cycle() {
    if (s_.finished) return;
    if (c_.sc.abort.enabled && !s_.abort_commanded &&
        s_.t >= c_.sc.abort.time_s - kScheduleToleranceS)
      command_abort();
    if (s_.engines_on && s_.unlimited_thrust_accel_fps2 == 0)  // just ignited: not yet known
      s_.unlimited_thrust_accel_fps2 = unlimited_thrust(s_, s_.env).thrust_total_lbf / s_.mass_slug;
    if (s_.abort_guidance)
      abort_guidance();
    else
      launch_guidance();  // also an abort to orbit
    if (s_.t == 0.0) record_sample(), s_.next_sample_t = c_.sc.sample_interval_s;
    for (int pass = 1; pass <= c_.minor_per_major && !s_.finished; ++pass) minor_cycle(pass);
  }

  void emit(const std::string& kind, const std::string& detail = "") {
    emit_at(s_.t, kind, detail);
  }

 private:
  // One minor cycle: propulsion (with the cut-offs inside the step), EOM, then the sequencing.
  void minor_cycle(int pass) {
    const double dt = c_.sc.minor_step_s;
    InsertionTest insertion = s_.insertion;
    const ThrustStep ts = thrust_step(c_, s_, insertion);
    s_.insertion = insertion;
    if (ts.limited && !s_.thrust_limit_seen && s_.phase == Phase::kBoost) {
      s_.thrust_limit_seen = true;
      emit("thrust_limit_start", "mated vehicle reaches its acceleration limit");
    }
    s_.throttle = ts.throttle;
    s_.unlimited_thrust_accel_fps2 = ts.unlimited_thrust_accel_fps2;
    s_.thrust_accel_fps2 = ts.thrust.force_lbf.norm() / s_.mass_slug;
    s_.accel_g = (ts.thrust.force_lbf + s_.env.aero.force_body_lbf).norm() / s_.mass_slug / kG0Fps2;
    if (ts.full_step && ts.fraction == 1.0) {
      s_.body = *ts.full_step;
      s_.seed = *ts.full_step_seed;
    } else {
      integrate(c_, s_, s_.body, s_.seed, ts.thrust, s_.env, dt);
    }
    s_.mass_slug -= ts.mass_flow_slug_s * dt;
    s_.propellant_slug = std::max(0.0, s_.propellant_slug - ts.mass_flow_slug_s * dt);
    s_.t = std::round((s_.t + dt) * kTimeTicksPerS) / kTimeTicksPerS;
    if (ts.cutoff != CutoffCause::kNone && !cutoff(ts.cutoff)) return;
    if (s_.phase == Phase::kStaging &&
        s_.t >= s_.cutoff_t + c_.sc.separation_delay_s - kScheduleToleranceS)
      separation();
    if (s_.phase == Phase::kOrbiterCoast &&
        s_.t >= s_.separation_t + c_.sc.ignition_delay_s - kScheduleToleranceS)
      ignition();
    if (s_.phase == Phase::kAbortCoast) dump_propellant(dt);
    run_autopilot(pass);
    track_peaks();
    if (s_.phase == Phase::kAbortCoast) check_terminal_state();
    if (s_.t >= s_.next_sample_t - kScheduleToleranceS) {
      record_sample();
      s_.next_sample_t += c_.sc.sample_interval_s;
    }
    check_termination();
  }

  // The engines went out inside the step just flown. False when that ended the run.
  bool cutoff(CutoffCause cause) {
    s_.engines_on = false;
    const Phase from = s_.phase;
    s_.phase = next_phase(from, PhaseTrigger::kCutoff).value_or(from);
    if (from == Phase::kBoost) {
      s_.cutoff_t = s_.t;
      emit("booster_cutoff", "booster propellant depleted (M_CO)");
    } else if (from == Phase::kAbortBurn) {
      const bool tgo = cause == CutoffCause::kAbortTgo;
      s_.result.abort->cutoff_t_s = s_.t;
      s_.result.abort->cutoff_reason = tgo ? CutoffReason::kTgo : CutoffReason::kFuel;
      // Burnt to depletion inside the step: what its fraction left is rounding, not propellant
      // to dump (a few 1e-12 slug of it started and ended a dump in the same cycle).
      if (!tgo) s_.propellant_slug = 0;
      emit("abort_cutoff", tgo ? "T_GO below 1 s" : "orbiter propellant depleted");
    } else if (propellant_depleted(from, true, s_.insertion.velocity_reached)) {
      emit("orbiter_depletion", "orbiter propellant depleted before insertion");
      finish(TerminationReason::kPropellantDepleted);
      return false;
    } else if (from == Phase::kOrbiterBurn) {
      s_.insertion_t = s_.t;
      record_insertion();
    }
    return true;
  }

  void separation() {
    s_.phase = *next_phase(s_.phase, PhaseTrigger::kSeparation);
    s_.separation_t = s_.t;
    set_configuration(s_, c_.vehicle->orbiter);
    s_.mass_slug = c_.vehicle->orbiter_gross_weight_lb() / kG0Fps2;
    s_.propellant_slug = c_.vehicle->orbiter_propellant_weight_lb / kG0Fps2;
    s_.seed.reset();
    s_.ideal.reset();
    s_.conventional.reset();
    emit("separation", "orbiter separates (KC11)");
  }

  void ignition() {
    const PhaseTrigger trigger =
        s_.abort_guidance ? PhaseTrigger::kAbortIgnition : PhaseTrigger::kIgnition;
    s_.phase = *next_phase(s_.phase, trigger);
    s_.engines_on = true;
    s_.settle_until_s = s_.t + kSettleS;
    emit("orbiter_ignition", "orbiter engines start (KC12)");
  }

  // GUIDAN (5.4): the pitch profile, then E-guidance.
  void launch_guidance() {
    const GuidanceInput gi = launch_guidance_input(c_, s_);
    const GuidanceMode before = s_.cmd.mode;
    s_.cmd = s_.guidance.update(gi);
    if (before == GuidanceMode::kPitchProfile && s_.cmd.mode != GuidanceMode::kPitchProfile &&
        !s_.eguidance_seen) {
      s_.eguidance_seen = true;
      s_.settle_until_s = s_.t + kSettleS;
      emit("pitch_profile_cutoff", "E-guidance takes over (GTPPCO)");
    }
  }

  // ABGUID while the orbiter burns (attitude held before ignition), PBC after the cut-off.
  void abort_guidance() {
    if (s_.phase == Phase::kAbortCoast) {
      s_.cmd.attitude =
          post_burnout_control(pbc_config(c_), pbc_input(s_, normal_load_g())).attitude;
      s_.cmd.t_go_s = 0;
      return;
    }
    const bool burning = s_.engines_on && s_.phase == Phase::kAbortBurn;
    s_.abort_cmd = s_.abort_guidance->update(abort_guidance_input(c_, s_, burning));
    s_.cmd.attitude = s_.abort_cmd.attitude;
    s_.cmd.t_go_s = s_.abort_cmd.t_go_s;
    if (burning && s_.abort_cmd.mode == AbortGuidanceMode::kClosedLoop && !s_.closed_loop_seen) {
      s_.closed_loop_seen = true;
      emit("closed_loop_start", "ABGUID closed-loop explicit guidance");
    }
    if (burning && s_.abort_cmd.cutoff_requested && !s_.abort_cutoff_at_s)
      s_.abort_cutoff_at_s = s_.t + std::max(0.0, s_.abort_cmd.t_go_s);  // cut inside the cycle
  }

  // 5.1: at ABTT the abort is commanded. Before separation the booster engines are shut off and
  // the normal separation sequence follows; after separation no second shutdown is attempted.
  // An orbiter engine out fails one engine now. An abort to orbit keeps GUIDAN, retargeted to
  // the abort's orbit; the other modes hand over to ABGUID.
  void command_abort() {
    const AbortConfig& a = c_.sc.abort;
    s_.abort_commanded = true;
    s_.result.abort = AbortSummary{};
    AbortSummary& summary = *s_.result.abort;
    summary.commanded_t_s = s_.t;
    summary.mode_flown = a.mode;
    summary.failure = a.failure;
    if (a.mode != AbortMode::kOrbit) summary.site_name = a.site_name;
    summary.limit_broken = s_.result.structural_breach;  // the stack broke up before the abort
    summary.decision = std::move(s_.abort_decision);
    s_.abort_decision.reset();
    emit("abort_commanded", abort_description(a));
    const Phase from = s_.phase;
    if (a.failure == AbortFailure::kOrbiterEngineOut && from == Phase::kOrbiterBurn) fail_engine();
    if (a.mode == AbortMode::kOrbit) {
      s_.guidance.retarget(insertion_targets(c_.sc.earth, a.orbit_perigee_altitude_ft,
                                             a.orbit_apogee_altitude_ft, c_.sc.perigee_phase_rad),
                           s_.t);
      if (from == Phase::kBoost) s_.phase = *next_phase(from, PhaseTrigger::kAbortCommanded);
    } else {
      s_.abort_guidance.emplace(abort_guidance_config(c_, s_));
      s_.phase = next_phase(from, PhaseTrigger::kAbortCommanded).value_or(from);
    }
    if (from == Phase::kBoost) {
      s_.engines_on = false;
      s_.cutoff_t = s_.t;
      emit("booster_cutoff", "booster engines shut off by the abort");
    }
  }

  static std::string abort_description(const AbortConfig& a) {
    switch (a.mode) {
      case AbortMode::kLaunchSite:
        return "return to " + a.site_name + " (pitch-around)";
      case AbortMode::kDownrange:
        return "abort downrange to " + a.site_name;
      case AbortMode::kOrbit:
        return "abort to orbit";
      case AbortMode::kAuto:
        break;
    }
    return "abort";
  }

  // One of the orbiter's engines (the first) fails: its P_E(i) goes to 0, the others carry on.
  void fail_engine() {
    s_.engine_out = true;
    s_.engine_factor.fill(0.0);
    const std::vector<double>& factor = s_.cfg->engines.thrust_factor;
    for (int i = 1; i < s_.cfg->engines.count(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      s_.engine_factor[k] = factor.empty() ? 1.0 : factor[k];
    }
    s_.engine_groups = engine_groups(s_.cfg->engines, engine_factors(s_));
    s_.unlimited_thrust_accel_fps2 = unlimited_thrust(s_, s_.env).thrust_total_lbf / s_.mass_slug;
    emit("engine_out", "orbiter engine 1 fails");
  }

  // The autopilot's pass at the state just flown, with the environment of that state (which the
  // next minor cycle and the next guidance cycle use too).
  void run_autopilot(int pass) {
    environment(c_, s_, s_.body, s_.env);
    // ATENG at this pressure: total_thrust's thrust_per_engine_lbf at EPT = 1 (x * 1.0 == x),
    // without summing the engines' forces and moments, which are not needed here.
    const double per_engine_lbf =
        s_.engines_on ? engine_thrust_lbf(s_.cfg->engines, s_.env.atmosphere.pressure_psf) : 0.0;
    AutopilotInput in;
    in.pass = pass;
    in.time_s = s_.t;
    in.attitude = s_.body.euler;
    in.command = s_.cmd.attitude;
    in.body_rates_rad_s = s_.body.body_rates_rad_s;
    in.mass = s_.env.mass;
    in.engine_thrust_lbf = per_engine_lbf * s_.throttle;  // T_i = ATENG * EPT * P_E(i)
    in.engine_factor = engine_factors(s_);
    in.engine_groups = &s_.engine_groups;
    in.engines_on = s_.engines_on;
    in.separated = s_.phase != Phase::kBoost && s_.phase != Phase::kStaging;
    in.pressure_psf = s_.env.atmosphere.pressure_psf;
    in.aero_moment_ftlbf = s_.env.aero.static_moment_body_ftlbf;
    in.q_psf = s_.env.aero.q_psf;
    in.mach = s_.env.aero.mach;
    in.surface_mach_hint = &s_.env.surface_hint;
    const bool use_conventional = c_.sc.autopilot == AutopilotKind::kConventional && s_.engines_on;
    if (use_conventional)
      s_.ap = s_.conventional.step(*s_.cfg, in);
    else
      s_.ideal.step(*s_.cfg, in, s_.ap);  // in place: no copy of the output
  }

  void track_peaks() {
    const AeroOutput& aero = s_.env.aero;
    // Once per cycle, for the q-alpha under thrust (the peaks and the limits; unused in a coast),
    // and only where its bound reaches what they watch: below it, 0 changes nothing either.
    const double total_alpha =
        s_.engines_on && q_alpha_bound_psf_deg(aero) > q_alpha_watched_psf_deg()
            ? total_angle_of_attack(aero)
            : 0.0;
    // The heating rate's power the same way: where its bound is below every peak and limit
    // watched, the rate moves none of them, and 0 does not either.
    const double heating =
        heating_rate_bound_btu_ft2_s(aero.density_ratio, aero.airspeed_fps) > heating_watched()
            ? aero.heating_btu_ft2_s()
            : 0.0;
    if (s_.abort_commanded) {
      AbortSummary& a = *s_.result.abort;
      EntryLimitInput lim;
      lim.t_s = s_.t;
      lim.q_psf = aero.q_psf;
      lim.heating_btu_ft2_s = heating;
      lim.normal_load_g = normal_load_g();
      lim.total_alpha_rad = total_alpha;
      lim.powered = s_.engines_on && s_.phase == Phase::kAbortBurn;
      if (lim.powered)
        a.max_q_alpha_psf_deg =
            std::max(a.max_q_alpha_psf_deg, lim.q_psf * lim.total_alpha_rad * kRadToDeg);
      a.max_normal_load_g = std::max(a.max_normal_load_g, std::abs(lim.normal_load_g));
      if (!a.limit_broken) {
        a.limit_broken = entry_limit_breach(c_.vehicle->orbiter_limits, lim);
        if (a.limit_broken) emit("limit_broken", limit_breach_text(*a.limit_broken));
      }
      a.max_q_psf = std::max(a.max_q_psf, aero.q_psf);
      a.max_accel_g = std::max(a.max_accel_g, s_.accel_g);
      if (aero.q_psf > kAlphaPeakMinQPsf)
        a.max_alpha_rad = std::max(a.max_alpha_rad, std::abs(aero.alpha_rad));
      a.max_heating_btu_ft2_s = std::max(a.max_heating_btu_ft2_s, heating);
    }
    Peaks& pk = s_.result.peaks;
    if (aero.q_psf > pk.max_q_psf) {
      pk.max_q_psf = aero.q_psf;
      pk.max_q_t_s = s_.t;
    }
    pk.max_accel_g = std::max(pk.max_accel_g, s_.accel_g);
    if (s_.phase == Phase::kBoost)
      pk.max_accel_mated_g = std::max(pk.max_accel_mated_g, s_.accel_g);
    if (s_.phase == Phase::kOrbiterBurn || s_.phase == Phase::kOrbitCoast)
      pk.max_accel_orbiter_g = std::max(pk.max_accel_orbiter_g, s_.accel_g);
    if (aero.q_psf > kAlphaPeakMinQPsf)
      pk.max_alpha_rad = std::max(pk.max_alpha_rad, std::abs(aero.alpha_rad));
    if (s_.engines_on) track_q_alpha(aero.q_psf * total_alpha * kRadToDeg);
    pk.max_heating_btu_ft2_s = std::max(pk.max_heating_btu_ft2_s, heating);
    // Attitude errors under E-guidance, powered flight: the peak of the transients that follow a
    // commanded step (the switch at GTPPCO, orbiter ignition), and the largest error once the
    // autopilot has settled (kSettleS after each step).
    if (s_.eguidance_seen && s_.engines_on) {
      const double err = s_.ap.attitude_error_rad.cwiseAbs().maxCoeff();
      pk.max_attitude_error_transient_rad = std::max(pk.max_attitude_error_transient_rad, err);
      if (s_.t >= s_.settle_until_s)
        pk.max_attitude_error_after_eguidance_rad =
            std::max(pk.max_attitude_error_after_eguidance_rad, err);
    }
  }

  // The least heating rate that would move a peak or break a limit (track_peaks).
  double heating_watched() const {
    double watched = s_.result.peaks.max_heating_btu_ft2_s;
    if (s_.abort_commanded) {
      const AbortSummary& a = *s_.result.abort;
      watched = std::min(watched, a.max_heating_btu_ft2_s);
      if (!a.limit_broken)
        watched = std::min(watched, c_.vehicle->orbiter_limits.max_heating_rate_btu_ft2_s);
    }
    return watched;
  }

  // The least q-alpha under thrust that would move a peak or break a limit (track_peaks).
  double q_alpha_watched_psf_deg() const {
    double watched = s_.result.peaks.max_q_alpha_psf_deg;
    const double limit = s_.cfg->max_q_alpha_psf_deg;
    if (limit > 0 && !s_.abort_commanded && !s_.result.structural_breach)
      watched = std::min(watched, limit);
    if (s_.abort_commanded && s_.phase == Phase::kAbortBurn) {
      const AbortSummary& a = *s_.result.abort;
      watched = std::min(watched, a.max_q_alpha_psf_deg);
      if (!a.limit_broken)
        watched = std::min(watched, c_.vehicle->orbiter_limits.max_q_alpha_psf_deg);
    }
    return watched;
  }

  // q-alpha under thrust: the peak, and the configuration's structural limit before an abort.
  void track_q_alpha(double q_alpha) {
    Peaks& pk = s_.result.peaks;
    if (q_alpha > pk.max_q_alpha_psf_deg) {
      pk.max_q_alpha_psf_deg = q_alpha;
      pk.max_q_alpha_t_s = s_.t;
    }
    const double limit = s_.cfg->max_q_alpha_psf_deg;
    if (limit > 0 && q_alpha > limit && !s_.abort_commanded && !s_.result.structural_breach) {
      s_.result.structural_breach = LimitBreach{"max_q_alpha_psf_deg", q_alpha, limit, s_.t};
      emit("q_alpha_over_limit",
           s_.cfg->name + " " + limit_breach_text(*s_.result.structural_breach));
    }
  }

  double normal_load_g() const {
    return -s_.env.aero.force_body_lbf.z() / (s_.mass_slug * kG0Fps2);
  }

  // After an abort cut-off the propellant left aboard is dumped at the vehicle's rate (the
  // Shuttle dumped OMS propellant for TAL and RTLS); FAT follows the falling mass.
  void dump_propellant(double dt) {
    const double dm =
        propellant_dumped_slug(s_.propellant_slug, c_.vehicle->orbiter_limits.dump_rate_lb_s, dt);
    if (dm > 0 && !s_.dump_started) {
      s_.dump_started = true;
      emit("propellant_dump_start",
           fmt1(s_.propellant_slug * kG0Fps2) + " lb of propellant aboard after the cut-off");
    }
    s_.mass_slug -= dm;
    s_.propellant_slug -= dm;
    if (s_.dump_started && !s_.dump_ended && s_.propellant_slug <= 0) {
      s_.dump_ended = true;
      s_.propellant_slug = 0;
      emit("propellant_dump_end", "propellant dumped");
    }
  }

  // The terminal state (5.9.3 and docs/aborts.md), each minor cycle: the airspeed has fallen to
  // the energy-equivalent velocity of the terminal state at the present altitude, with the orbiter
  // established in a glide. Energy reached outside the glide: PBC flies on.
  void check_terminal_state() {
    if (s_.finished) return;
    const double v_eq =
        energy_equivalent_velocity(s_.env.altitude_ft, c_.sc.abort.terminal_velocity_fps,
                                   c_.sc.abort.terminal_altitude_ft, kG0Fps2);
    const AeroOutput& aero = s_.env.aero;
    const double alpha = aero.alpha_rad, gamma_r = aero.flight_path_angle_rel_rad();
    const OrbiterLimits& lim = c_.vehicle->orbiter_limits;
    if (!terminal_state_reached(lim, aero.airspeed_fps, v_eq, alpha, gamma_r)) {
      if (aero.airspeed_fps <= v_eq && !s_.energy_before_glide_seen) {
        s_.energy_before_glide_seen = true;
        emit("terminal_energy_outside_glide", "alpha " + fmt1(alpha * kRadToDeg) +
                                                  " deg, gamma_R " + fmt1(gamma_r * kRadToDeg) +
                                                  " deg: PBC flies on to the glide");
      }
      return;
    }
    AbortSummary& a = *s_.result.abort;
    a.terminal_reached = true;
    a.terminal_t_s = s_.t;
    a.terminal_altitude_ft = s_.env.altitude_ft;
    a.terminal_relative_velocity_fps = aero.airspeed_fps;
    a.terminal_alpha_rad = alpha;
    a.terminal_relative_flight_path_rad = gamma_r;
    a.terminal_weight_lb = s_.mass_slug * kG0Fps2;
    const GeocentricPosition g = geocentric_from_inertial(
        c_.init.tip.transpose() * s_.body.position_ft, c_.sc.earth.rotation_rad_s, s_.t);
    a.terminal_lat_rad = g.latitude_rad;
    a.terminal_lon_rad = g.longitude_rad;
    a.terminal_range_to_site_nmi = range_to_site_nmi(c_, s_);
    emit("terminal_energy_state", "airspeed at the energy-equivalent velocity in a glide (PBC)");
    finish(TerminationReason::kTerminalEnergyState);
  }

  void check_termination() {
    if (s_.finished) return;
    MonitorInput in;
    in.t_s = s_.t;
    in.body = &s_.body;
    in.altitude_ft = s_.env.altitude_ft;
    in.attitude_error_rad = s_.ap.attitude_error_rad;
    in.insertion_t_s = s_.insertion_t;
    in.post_insertion_coast_s = c_.sc.post_insertion_coast_s;
    in.max_time_s = c_.sc.max_time_s;
    in.loss_of_control = {c_.sc.loss_of_control_error_rad, c_.sc.loss_of_control_persist_s};
    if (const auto reason = first_termination(in, s_.loss_of_control)) finish(*reason);
  }

  void finish(TerminationReason reason) {
    if (s_.finished) return;
    SimulationResult& r = s_.result;
    s_.finished = true;
    r.termination_reason = reason;
    r.end_t_s = s_.t;
    if (last_sample_t_ < s_.t) record_sample();
    if (r.abort) {
      AbortSummary& a = *r.abort;
      if (a.mode_flown == AbortMode::kOrbit && reason != TerminationReason::kGroundImpact) {
        a.orbit = r.insertion ? r.insertion->orbit
                              : orbit_summary(s_.body.position_ft, s_.body.velocity_fps,
                                              c_.sc.earth.mu_ft3_s2, c_.sc.earth.mean_radius_ft,
                                              c_.pole_unit);
        const double left_lb =
            r.insertion ? r.insertion->propellant_remaining_lb : s_.propellant_slug * kG0Fps2;
        a.orbit_propellant_fraction = left_lb / c_.vehicle->orbiter_propellant_weight_lb;
      }
      judge_abort(a, c_.sc.abort, c_.vehicle->orbiter_limits, reason);
      a.margins = abort_margins(a, c_.sc.abort, c_.vehicle->orbiter_limits);
      a.margin = a.margins.smallest_first[0];
    }
    r.status = status_of(reason, r.abort.has_value());
    emit("end", to_string(reason));
  }

  // The insertion cut-off: the state of the step's end, the event back-dated to the cut-off
  // inside the step.
  void record_insertion() {
    InsertionSummary ins;
    ins.t_s = s_.t - (1.0 - s_.insertion.cutoff_fraction) * c_.sc.minor_step_s;
    ins.r_eci_ft = c_.init.tip.transpose() * s_.body.position_ft;
    ins.v_eci_fps = c_.init.tip.transpose() * s_.body.velocity_fps;
    ins.orbit = orbit_summary(s_.body.position_ft, s_.body.velocity_fps, c_.sc.earth.mu_ft3_s2,
                              c_.sc.earth.mean_radius_ft, c_.pole_unit);
    ins.propellant_remaining_lb = s_.propellant_slug * kG0Fps2;
    ins.velocity_error_fps =
        s_.body.velocity_fps.norm() - s_.guidance.targets().target_velocity_fps;
    s_.result.insertion = ins;
    emit_at(ins.t_s, "insertion", "orbiter engine cut-off on the velocity test of 5.1");
  }

  void record_sample() {
    const bool observed = on_sample_ && *on_sample_;
    if (!keep_samples_ && !observed) {  // a sweep's or a study's flight: READO's work unseen
      last_sample_t_ = s_.t;
      return;
    }
    Sample smp = readout_sample(c_, s_);
    last_sample_t_ = smp.t_s;
    if (!keep_samples_) {
      (*on_sample_)(smp);
      return;
    }
    auto& kept = s_.result.samples;
    // The whole flight's samples at once (bounded): no reallocation and copying as it grows.
    const double expected = c_.sc.max_time_s / c_.sc.sample_interval_s + 2;
    if (kept.capacity() == 0 && expected >= 1)  // false for NaN too
      kept.reserve(static_cast<std::size_t>(std::min(expected, 4096.0)));
    kept.push_back(std::move(smp));
    if (observed) (*on_sample_)(s_.result.samples.back());
  }

  void emit_at(double t_s, const std::string& kind, const std::string& detail) {
    s_.result.events.push_back({t_s, kind, detail});
    if (on_event_ && *on_event_) (*on_event_)(s_.result.events.back());
  }

  const FlightContext& c_;
  FlightState& s_;
  const std::function<void(const Sample&)>* on_sample_;
  const std::function<void(const Event&)>* on_event_;
  bool keep_samples_;
  double& last_sample_t_;  // of the last sample recorded, kept or not (-inf: none yet)
};

// INITIA (5.2) and the pad state; nothing when INITIA finds no solution (`failed` says why).
std::optional<FlightState> launch(FlightContext& c, SimulationResult& failed) {
  const LaunchScenario& sc = c.sc;
  const EarthModel& e = sc.earth;
  const double lat_c =
      std::atan((1 - e.flattening) * (1 - e.flattening) * std::tan(sc.pad_geodetic_latitude_rad));
  InitiaInput in;
  in.pad_latitude_rad = lat_c;
  in.pad_longitude_rad = sc.pad_longitude_rad;
  in.pad_height_ft = sc.pad_height_ft;
  in.launch_azimuth_rad = sc.launch_azimuth_rad
                              ? *sc.launch_azimuth_rad
                              : due_azimuth_for_inclination(lat_c, sc.inclination_rad).value_or(0);
  in.inclination_rad = sc.inclination_rad;
  in.beta_rad = sc.beta_rad;
  in.perigee_altitude_ft = sc.perigee_altitude_ft;
  in.apogee_altitude_ft = sc.apogee_altitude_ft;
  in.perigee_phase_rad = sc.perigee_phase_rad;
  const InitiaOutcome out = initia(in, e);
  if (!out.result) {  // the api layer validates first; this is the last line of defence
    failed.status = RunStatus::kFailed;
    failed.termination_reason = TerminationReason::kInitiaFailed;
    failed.initia_error = out.error;
    return std::nullopt;
  }
  c.init = *out.result;
  c.pole_unit = c.init.w_ep.normalized();
  c.gravity.earth = e;
  c.gravity.pole_unit = c.pole_unit;
  c.launch_azimuth_rad = in.launch_azimuth_rad;
  c.minor_per_major = static_cast<int>(std::lround(sc.guidance_interval_s / sc.minor_step_s));

  LaunchGuidanceConfig gc;
  gc.pitch_profile = sc.pitch_profile;
  gc.pitch_profile_cutoff_s = sc.pitch_profile_cutoff_s;
  gc.tgo_init_lead_s = sc.tgo_init_lead_s;
  IdealAutopilotParams ip;
  ip.minor_cycle_s = sc.minor_step_s;
  ip.major_cycle_s = sc.guidance_interval_s;
  ConventionalAutopilotParams cp;
  cp.minor_cycle_s = sc.minor_step_s;
  cp.major_cycle_s = sc.guidance_interval_s;
  FlightState s(LaunchGuidance(gc, c.init.targets, c.init.u_q), IdealAutopilot(ip),
                ConventionalAutopilot(ConventionalGainTable{}, cp));
  s.body.position_ft = c.init.r0_p;
  s.body.velocity_fps = c.init.v0_p;
  set_configuration(s, c.vehicle->mated);
  s.mass_slug = c.vehicle->gross_weight_lb() / kG0Fps2;
  s.propellant_slug = c.vehicle->booster_propellant_weight_lb / kG0Fps2;
  s.result.targets = c.init.targets;
  s.result.target_inclination_rad = sc.inclination_rad;
  s.result.launch_azimuth_rad = in.launch_azimuth_rad;
  s.ap.engine_count = s.cfg->engines.count();
  s.env = environment(c, s, s.body);
  // The pad state's thrust and acceleration, for the t = 0 sample.
  const ThrustSum u = unlimited_thrust(s, s.env);
  s.throttle = 1.0;
  s.thrust_accel_fps2 = s.unlimited_thrust_accel_fps2 = u.thrust_total_lbf / s.mass_slug;
  s.accel_g = (u.force_body_lbf + s.env.aero.force_body_lbf).norm() / s.mass_slug / kG0Fps2;
  return s;
}

}  // namespace

struct Simulation::Impl {
  FlightContext context;
  std::optional<FlightState> state;  // nothing when INITIA failed
  SimulationResult failed;           // the result then
  const std::function<void(const Sample&)>* on_sample = nullptr;
  const std::function<void(const Event&)>* on_event = nullptr;
  const bool* keep_samples = nullptr;
  double last_sample_t = -std::numeric_limits<double>::infinity();

  Fun fun() { return Fun(context, *state, on_sample, on_event, *keep_samples, last_sample_t); }

  // A mode auto abort whose time has come and that is not yet decided.
  bool auto_abort_due() const {
    const AbortConfig& a = context.sc.abort;
    return state && !state->finished && a.enabled && a.mode == AbortMode::kAuto &&
           !state->abort_commanded && state->t >= a.time_s - kScheduleToleranceS;
  }
};

Simulation::Simulation(const Vehicle& vehicle, const LaunchScenario& scenario)
    : impl_(std::make_unique<Impl>()) {
  impl_->on_sample = &on_sample;
  impl_->on_event = &on_event;
  impl_->keep_samples = &keep_samples;
  impl_->context.vehicle = &vehicle;
  impl_->context.sc = scenario;
  impl_->state = launch(impl_->context, impl_->failed);
  if (impl_->state) impl_->fun().emit("liftoff");
}

Simulation::Simulation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {
  impl_->on_sample = &on_sample;
  impl_->on_event = &on_event;
  impl_->keep_samples = &keep_samples;
}

Simulation::~Simulation() = default;

std::unique_ptr<Simulation> Simulation::fork(const AbortConfig& abort) const {
  auto copy = std::make_unique<Impl>(*impl_);  // the flight state is a value: a copy is a fork
  copy->context.sc.abort = abort;
  return std::unique_ptr<Simulation>(new Simulation(std::move(copy)));
}

bool Simulation::abort_commanded() const {
  return impl_->state && impl_->state->abort_commanded;
}

bool Simulation::done() const {
  return !impl_->state || impl_->state->finished;
}
double Simulation::time_s() const {
  return impl_->state ? impl_->state->t : 0.0;
}
void Simulation::step_major() {
  if (!impl_->state) return;
  if (impl_->auto_abort_due()) {
    // Decide, then fly the pick as the fixed-mode abort it is (the same flight, bit for bit).
    AbortDecision d = evaluate_abort_modes(impl_->context.sc.abort);
    impl_->context.sc.abort = d.candidates[d.chosen].config;
    impl_->state->abort_decision = std::move(d);
  }
  impl_->fun().major_cycle();
}

AbortDecision Simulation::evaluate_abort_modes(const AbortConfig& request) const {
  AbortDecision d;
  if (!impl_->state) return d;
  const FlightState& s = *impl_->state;
  const Sample here = readout_sample(impl_->context, s);
  const GroundPoint ground{here.lat_rad, here.lon_rad, here.compass_heading_rad};
  const bool due = request.enabled && s.t >= request.time_s - kScheduleToleranceS;
  for (AbortCandidate c : abort_candidates(request, ground)) {
    AbortConfig& cfg = c.config;
    cfg.enabled = true;
    if (!due) cfg.time_s = s.t;  // commanded at the copy's next major cycle
    auto copy = std::make_unique<Impl>(*impl_);
    copy->context.sc.abort = cfg;
    copy->state->result.samples.clear();
    copy->state->abort_decision.reset();
    Simulation sim(std::move(copy));
    sim.keep_samples = false;
    const SimulationResult r = sim.run();
    c.range_to_site_nmi = c.terminal_altitude_ft = std::numeric_limits<double>::quiet_NaN();
    if (r.abort) {
      c.outcome = r.abort->outcome;
      c.outcome_reason = r.abort->outcome_reason;
      c.margin = r.abort->margin;
      c.margins = r.abort->margins;
      if (r.abort->terminal_reached) {
        c.range_to_site_nmi = r.abort->terminal_range_to_site_nmi;
        c.terminal_altitude_ft = r.abort->terminal_altitude_ft;
      }
    } else {
      c.outcome = AbortOutcome::kLoss;
      c.outcome_reason = "the run ended before the abort";
      c.margin = -1;
      c.margins.smallest_first[0] = -1;
      c.margins.count = 1;
    }
    d.candidates.push_back(std::move(c));
  }
  d.chosen = choose_candidate(d.candidates);
  return d;
}

bool Simulation::powered_flight() const {
  if (!impl_->state || impl_->state->finished) return false;
  const FlightState& s = *impl_->state;
  switch (s.phase) {
    case Phase::kBoost:
    case Phase::kStaging:
    case Phase::kOrbiterCoast:
    case Phase::kOrbiterBurn:
    case Phase::kAbortBurn:
      return true;
    case Phase::kOrbitCoast:
    case Phase::kAbortCoast:
      break;
  }
  return false;
}

std::string Simulation::command_abort_now(AbortConfig abort) {
  if (!powered_flight()) return "powered flight has ended";
  FlightState& s = *impl_->state;
  if (s.abort_commanded || (impl_->context.sc.abort.enabled && impl_->auto_abort_due()))
    return "an abort is already commanded";
  if (abort.failure == AbortFailure::kOrbiterEngineOut && s.phase != Phase::kOrbiterBurn)
    return "an orbiter engine can fail only while the orbiter's engines burn";
  abort.enabled = true;
  abort.time_s = s.t;
  impl_->context.sc.abort = std::move(abort);
  return {};
}
const SimulationResult& Simulation::result() const {
  return impl_->state ? impl_->state->result : impl_->failed;
}

SimulationResult Simulation::run() {
  while (!done()) step_major();
  return result();
}

SimulationResult simulate(const Vehicle& vehicle, const LaunchScenario& scenario) {
  Simulation sim(vehicle, scenario);
  return sim.run();
}

}  // namespace lass
