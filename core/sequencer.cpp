#include "core/sequencer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>

#include "core/abort_guidance.h"
#include "core/aero.h"
#include "core/atmosphere.h"
#include "core/autopilot_conventional.h"
#include "core/autopilot_ideal.h"
#include "core/constants.h"
#include "core/eom.h"
#include "core/frames.h"
#include "core/guidance.h"
#include "core/initia.h"
#include "core/post_burnout.h"
#include "core/propulsion.h"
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

OrbitSummary orbit_summary(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double mu,
                           double mean_radius_ft, const Eigen::Vector3d& pole_unit) {
  OrbitSummary o;
  o.radius_ft = r.norm();
  o.altitude_ft = o.radius_ft - mean_radius_ft;
  o.velocity_fps = v.norm();
  o.flight_path_rad = std::asin(std::clamp(r.dot(v) / (o.radius_ft * o.velocity_fps), -1.0, 1.0));
  const Eigen::Vector3d h = r.cross(v);
  const Eigen::Vector3d e_vec = v.cross(h) / mu - r / o.radius_ft;
  o.eccentricity = e_vec.norm();
  o.semi_major_axis_ft = 1.0 / (2.0 / o.radius_ft - o.velocity_fps * o.velocity_fps / mu);
  o.perigee_alt_ft = o.semi_major_axis_ft * (1 - o.eccentricity) - mean_radius_ft;
  o.apogee_alt_ft = o.semi_major_axis_ft * (1 + o.eccentricity) - mean_radius_ft;
  o.inclination_rad = std::acos(std::clamp(h.dot(pole_unit) / h.norm(), -1.0, 1.0));
  return o;
}

namespace {

// The environment and loads of one configuration at one state (AERO + ATMOS3 + FAT).
struct Environment {
  double altitude_ft = 0;
  AtmosphereSample atmosphere;
  AeroOutput aero;
  MassPoint mass;
  // EB = C_bp^T at `euler`, the attitude this environment was evaluated at (AERO's C_bp, reused
  // by EOM at the same state instead of being rebuilt).
  EulerAngles euler;
  Eigen::Matrix3d body_to_platform = Eigen::Matrix3d::Identity();
};

bool same_bits(const EulerAngles& a, const EulerAngles& b) {
  auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  return bits(a.theta_rad) == bits(b.theta_rad) && bits(a.psi_rad) == bits(b.psi_rad) &&
         bits(a.phi_rad) == bits(b.phi_rad);
}

}  // namespace

struct Simulation::Impl {
  const Vehicle& vehicle;
  LaunchScenario sc;
  InitiaResult init;
  GravityField gravity;
  Eigen::Vector3d pole_unit;
  LaunchGuidance guidance;
  IdealAutopilot ideal;
  ConventionalAutopilot conventional;
  SeedIntegrator seed;

  RigidBodyState s;
  double t = 0;
  double mass_slug = 0;
  double propellant_slug = 0;  // of the burning stage
  const Configuration* cfg = nullptr;
  Phase phase = Phase::kBoost;
  bool engines_on = true;
  double z_cf_ft = 0;
  AutopilotOutput ap;
  GuidanceOutput cmd;
  double throttle = 1.0;
  double unlimited_thrust_accel_fps2 = 0;
  double thrust_accel_fps2 = 0;
  double accel_g = 0;
  Environment env;
  double cutoff_t = 0, separation_t = 0, insertion_t = -1;
  bool thrust_limit_seen = false, eguidance_seen = false, finished = false;
  double next_sample_t = 0;
  int minor_per_major = 5;
  SimulationResult result;
  // Abort (5.1, 5.9): ABGUID while powered, PBC after the cut-off.
  std::optional<AbortGuidance> abort_guidance;
  AbortGuidanceOutput abort_cmd;
  PbcOutput pbc_cmd;
  bool abort_commanded = false, closed_loop_seen = false;
  double abort_cutoff_at_s = -1;  // scheduled cut-off time (T_GO < 1 s)
  std::function<void(const Sample&)>* on_sample = nullptr;
  std::function<void(const Event&)>* on_event = nullptr;

  Impl(const Vehicle& v, const LaunchScenario& scenario)
      : vehicle(v),
        sc(scenario),
        guidance(LaunchGuidanceConfig{}, LaunchTargets{}, Eigen::Vector3d::UnitY()),
        ideal(IdealAutopilotParams{}),
        conventional(ConventionalGainTable{}, ConventionalAutopilotParams{}) {}

  void set_configuration(const Configuration& c) {
    cfg = &c;
    z_cf_ft = 0;
    for (const auto& p : c.engines.positions_ft) z_cf_ft += p.z() / c.engines.count();
  }

  void emit(const std::string& kind, const std::string& detail = "") {
    result.events.push_back({t, kind, detail});
    if (on_event && *on_event) (*on_event)(result.events.back());
  }

