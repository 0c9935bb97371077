#include "core/flight_forces.h"

#include <algorithm>

#include "core/constants.h"
#include "core/earth.h"
#include "core/frames.h"

namespace lass {
namespace {

// Fraction of this step's thrust that brings |V| to the insertion target (1: not yet), with the
// full-thrust step it flew on the way.
double insertion_fraction(const FlightContext& c, const FlightState& s, const BodyLoads& thrust,
                          InsertionTest& insertion, ThrustStep& out) {
  const double dt = c.sc.minor_step_s;
  const double target = s.guidance.targets().target_velocity_fps;  // INITIA's, or abort to orbit's
  RigidBodyState full = s.body;
  SeedIntegrator i1 = s.seed;
  RigidBodyState coast = s.body;
  SeedIntegrator i2 = s.seed;
  integrate(c, s, full, i1, thrust, s.env, dt);
  out.full_step = full;
  out.full_step_seed = i1;
  if (full.velocity_fps.norm() < target) return 1.0;
  BodyLoads none;
  none.moment_ftlbf = thrust.moment_ftlbf;
  integrate(c, s, coast, i2, none, s.env, dt);
  const double v_full = full.velocity_fps.norm(), v_coast = coast.velocity_fps.norm();
  insertion.cutoff_fraction = std::clamp((target - v_coast) / (v_full - v_coast), 0.0, 1.0);
  insertion.velocity_reached = true;
  return insertion.cutoff_fraction;
}

}  // namespace

Environment environment(const FlightContext& c, const FlightState& s, const RigidBodyState& x) {
  Environment en;
  environment(c, s, x, en);
  return en;
}

void environment(const FlightContext& c, const FlightState& s, const RigidBodyState& x,
                 Environment& en) {
  en.altitude_ft = oblate_altitude_ft(c.sc.earth, x.position_ft, c.pole_unit);
  // ATMOS3 from its table, times the sea-level values as AERO forms them (5.5.2).
  const AeroAtmosphereRatios a =
      atmos3_tabulated(en.altitude_ft * kMPerFt, en.atmosphere_layer_hint);
  en.atmosphere.pressure_psf = a.pressure * kSeaLevelPressurePsf;
  en.atmosphere.density_slug_ft3 = a.density * kSeaLevelDensitySlugFt3 * c.sc.density_scale;
  en.atmosphere.speed_of_sound_fps = a.speed_of_sound * kSeaLevelSpeedOfSoundFps;
  en.atmosphere.density_ratio = en.atmosphere.density_slug_ft3 / kSeaLevelDensitySlugFt3;
  en.mass = s.cfg->mass.at(s.mass_slug, en.mass_hint);
  AeroInput ai;
  ai.position_platform_ft = x.position_ft;
  ai.velocity_platform_fps = x.velocity_fps;
  en.euler_trig = euler_trig(x.euler);
  ai.body_from_platform = platform_to_body_from_trig(en.euler_trig);
  ai.earth_rate_platform_rad_s = c.init.w_ep;
  ai.body_rates_rad_s = x.body_rates_rad_s;
  ai.altitude_ft = en.altitude_ft;
  ai.table_hint = &en.aero_hint;
  ai.wind_platform_fps = wind_platform_fps(c.sc.wind, en.altitude_ft, x.position_ft, c.pole_unit);
  aero(ai, en.atmosphere, s.cfg->aero, en.mass, en.aero);
  en.euler = x.euler;
  en.body_to_platform = ai.body_from_platform.transpose();
}

ThrustSum unlimited_thrust(const FlightState& s, const Environment& en) {
  EngineCommand cmd;
  cmd.pitch_gimbal_rad = s.ap.pitch_gimbals();
  cmd.yaw_gimbal_rad = s.ap.yaw_gimbals();
  cmd.throttle = 1.0;
  cmd.engine_factor = engine_factors(s);
  cmd.groups = &s.engine_groups;
  cmd.by_group = s.ap.gimbals_by_group;
  return total_thrust(s.cfg->engines, en.atmosphere.pressure_psf, en.mass.cg_ft, cmd);
}

void integrate(const FlightContext& c, const FlightState& s, RigidBodyState& x,
               SeedIntegrator& integ, const BodyLoads& thrust_loads, const Environment& en,
               double dt) {
  auto loads_at = [&](const Environment& e2) {
    BodyLoads l = thrust_loads;
    l.force_lbf += e2.aero.force_body_lbf;
    l.moment_ftlbf += e2.aero.moment_body_ftlbf;
    return l;
  };
  if (c.sc.integrator == Integrator::kSeed) {
    // EB from the environment when it was evaluated at this attitude (always, in practice);
    // the Euler rates of the derivative only for the integrator's first step.
    const bool at_en = en.evaluated_at(x.euler);
    const RigidBodyDerivative d =
        at_en ? rigid_body_derivative(x, loads_at(en), s.mass_slug, en.mass, c.gravity,
                                      en.body_to_platform, !integ.primed())
              : rigid_body_derivative(x, loads_at(en), s.mass_slug, en.mass, c.gravity);
    integ.step(x, d, dt, at_en ? &en.euler_trig : nullptr);
  } else {
    rk4_step(x, dt, s.mass_slug, en.mass, c.gravity,
             [&](const RigidBodyState& trial) { return loads_at(environment(c, s, trial)); });
  }
}

ThrustStep thrust_step(const FlightContext& c, const FlightState& s, InsertionTest& insertion) {
  ThrustStep out;
  // The aerosurfaces' trim moment, held over the minor cycle as the pseudo-RCS torque is.
  if (!s.engines_on) {
    out.thrust.moment_ftlbf = s.ap.rcs_torque_ftlbf + s.ap.surface_moment_ftlbf;
    return out;
  }
  const double dt = c.sc.minor_step_s;
  const ThrustSum u = unlimited_thrust(s, s.env);
  out.unlimited_thrust_accel_fps2 = u.thrust_total_lbf / s.mass_slug;
  const ThrottleLimit lim =
      thrust_limit_throttle(s.cfg->engines, u.force_body_lbf, s.env.aero.force_body_lbf,
                            s.mass_slug, s.cfg->acceleration_limit_g);
  out.limited = lim.limited;
  // ABGUID's q-limit throttle (abort burn), below the acceleration limit's, above the floor.
  double ept = lim.throttle;
  if (s.phase == Phase::kAbortBurn && s.abort_cmd.throttle < ept)
    ept = std::max(s.abort_cmd.throttle, s.cfg->engines.min_throttle);
  // Burn to depletion inside the step rather than past it.
  const double burn = u.mass_flow_slug_s * ept * dt;
  double fraction = burn > s.propellant_slug ? s.propellant_slug / burn : 1.0;
  BodyLoads& thrust = out.thrust;
  thrust.force_lbf = u.force_body_lbf * ept;
  thrust.moment_ftlbf = u.moment_body_ftlbf * ept;
  double mdot = u.mass_flow_slug_s * ept;
  if (s.engine_out) thrust.moment_ftlbf += s.ap.rcs_torque_ftlbf;  // a lone engine's roll (RCS)
  if (s.phase == Phase::kOrbiterBurn)
    fraction = std::min(fraction, insertion_fraction(c, s, thrust, insertion, out));
  bool tgo_cut = false;
  if (s.phase == Phase::kAbortBurn && s.abort_cutoff_at_s &&
      s.t + dt >= *s.abort_cutoff_at_s - kScheduleToleranceS) {
    // ABGUID's T_GO < 1 s cut-off, at the scheduled time inside this step.
    const double tgo_fraction = std::clamp((*s.abort_cutoff_at_s - s.t) / dt, 0.0, 1.0);
    if (tgo_fraction <= fraction) {
      fraction = tgo_fraction;
      tgo_cut = true;
    }
  }
  out.fraction = fraction;
  thrust.force_lbf *= fraction;
  thrust.moment_ftlbf *= fraction;
  thrust.moment_ftlbf += s.ap.surface_moment_ftlbf;
  out.mass_flow_slug_s = mdot * fraction;
  out.throttle = ept * fraction;
  if (tgo_cut)
    out.cutoff = CutoffCause::kAbortTgo;
  else if (fraction < 1.0)
    out.cutoff = s.phase == Phase::kOrbiterBurn && insertion.velocity_reached
                     ? CutoffCause::kInsertion
                     : CutoffCause::kDepletion;
  return out;
}

}  // namespace lass
