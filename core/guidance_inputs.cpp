#include "core/guidance_inputs.h"

#include <algorithm>
#include <cmath>

#include "core/atmosphere.h"
#include "core/constants.h"
#include "core/sequencing_tolerances.h"

namespace lass {

GuidanceInput launch_guidance_input(const FlightContext& c, const FlightState& s) {
  GuidanceInput gi;
  gi.time_s = s.t;
  gi.r_p_ft = s.body.position_ft;
  gi.v_p_fps = s.body.velocity_fps;
  gi.thrust_accel_fps2 = s.engines_on ? s.unlimited_thrust_accel_fps2 : 0.0;
  gi.accel_limit_fps2 = s.cfg->acceleration_limit_g * kG0Fps2;
  gi.exhaust_velocity_fps = s.cfg->engines.exhaust_velocity_fps();
  gi.engines_on = s.engines_on && s.phase != Phase::kOrbitCoast;
  gi.cg_ft = s.env.mass.cg_ft;
  gi.z_cf_ft = s.z_cf_ft;
  gi.mu_ft3_s2 = c.sc.earth.mu_ft3_s2;
  return gi;
}

AbortGuidanceConfig abort_guidance_config(const FlightContext& c, const FlightState& s) {
  const AbortConfig& a = c.sc.abort;
  AbortGuidanceConfig g;
  g.targeting.earth = c.sc.earth;
  g.targeting.tip = c.init.tip;
  g.targeting.w_ep = c.init.w_ep;
  g.targeting.site.latitude_rad = a.site_lat_rad;
  g.targeting.site.longitude_rad = a.site_lon_rad;
  g.targeting.fit = BurnoutFit{a.fit_a0, a.fit_a1, a.fit_a2};
  g.targeting.target_altitude_ft = a.intermediate_altitude_ft;
  g.abort_time_s = s.t;
  g.open_loop_s = a.open_loop_s;
  g.open_loop_propellant_fraction = a.open_loop_propellant_fraction;
  g.max_radial_fraction = a.max_radial_fraction;
  g.vc_enabled = a.mode == AbortMode::kLaunchSite;
  g.vc_rate_rad_s = a.vc_rate_rad_s;
  g.roll_rad = a.roll_rad;
  g.major_cycle_s = c.sc.guidance_interval_s;
  g.high_q_psf = a.high_q_psf;
  g.max_q_alpha_psf_rad = a.max_q_alpha_psf_rad;
  g.max_q_psf = a.max_q_psf;
  g.min_throttle = c.vehicle->orbiter.engines.min_throttle;
  return g;
}

namespace {

// -rho / (d rho / dh) over the next 1,000 ft (ATMOS3); 0 where the density vanishes.
double density_scale_height_ft(double altitude_ft) {
  constexpr double kStepFt = 1000.0;
  const double r0 = dimensional(atmos3(altitude_ft * kMPerFt)).density_slug_ft3;
  const double r1 = dimensional(atmos3((altitude_ft + kStepFt) * kMPerFt)).density_slug_ft3;
  if (!(r0 > 0.0) || !(r1 > 0.0) || !(r1 < r0)) return 0.0;
  return kStepFt / std::log(r0 / r1);
}

}  // namespace

AbortGuidanceInput abort_guidance_input(const FlightContext& c, const FlightState& s,
                                        bool burning) {
  AbortGuidanceInput ai;
  ai.time_s = s.t;
  ai.r_p_ft = s.body.position_ft;
  ai.v_p_fps = s.body.velocity_fps;
  ai.thrust_accel_fps2 = burning ? s.unlimited_thrust_accel_fps2 : 0.0;
  ai.accel_limit_fps2 = s.cfg->acceleration_limit_g * kG0Fps2;
  ai.exhaust_velocity_fps = s.cfg->engines.exhaust_velocity_fps();
  ai.propellant_dv_fps =
      ai.exhaust_velocity_fps *
      std::log(s.mass_slug / std::max(s.mass_slug - s.propellant_slug, kMinBurnoutMassSlug));
  ai.attitude = s.body.euler;
  ai.cg_ft = s.env.mass.cg_ft;
  ai.z_cf_ft = s.z_cf_ft;
  const AeroOutput& aero = s.env.aero;
  ai.q_psf = aero.q_psf;
  ai.v_air_p_fps = aero.air_velocity_platform_fps;
  if (c.sc.abort.max_q_psf > 0.0 && burning && aero.airspeed_fps > 0.0) {
    const Eigen::Vector3d u = aero.air_velocity_platform_fps / aero.airspeed_fps;
    ai.climb_rate_fps = aero.altitude_rate_fps();
    ai.scale_height_ft = density_scale_height_ft(s.env.altitude_ft);
    ai.drag_accel_fps2 = -(s.env.body_to_platform * aero.force_body_lbf).dot(u) / s.mass_slug;
    ai.gravity_along_fps2 = c.gravity.at(s.body.position_ft).dot(u);
  }
  return ai;
}

PbcConfig pbc_config(const FlightContext& c) {
  PbcConfig pc;
  pc.terminal_velocity_fps = c.sc.abort.terminal_velocity_fps;
  pc.terminal_altitude_ft = c.sc.abort.terminal_altitude_ft;
  pc.bank_rad = 0.0;
  pc.cycle_s = c.sc.guidance_interval_s;
  return pc;
}

PbcInput pbc_input(const FlightState& s, double normal_load_g) {
  PbcInput pi;
  pi.altitude_ft = s.env.altitude_ft;
  pi.r_p_ft = s.body.position_ft;
  pi.v_a_p_fps = s.env.aero.air_velocity_platform_fps;
  pi.alpha_rad = s.env.aero.alpha_rad;
  pi.gamma_r_rad = s.env.aero.flight_path_angle_rel_rad();
  pi.normal_load_g = normal_load_g;
  return pi;
}

}  // namespace lass