  void initialise() {
    const EarthModel& e = sc.earth;
    const double lat_c =
        std::atan((1 - e.flattening) * (1 - e.flattening) * std::tan(sc.pad_geodetic_latitude_rad));
    InitiaInput in;
    in.pad_latitude_rad = lat_c;
    in.pad_longitude_rad = sc.pad_longitude_rad;
    in.pad_height_ft = sc.pad_height_ft;
    in.launch_azimuth_rad =
        sc.launch_azimuth_rad ? *sc.launch_azimuth_rad
                              : due_azimuth_for_inclination(lat_c, sc.inclination_rad).value_or(0);
    in.inclination_rad = sc.inclination_rad;
    in.beta_rad = sc.beta_rad;
    in.perigee_altitude_ft = sc.perigee_altitude_ft;
    in.apogee_altitude_ft = sc.apogee_altitude_ft;
    in.perigee_phase_rad = sc.perigee_phase_rad;
    const InitiaOutcome out = initia(in, e);
    if (!out.result) {  // the api layer validates first; this is the last line of defence
      result.status = "failed";
      result.termination_reason = "initia: " + out.error;
      finished = true;
      return;
    }
    init = *out.result;
    pole_unit = init.w_ep.normalized();
    gravity.earth = e;
    gravity.pole_unit = pole_unit;
    LaunchGuidanceConfig gc;
    gc.pitch_profile = sc.pitch_profile;
    gc.pitch_profile_cutoff_s = sc.pitch_profile_cutoff_s;
    gc.tgo_init_lead_s = sc.tgo_init_lead_s;
    guidance = LaunchGuidance(gc, init.targets, init.u_q);
    IdealAutopilotParams ip;
    ip.minor_cycle_s = sc.minor_step_s;
    ip.major_cycle_s = sc.guidance_interval_s;
    ideal = IdealAutopilot(ip);
    ConventionalAutopilotParams cp;
    cp.minor_cycle_s = sc.minor_step_s;
    cp.major_cycle_s = sc.guidance_interval_s;
    conventional = ConventionalAutopilot(ConventionalGainTable{}, cp);
    minor_per_major = static_cast<int>(std::lround(sc.guidance_interval_s / sc.minor_step_s));

    s.position_ft = init.r0_p;
    s.velocity_fps = init.v0_p;
    set_configuration(vehicle.mated);
    mass_slug = vehicle.gross_weight_lb() / kG0Fps2;
    propellant_slug = vehicle.booster_propellant_weight_lb / kG0Fps2;
    result.targets = init.targets;
    result.target_inclination_rad = sc.inclination_rad;
    result.launch_azimuth_rad = in.launch_azimuth_rad;
    ap.engine_count = cfg->engines.count();
    env = environment(s);
    // The pad state's thrust and acceleration, for the t = 0 sample.
    const ThrustSum u = unlimited_thrust(env);
    throttle = 1.0;
    thrust_accel_fps2 = unlimited_thrust_accel_fps2 = u.thrust_total_lbf / mass_slug;
    accel_g = (u.force_body_lbf + env.aero.force_body_lbf).norm() / mass_slug / kG0Fps2;
    emit("liftoff");
  }

  Environment environment(const RigidBodyState& x) const {
    Environment en;
    en.altitude_ft = oblate_altitude_ft(sc.earth, x.position_ft, pole_unit);
    const AtmosphereProperties a = dimensional(atmos3(en.altitude_ft * kMPerFt));
    en.atmosphere.pressure_psf = a.pressure_psf;
    en.atmosphere.density_slug_ft3 = a.density_slug_ft3;
    en.atmosphere.speed_of_sound_fps = a.speed_of_sound_fps;
    en.atmosphere.density_ratio = a.density_slug_ft3 / kSeaLevelDensitySlugFt3;
    en.mass = cfg->mass.at(mass_slug);
    AeroInput ai;
    ai.position_platform_ft = x.position_ft;
    ai.velocity_platform_fps = x.velocity_fps;
    ai.body_from_platform = platform_to_body(x.euler);
    ai.earth_rate_platform_rad_s = init.w_ep;
    ai.body_rates_rad_s = x.body_rates_rad_s;
    ai.altitude_ft = en.altitude_ft;
    en.aero = aero(ai, en.atmosphere, cfg->aero, en.mass);
    en.euler = x.euler;
    en.body_to_platform = ai.body_from_platform.transpose();
    return en;
  }

  // Unlimited thrust of the current configuration with the present gimbals.
  ThrustSum unlimited_thrust(const Environment& en) const {
    EngineCommand c;
    c.pitch_gimbal_rad = ap.pitch_gimbals();
    c.yaw_gimbal_rad = ap.yaw_gimbals();
    c.throttle = 1.0;
    return total_thrust(cfg->engines, en.atmosphere.pressure_psf, en.mass.cg_ft, c);
  }

  // One integration step with the engines at `thrust_scale` of the limited thrust.
  void integrate(RigidBodyState& x, SeedIntegrator& integ, const BodyLoads& thrust_loads,
                 const Environment& en, double dt) const {
    auto loads_at = [&](const Environment& e2) {
      BodyLoads l = thrust_loads;
      l.force_lbf += e2.aero.force_body_lbf;
      l.moment_ftlbf += e2.aero.moment_body_ftlbf;
      return l;
    };
    if (sc.integrator == Integrator::kSeed) {
      // EB from the environment when it was evaluated at this attitude (always, in practice);
      // the Euler rates of the derivative only for the integrator's first step.
      const RigidBodyDerivative d =
          same_bits(x.euler, en.euler)
              ? rigid_body_derivative(x, loads_at(en), mass_slug, en.mass, gravity,
                                      en.body_to_platform, !integ.primed())
              : rigid_body_derivative(x, loads_at(en), mass_slug, en.mass, gravity);
      integ.step(x, d, dt);
    } else {
      rk4_step(x, dt, mass_slug, en.mass, gravity,
               [&](const RigidBodyState& trial) { return loads_at(environment(trial)); });
    }
  }

  void minor_cycle(int pass) {
    const double dt = sc.minor_step_s;
    if (!env_current_) env = environment(s);  // else the autopilot's, of this very state
    env_current_ = false;
    BodyLoads thrust;
    double mdot = 0;
    throttle = 0;
    unlimited_thrust_accel_fps2 = 0;
    insertion_full_valid_ = false;
    if (engines_on) {
      const ThrustSum u = unlimited_thrust(env);
      unlimited_thrust_accel_fps2 = u.thrust_total_lbf / mass_slug;
      const ThrottleLimit lim =
          thrust_limit_throttle(cfg->engines, u.force_body_lbf, env.aero.force_body_lbf, mass_slug,
                                cfg->acceleration_limit_g);
      throttle = lim.throttle;
      if (lim.limited && !thrust_limit_seen && phase == Phase::kBoost) {
        thrust_limit_seen = true;
        emit("thrust_limit_start", "mated vehicle reaches its acceleration limit");
      }
      // Burn to depletion inside the step rather than past it.
      const double burn = u.mass_flow_slug_s * throttle * dt;
      double fraction = burn > propellant_slug ? propellant_slug / burn : 1.0;
      thrust.force_lbf = u.force_body_lbf * throttle;
      thrust.moment_ftlbf = u.moment_body_ftlbf * throttle;
      mdot = u.mass_flow_slug_s * throttle;
      if (phase == Phase::kOrbiterBurn)
        fraction = std::min(fraction, insertion_fraction(thrust, dt));
      if (phase == Phase::kAbortBurn && abort_cutoff_at_s >= 0.0 &&
          t + dt >= abort_cutoff_at_s - 1e-9) {
        // ABGUID's T_GO < 1 s cut-off, at the scheduled time inside this step.
        const double tgo_fraction = std::clamp((abort_cutoff_at_s - t) / dt, 0.0, 1.0);
        if (tgo_fraction <= fraction) {
          fraction = tgo_fraction;
          abort_tgo_cut_ = true;
          engines_off_after_step_ = true;
        }
      }
      throttle_fraction_ = fraction;  // keep just before the scaling below
      thrust.force_lbf *= fraction;
      thrust.moment_ftlbf *= fraction;
      mdot *= fraction;
      throttle *= fraction;
      if (fraction < 1.0) engines_off_after_step_ = true;
    } else {
      thrust.moment_ftlbf = ap.rcs_torque_ftlbf;
    }
    thrust_accel_fps2 = thrust.force_lbf.norm() / mass_slug;
    accel_g = (thrust.force_lbf + env.aero.force_body_lbf).norm() / mass_slug / kG0Fps2;
    if (insertion_full_valid_ && throttle_fraction_ == 1.0) {
      // insertion_fraction already flew this very step at full thrust (thrust scaled by 1).
      s = insertion_full_;
      seed = insertion_full_seed_;
    } else {
      integrate(s, seed, thrust, env, dt);
    }
    mass_slug -= mdot * dt;
    propellant_slug = std::max(0.0, propellant_slug - mdot * dt);
    t = std::round((t + dt) * 1e9) / 1e9;  // keep minor-cycle times exact multiples
    after_step(pass);
  }

  // Fraction of this step's thrust that brings |V| to the insertion target (1: not yet).
  double insertion_fraction(const BodyLoads& thrust, double dt) {
    const double target = init.targets.target_velocity_fps;
    RigidBodyState& full = insertion_full_;
    SeedIntegrator& i1 = insertion_full_seed_;
    full = s;
    i1 = seed;
    RigidBodyState coast = s;
    SeedIntegrator i2 = seed;
    integrate(full, i1, thrust, env, dt);
    insertion_full_valid_ = true;
    if (full.velocity_fps.norm() < target) return 1.0;
    BodyLoads none;
    none.moment_ftlbf = thrust.moment_ftlbf;
    integrate(coast, i2, none, env, dt);
    const double v_full = full.velocity_fps.norm(), v_coast = coast.velocity_fps.norm();
    cutoff_fraction_ = std::clamp((target - v_coast) / (v_full - v_coast), 0.0, 1.0);
    insertion_pending_ = true;
    return cutoff_fraction_;
  }

  void after_step(int pass) {
    if (engines_off_after_step_) {
      engines_off_after_step_ = false;
      engines_on = false;
      if (phase == Phase::kBoost) {
        phase = Phase::kStaging;
        cutoff_t = t;
        emit("booster_cutoff", "booster propellant depleted (M_CO)");
      } else if (phase == Phase::kAbortBurn) {
        phase = Phase::kAbortCoast;
        result.abort->cutoff_t_s = t;
        result.abort->cutoff_reason = abort_tgo_cut_ ? "tgo" : "fuel";
        emit("abort_cutoff", abort_tgo_cut_ ? "T_GO below 1 s" : "orbiter propellant depleted");
      } else if (phase == Phase::kOrbiterBurn) {
        phase = Phase::kOrbitCoast;
        if (insertion_pending_) {
          insertion_t = t;
          record_insertion();
        } else {
          result.status = "failed";
          emit("orbiter_depletion", "orbiter propellant depleted before insertion");
          finish("propellant_depleted");
          return;
        }
      }
    }
    if (phase == Phase::kStaging && t >= cutoff_t + sc.separation_delay_s - 1e-9) {
      phase = Phase::kOrbiterCoast;
      separation_t = t;
      set_configuration(vehicle.orbiter);
      env_current_ = false;
      mass_slug = vehicle.orbiter_gross_weight_lb() / kG0Fps2;
      propellant_slug = vehicle.orbiter_propellant_weight_lb / kG0Fps2;
      seed.reset();
      ideal.reset();
      conventional.reset();
      emit("separation", "orbiter separates (KC11)");
    }
    if (phase == Phase::kOrbiterCoast && t >= separation_t + sc.ignition_delay_s - 1e-9) {
      phase = abort_commanded ? Phase::kAbortBurn : Phase::kOrbiterBurn;
      engines_on = true;
      settle_until_ = t + kSettleS;
      emit("orbiter_ignition", "orbiter engines start (KC12)");
    }
    run_autopilot(pass);
    track_peaks();
    if (phase == Phase::kAbortCoast) check_terminal_energy();
    if (t >= next_sample_t - 1e-9) {
      record_sample();
      next_sample_t += sc.sample_interval_s;
    }
    check_termination();
  }

  void run_autopilot(int pass) {
    env = environment(s);
    env_current_ = true;
    // ATENG at this pressure: total_thrust's thrust_per_engine_lbf at EPT = 1 (x * 1.0 == x),
    // without summing the engines' forces and moments, which are not needed here.
    const double per_engine_lbf =
        engines_on ? engine_thrust_lbf(cfg->engines, env.atmosphere.pressure_psf) : 0.0;
    std::array<double, kMaxEngines> per_engine{};
    const int n = cfg->engines.count();
    for (int i = 0; i < n; ++i) per_engine[static_cast<std::size_t>(i)] = per_engine_lbf * throttle;
    AutopilotInput in;
    in.pass = pass;
    in.time_s = t;
    in.attitude = s.euler;
    in.command = cmd.attitude;
    in.body_rates_rad_s = s.body_rates_rad_s;
    in.mass = env.mass;
    in.thrust_per_engine_lbf =
        std::span<const double>(per_engine.data(), static_cast<std::size_t>(n));
    in.engines_on = engines_on;
    in.separated = phase != Phase::kBoost && phase != Phase::kStaging;
    in.pressure_psf = env.atmosphere.pressure_psf;
    const bool use_conventional = sc.autopilot == AutopilotKind::kConventional && engines_on;
    ap = use_conventional ? conventional.step(*cfg, in) : ideal.step(*cfg, in);
  }

  void track_peaks() {
    if (abort_commanded) {
      AbortSummary& a = *result.abort;
      if (phase == Phase::kAbortCoast)
        a.max_normal_load_g = std::max(a.max_normal_load_g, std::abs(normal_load_g()));
      a.max_q_psf = std::max(a.max_q_psf, env.aero.q_psf);
      a.max_accel_g = std::max(a.max_accel_g, accel_g);
      if (env.aero.q_psf > 1.0)
        a.max_alpha_rad = std::max(a.max_alpha_rad, std::abs(env.aero.alpha_rad));
      a.max_heating_btu_ft2_s = std::max(a.max_heating_btu_ft2_s, env.aero.heating_btu_ft2_s);
    }
    Peaks& pk = result.peaks;
    if (env.aero.q_psf > pk.max_q_psf) {
      pk.max_q_psf = env.aero.q_psf;
      pk.max_q_t_s = t;
    }
    pk.max_accel_g = std::max(pk.max_accel_g, accel_g);
    if (phase == Phase::kBoost) pk.max_accel_mated_g = std::max(pk.max_accel_mated_g, accel_g);
    if (phase == Phase::kOrbiterBurn || phase == Phase::kOrbitCoast)
      pk.max_accel_orbiter_g = std::max(pk.max_accel_orbiter_g, accel_g);
    if (env.aero.q_psf > 1.0)
      pk.max_alpha_rad = std::max(pk.max_alpha_rad, std::abs(env.aero.alpha_rad));
    pk.max_heating_btu_ft2_s = std::max(pk.max_heating_btu_ft2_s, env.aero.heating_btu_ft2_s);
    // Attitude errors under E-guidance, powered flight: the peak of the transients that follow a
    // commanded step (the switch at GTPPCO, orbiter ignition), and the largest error once the
    // autopilot has settled (kSettleS after each step).
    if (eguidance_seen && engines_on) {
      const double err = ap.attitude_error_rad.cwiseAbs().maxCoeff();
      pk.max_attitude_error_transient_rad = std::max(pk.max_attitude_error_transient_rad, err);
      if (t >= settle_until_)
        pk.max_attitude_error_after_eguidance_rad =
            std::max(pk.max_attitude_error_after_eguidance_rad, err);
    }
  }

  double range_from_pad_nmi() const {
    const Eigen::Vector3d pad_f = init.tip.transpose() * init.r0_p;
    const Eigen::Vector3d pad_now = earth_fixed_to_inertial(sc.earth.rotation_rad_s, t) * pad_f;
    const Eigen::Vector3d r_f = init.tip.transpose() * s.position_ft;
    return central_angle(pad_now, r_f) * sc.earth.mean_radius_ft / kFtPerNmi;
  }

  void record_sample() {
    Sample x;
    x.t_s = t;
    x.phase = phase;
    const AeroOutput& a = env.aero;
    x.altitude_ft = env.altitude_ft;
    x.altitude_rate_fps = a.altitude_rate_fps;
    x.inertial_velocity_fps = s.velocity_fps.norm();
    x.relative_velocity_fps = a.airspeed_fps;
    x.inertial_flight_path_rad = a.flight_path_angle_rad();
    x.relative_flight_path_rad = a.flight_path_angle_rel_rad();
    const GeocentricPosition g =
        geocentric_from_inertial(init.tip.transpose() * s.position_ft, sc.earth.rotation_rad_s, t);
    x.lat_rad = g.latitude_rad;
    x.lon_rad = g.longitude_rad;
    x.mach = a.mach;
    x.q_psf = a.q_psf;
    x.alpha_rad = a.alpha_rad;
    x.beta_rad = a.beta_rad;
    x.accel_g = accel_g;
    x.thrust_accel_g = thrust_accel_fps2 / kG0Fps2;
    x.throttle = throttle;
    x.weight_lb = mass_slug * kG0Fps2;
    x.fuel_remaining_lb = propellant_slug * kG0Fps2;
    x.theta_rad = s.euler.theta_rad;
    x.psi_rad = s.euler.psi_rad;
    x.phi_rad = s.euler.phi_rad;
    x.theta_cmd_rad = cmd.attitude.theta_rad;
    x.psi_cmd_rad = cmd.attitude.psi_rad;
    x.phi_cmd_rad = cmd.attitude.phi_rad;
    x.roll_error_rad = ap.attitude_error_rad.x();
    x.pitch_error_rad = ap.attitude_error_rad.y();
    x.yaw_error_rad = ap.attitude_error_rad.z();
    x.p_rad_s = s.body_rates_rad_s.x();
    x.q_rad_s = s.body_rates_rad_s.y();
    x.r_rad_s = s.body_rates_rad_s.z();
    x.pitch_gimbal_rad = ap.engine_count > 0 ? ap.pitch_gimbal_rad[0] : 0.0;
    x.yaw_gimbal_rad = ap.engine_count > 0 ? ap.yaw_gimbal_rad[0] : 0.0;
    x.tgo_s = cmd.t_go_s;
    x.heating_btu_ft2_s = a.heating_btu_ft2_s;
    x.range_from_pad_nmi = range_from_pad_nmi();
    x.range_to_site_nmi = range_to_site_nmi();
    const DisplayAngles d = display_angles(s.position_ft, a.air_velocity_platform_fps, init.w_ep,
                                           platform_to_body(s.euler), site_platform(),
                                           a.flight_path_angle_rel_rad(), a.beta_rad);
    x.compass_heading_rad = d.compass_heading_rad;
    x.range_heading_rad = d.range_heading_rad;
    x.bank_rad = d.bank_rad;
    x.pitch_lv_rad = d.attitude_lv.pitch_rad;
    x.yaw_lv_rad =
        d.attitude_lv.yaw_rad < 0 ? d.attitude_lv.yaw_rad + 2 * kPi : d.attitude_lv.yaw_rad;
    x.roll_lv_rad = d.attitude_lv.roll_rad;
    x.aero_fx_lbf = a.force_body_lbf.x();
    x.aero_fy_lbf = a.force_body_lbf.y();
    x.aero_fz_lbf = a.force_body_lbf.z();
    x.aero_mx_ftlbf = a.moment_body_ftlbf.x();
    x.aero_my_ftlbf = a.moment_body_ftlbf.y();
    x.aero_mz_ftlbf = a.moment_body_ftlbf.z();
    x.pitch_gimbal_2_rad = ap.engine_count > 1 ? ap.pitch_gimbal_rad[1] : 0.0;
    x.yaw_gimbal_2_rad = ap.engine_count > 1 ? ap.yaw_gimbal_rad[1] : 0.0;
    if (abort_commanded) {
      x.guidance_mode = phase == Phase::kAbortCoast                        ? "post_burnout"
                        : abort_cmd.mode == AbortGuidanceMode::kClosedLoop ? "abort_closed_loop"
                                                                           : "abort_open_loop";
      x.tag_r_fps2 = abort_cmd.tag_fps2.x();
      x.tag_y_fps2 = abort_cmd.tag_fps2.y();
      x.tag_z_fps2 = abort_cmd.tag_fps2.z();
      x.vg_fps = abort_cmd.tdvg_fps.norm();
    } else {
      x.guidance_mode = to_string(cmd.mode);
      const Eigen::Matrix3d plumb = platform_to_plumbline(s.position_ft, init.u_q);
      const Eigen::Vector3d tag = plumb * cmd.a_dp_fps2;
      x.tag_r_fps2 = tag.x();
      x.tag_y_fps2 = tag.y();
      x.tag_z_fps2 = tag.z();
      x.vg_fps = cmd.v_g_fps.norm();
    }
    result.samples.push_back(x);
    if (on_sample && *on_sample) (*on_sample)(x);
  }

  void record_insertion() {
    InsertionSummary ins;
    ins.t_s = t - (1.0 - cutoff_fraction_) * sc.minor_step_s;
    ins.r_eci_ft = init.tip.transpose() * s.position_ft;
    ins.v_eci_fps = init.tip.transpose() * s.velocity_fps;
    ins.orbit = orbit_summary(s.position_ft, s.velocity_fps, sc.earth.mu_ft3_s2,
                              sc.earth.mean_radius_ft, pole_unit);
    ins.propellant_remaining_lb = propellant_slug * kG0Fps2;
    ins.velocity_error_fps = s.velocity_fps.norm() - init.targets.target_velocity_fps;
    result.insertion = ins;
    const double t_now = t;
    t = ins.t_s;
    emit("insertion", "orbiter engine cut-off on the velocity test of 5.1");
    t = t_now;
  }

  void check_termination() {
    if (finished) return;
    if (!s.position_ft.allFinite() || !s.velocity_fps.allFinite() ||
        !s.body_rates_rad_s.allFinite() || !std::isfinite(env.altitude_ft)) {
      result.status = "failed";
      finish("non_finite_state");
    } else if (t > 5.0 && env.altitude_ft < 0.0) {
      result.status = "failed";
      finish("ground_impact");
    } else if (insertion_t >= 0 && t >= insertion_t + sc.post_insertion_coast_s - 1e-9) {
      finish("coast_complete");
    } else if (t >= sc.max_time_s - 1e-9) {
      result.status = "failed";
      finish("time_limit");
    } else if (lost_control()) {
      result.status = "failed";
      finish("loss_of_control");
    }
  }

  // PBC's energy test (5.9.3), each minor cycle: the airspeed has fallen to the energy-equivalent
  // velocity of the terminal state at the present altitude.
  void check_terminal_energy() {
    const double v_eq = energy_equivalent_velocity(env.altitude_ft, sc.abort.terminal_velocity_fps,
                                                   sc.abort.terminal_altitude_ft, kG0Fps2);
    if (!(env.aero.airspeed_fps <= v_eq) || finished) return;  // NaN-safe
    AbortSummary& a = *result.abort;
    a.terminal_reached = true;
    a.terminal_t_s = t;
    a.terminal_altitude_ft = env.altitude_ft;
    a.terminal_relative_velocity_fps = env.aero.airspeed_fps;
    const GeocentricPosition g =
        geocentric_from_inertial(init.tip.transpose() * s.position_ft, sc.earth.rotation_rad_s, t);
    a.terminal_lat_rad = g.latitude_rad;
    a.terminal_lon_rad = g.longitude_rad;
    a.terminal_range_to_site_nmi = range_to_site_nmi();
    emit("terminal_energy_state", "airspeed at the energy-equivalent velocity (PBC)");
    finish("terminal_energy_state");
  }

  // Outcome of an abort (study objective 2.2 d): success, miss (reached a terminal state but not
  // within the criteria) or loss (never reached one: impact, loss of control, over-load, ...).
  void judge_abort(const std::string& reason) {
    AbortSummary& a = *result.abort;
    const AbortConfig& c = sc.abort;
    if (!a.terminal_reached) {
      a.outcome = "loss";
      a.outcome_reason = reason == "ground_impact"      ? "ground impact before the terminal state"
                         : reason == "loss_of_control"  ? "loss of control"
                         : reason == "time_limit"       ? "no terminal state within the time limit"
                         : reason == "non_finite_state" ? "the state diverged (non-finite)"
                                                        : reason;
    } else if (a.max_normal_load_g > c.load_limit_g) {
      a.outcome = "loss";
      a.outcome_reason = "normal load factor " + fmt1(a.max_normal_load_g) + " g above the limit";
    } else if (a.terminal_range_to_site_nmi > c.max_range_nmi) {
      a.outcome = "miss";
      a.outcome_reason =
          "terminal state " + fmt1(a.terminal_range_to_site_nmi) + " nmi from the site";
    } else if (a.terminal_altitude_ft < c.min_altitude_ft ||
               a.terminal_altitude_ft > c.max_altitude_ft) {
      a.outcome = "miss";
      a.outcome_reason =
          "terminal altitude " + fmt1(a.terminal_altitude_ft) + " ft outside the window";
    } else {
      a.outcome = "success";
      a.outcome_reason = "terminal state over the site within the window";
    }
  }

  static std::string fmt1(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    return buf;
  }

  double range_to_site_nmi() const {
    const Eigen::Vector3d site = site_platform();
    return central_angle(site, s.position_ft) * sc.earth.mean_radius_ft / kFtPerNmi;
  }

  Eigen::Vector3d site_platform() const {
    GeocentricPosition site;
    site.latitude_rad = sc.abort.site_lat_rad;
    site.longitude_rad = sc.abort.site_lon_rad;
    site.radius_ft = sc.earth.mean_radius_ft;
    return init.tip * inertial_from_geocentric(site, sc.earth.rotation_rad_s, t);
  }

  // Loss of control: the attitude error stays beyond the limit for longer than the persistence
  // time (a commanded manoeuvre at the 3 deg/s rate limit passes; a divergence does not).
  bool lost_control() {
    // A tumble: body rates far beyond anything the autopilot commands (3 deg/s) for 2 s.
    constexpr double kTumbleRateRadS = 20.0 * kDegToRad;
    if (s.body_rates_rad_s.norm() > kTumbleRateRadS) {
      if (tumbling_since_ < 0) tumbling_since_ = t;
      if (t - tumbling_since_ > 2.0) return true;
    } else {
      tumbling_since_ = -1;
    }
    // Beyond the limit and not closing: a commanded manoeuvre at the autopilot's 3 deg/s rate
    // limit (a 180 deg roll takes a minute) keeps reducing the error and is not a loss; an error
    // that has not fallen by kMinProgressRad over the persistence time is.
    constexpr double kMinProgressRad = 10.0 * kDegToRad;
    const double err = ap.attitude_error_rad.cwiseAbs().maxCoeff();
    if (err <= sc.loss_of_control_error_rad) {
      beyond_since_ = -1;
      return false;
    }
    if (beyond_since_ < 0) {
      beyond_since_ = t;
      beyond_error_ = err;
    }
    beyond_error_ = std::max(beyond_error_, err);  // the window's peak
    if (t - beyond_since_ <= sc.loss_of_control_persist_s) return false;
    if (err < beyond_error_ - kMinProgressRad) {  // closing from the peak: restart the window
      beyond_since_ = t;
      beyond_error_ = err;
      return false;
    }
    return true;
  }

  void finish(const std::string& reason) {
    if (finished) return;
    finished = true;
    result.termination_reason = reason;
    result.end_t_s = t;
    if (result.samples.empty() || result.samples.back().t_s < t) record_sample();
    if (result.abort) {
      judge_abort(reason);
      result.status =
          "completed";  // an abort run that ran to its end completed, whatever the outcome
    }
    emit("end", reason);
  }

  // 5.1: at ABTT the abort is commanded. Before separation the booster engines are shut off and
  // the normal separation sequence follows; after separation no second shutdown is attempted.
  void command_abort() {
    const AbortConfig& a = sc.abort;
    abort_commanded = true;
    result.abort = AbortSummary{};
    result.abort->commanded_t_s = t;
    emit("abort_commanded",
         a.mode == AbortMode::kLaunchSite ? "abort to the launch site" : "abort downrange");
    AbortGuidanceConfig c;
    c.targeting.earth = sc.earth;
    c.targeting.tip = init.tip;
    c.targeting.w_ep = init.w_ep;
    c.targeting.site.latitude_rad = a.site_lat_rad;
    c.targeting.site.longitude_rad = a.site_lon_rad;
    c.targeting.fit = BurnoutFit{a.fit_a0, a.fit_a1, a.fit_a2};
    c.targeting.target_altitude_ft = a.intermediate_altitude_ft;
    c.abort_time_s = t;
    c.open_loop_s = a.open_loop_s;
    c.open_loop_propellant_fraction = a.open_loop_propellant_fraction;
    c.max_radial_fraction = a.max_radial_fraction;
    c.vc_enabled = a.mode == AbortMode::kLaunchSite;
    c.vc_rate_rad_s = a.vc_rate_rad_s;
    c.roll_rad = a.roll_rad;
    c.major_cycle_s = sc.guidance_interval_s;
    abort_guidance.emplace(c);
    if (phase == Phase::kBoost) {
      engines_on = false;
      phase = Phase::kStaging;
      cutoff_t = t;
      emit("booster_cutoff", "booster engines shut off by the abort");
    } else if (phase == Phase::kOrbiterBurn) {
      phase = Phase::kAbortBurn;
    }
  }

  // ABGUID while the orbiter burns (attitude held before ignition), PBC after the cut-off.
  void abort_major_cycle() {
    if (phase == Phase::kAbortCoast) {
      PbcConfig pc;
      pc.terminal_velocity_fps = sc.abort.terminal_velocity_fps;
      pc.terminal_altitude_ft = sc.abort.terminal_altitude_ft;
      pc.bank_rad = 0.0;
      pc.cycle_s = sc.guidance_interval_s;
      PbcInput pi;
      pi.altitude_ft = env.altitude_ft;
      pi.r_p_ft = s.position_ft;
      pi.v_a_p_fps = env.aero.air_velocity_platform_fps;
      pi.alpha_rad = env.aero.alpha_rad;
      pi.gamma_r_rad = env.aero.flight_path_angle_rel_rad();
      pi.normal_load_g = normal_load_g();
      pbc_cmd = post_burnout_control(pc, pi);
      cmd.attitude = pbc_cmd.attitude;
      cmd.t_go_s = 0;
      return;
    }
    AbortGuidanceInput ai;
    ai.time_s = t;
    ai.r_p_ft = s.position_ft;
    ai.v_p_fps = s.velocity_fps;
    const bool burning = engines_on && phase == Phase::kAbortBurn;
    ai.thrust_accel_fps2 = burning ? unlimited_thrust_accel_fps2 : 0.0;
    ai.accel_limit_fps2 = cfg->acceleration_limit_g * kG0Fps2;
    ai.exhaust_velocity_fps = cfg->engines.exhaust_velocity_fps();
    ai.propellant_dv_fps =
        ai.exhaust_velocity_fps * std::log(mass_slug / std::max(mass_slug - propellant_slug, 1e-9));
    ai.attitude = s.euler;
    ai.cg_ft = env.mass.cg_ft;
    ai.z_cf_ft = z_cf_ft;
    abort_cmd = abort_guidance->update(ai);
    cmd.attitude = abort_cmd.attitude;
    cmd.t_go_s = abort_cmd.t_go_s;
    if (burning && abort_cmd.mode == AbortGuidanceMode::kClosedLoop && !closed_loop_seen) {
      closed_loop_seen = true;
      emit("closed_loop_start", "ABGUID closed-loop explicit guidance");
    }
    if (burning && abort_cmd.cutoff_requested && abort_cutoff_at_s < 0)
      abort_cutoff_at_s = t + std::max(0.0, abort_cmd.t_go_s);  // cut inside the cycle
  }

  double normal_load_g() const { return -env.aero.force_body_lbf.z() / (mass_slug * kG0Fps2); }

  void major_cycle() {
    if (finished) return;
    if (sc.abort.enabled && !abort_commanded && t >= sc.abort.time_s - 1e-9) command_abort();
    if (abort_commanded) {
      if (engines_on && unlimited_thrust_accel_fps2 == 0)
        unlimited_thrust_accel_fps2 = unlimited_thrust(env).thrust_total_lbf / mass_slug;
      abort_major_cycle();
      if (t == 0.0) record_sample(), next_sample_t = sc.sample_interval_s;
      for (int pass = 1; pass <= minor_per_major && !finished; ++pass) minor_cycle(pass);
      return;
    }
    GuidanceInput gi;
    gi.time_s = t;
    gi.r_p_ft = s.position_ft;
    gi.v_p_fps = s.velocity_fps;
    if (engines_on && unlimited_thrust_accel_fps2 == 0)
      unlimited_thrust_accel_fps2 = unlimited_thrust(env).thrust_total_lbf / mass_slug;
    gi.thrust_accel_fps2 = engines_on ? unlimited_thrust_accel_fps2 : 0.0;
    gi.accel_limit_fps2 = cfg->acceleration_limit_g * kG0Fps2;
    gi.exhaust_velocity_fps = cfg->engines.exhaust_velocity_fps();
    gi.engines_on = engines_on && phase != Phase::kOrbitCoast;
    gi.cg_ft = env.mass.cg_ft;
    gi.z_cf_ft = z_cf_ft;
    gi.mu_ft3_s2 = sc.earth.mu_ft3_s2;
    const GuidanceMode before = cmd.mode;
    cmd = guidance.update(gi);
    if (before == GuidanceMode::kPitchProfile && cmd.mode != GuidanceMode::kPitchProfile &&
        !eguidance_seen) {
      eguidance_seen = true;
      settle_until_ = t + kSettleS;
      emit("pitch_profile_cutoff", "E-guidance takes over (GTPPCO)");
    }
    if (t == 0.0) record_sample(), next_sample_t = sc.sample_interval_s;
    for (int pass = 1; pass <= minor_per_major && !finished; ++pass) minor_cycle(pass);
  }

  static constexpr double kSettleS = 15.0;
  double settle_until_ = 0;
  double beyond_since_ = -1, beyond_error_ = 0, tumbling_since_ = -1;
  bool abort_tgo_cut_ = false;
  bool env_current_ = false;  // env holds the present state's environment
  bool engines_off_after_step_ = false;
  bool insertion_pending_ = false;
  double cutoff_fraction_ = 1.0;
  // insertion_fraction's full-thrust step of this minor cycle, taken as the step itself when the
  // thrust is not cut (fraction 1): the same integration, not flown twice.
  RigidBodyState insertion_full_;
  SeedIntegrator insertion_full_seed_;
  bool insertion_full_valid_ = false;
  double throttle_fraction_ = 1.0;  // this minor cycle's cut-off fraction of the thrust
};

Simulation::Simulation(const Vehicle& vehicle, const LaunchScenario& scenario)
    : impl_(std::make_unique<Impl>(vehicle, scenario)) {
  impl_->on_sample = &on_sample;
  impl_->on_event = &on_event;
  impl_->initialise();
}

Simulation::Simulation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {
  impl_->on_sample = &on_sample;
  impl_->on_event = &on_event;
}

Simulation::~Simulation() = default;

std::unique_ptr<Simulation> Simulation::fork(const AbortConfig& abort) const {
  auto copy = std::make_unique<Impl>(*impl_);
  copy->sc.abort = abort;
  return std::unique_ptr<Simulation>(new Simulation(std::move(copy)));
}

bool Simulation::abort_commanded() const {
  return impl_->abort_commanded;
}

bool Simulation::done() const {
  return impl_->finished;
}
double Simulation::time_s() const {
  return impl_->t;
}
void Simulation::step_major() {
  impl_->major_cycle();
}
const SimulationResult& Simulation::result() const {
  return impl_->result;
}

SimulationResult Simulation::run() {
  while (!done()) step_major();
  return impl_->result;
}

SimulationResult simulate(const Vehicle& vehicle, const LaunchScenario& scenario) {
  Simulation sim(vehicle, scenario);
  return sim.run();
}

}  // namespace lass
