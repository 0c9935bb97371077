#include "core/readout.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/abort_targeting.h"
#include "core/constants.h"
#include "core/earth.h"
#include "core/monitors.h"
#include "core/post_burnout.h"

namespace lass {

DisplayAngles display_angles(const Eigen::Vector3d& r_p, const Eigen::Vector3d& v_a,
                             const Eigen::Vector3d& w_ep, const Eigen::Matrix3d& c_bp,
                             const Eigen::Vector3d& site_p, double gamma_r, double beta) {
  DisplayAngles d;
  const Eigen::Vector3d l1 = r_p.normalized();
  const Eigen::Vector3d east = east_unit(w_ep, r_p);
  const Eigen::Vector3d north = l1.cross(east);
  // Compass heading of the air-relative velocity: the seed's acos(L2 . U_E) with the Q test is
  // the azimuth of the horizontal velocity; atan2 of its east and north parts gives the same.
  const Eigen::Vector3d vh = v_a - v_a.dot(l1) * l1;
  if (vh.norm() > 1e-6) {
    double h = std::atan2(vh.dot(east), vh.dot(north));
    if (h < 0) h += 2 * kPi;
    d.compass_heading_rad = h;
    // Range-heading angle: from the velocity's horizontal direction (L3) to the site's, positive
    // toward L2 = unit(V_A x L1), the right of the track (5.10.1).
    const Eigen::Vector3d l2 = v_a.cross(l1).normalized();
    const Eigen::Vector3d l3 = l1.cross(l2);
    const Eigen::Vector3d dr = site_p - r_p;
    d.range_heading_rad = std::atan2(dr.dot(l2), dr.dot(l3));
  }
  const Eigen::Matrix3d body_to_platform = c_bp.transpose();
  d.bank_rad = bank_angle(body_to_platform.col(1), r_p, gamma_r, beta);  // 5.10.1 = 5.9.3
  // Flight attitudes: 3-2-1 relative to the geocentric local vertical (north, east, down).
  Eigen::Matrix3d lv;
  lv.row(0) = north.transpose();
  lv.row(1) = east.transpose();
  lv.row(2) = (-l1).transpose();
  d.attitude_lv = yaw_pitch_roll_from_local_to_body(c_bp * lv.transpose());
  return d;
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

Eigen::Vector3d site_platform(const FlightContext& c, double t_s) {
  GeocentricPosition site;
  site.latitude_rad = c.sc.abort.site_lat_rad;
  site.longitude_rad = c.sc.abort.site_lon_rad;
  site.radius_ft = c.sc.earth.mean_radius_ft;
  return c.init.tip * inertial_from_geocentric(site, c.sc.earth.rotation_rad_s, t_s);
}

namespace {

// The great-circle distance between the directions of a and b on the mean sphere.
double surface_range_nmi(const FlightContext& c, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b) {
  return central_angle(a, b) * c.sc.earth.mean_radius_ft / kFtPerNmi;
}

}  // namespace

double range_to_site_nmi(const FlightContext& c, const FlightState& s) {
  return surface_range_nmi(c, site_platform(c, s.t), s.body.position_ft);
}

double range_from_pad_nmi(const FlightContext& c, const FlightState& s) {
  const Eigen::Vector3d pad_f = c.init.tip.transpose() * c.init.r0_p;
  const Eigen::Vector3d pad_now = earth_fixed_to_inertial(c.sc.earth.rotation_rad_s, s.t) * pad_f;
  const Eigen::Vector3d r_f = c.init.tip.transpose() * s.body.position_ft;
  return surface_range_nmi(c, pad_now, r_f);
}

Sample readout_sample(const FlightContext& c, const FlightState& s) {
  Sample x;
  x.t_s = s.t;
  x.phase = s.phase;
  const AeroOutput& a = s.env.aero;
  x.altitude_ft = s.env.altitude_ft;
  const ThrustPlaneRates rates = a.thrust_plane_rates();
  x.altitude_rate_fps = rates.altitude_fps;
  x.inertial_velocity_fps = s.body.velocity_fps.norm();
  x.relative_velocity_fps = a.airspeed_fps;
  x.inertial_flight_path_rad = rates.flight_path_angle_rad();
  x.relative_flight_path_rad = rates.flight_path_angle_rel_rad();
  const GeocentricPosition g = geocentric_from_inertial(c.init.tip.transpose() * s.body.position_ft,
                                                        c.sc.earth.rotation_rad_s, s.t);
  x.lat_rad = g.latitude_rad;
  x.lon_rad = g.longitude_rad;
  x.mach = a.mach;
  x.q_psf = a.q_psf;
  x.alpha_rad = a.alpha_rad;
  x.beta_rad = a.beta_rad;
  x.total_alpha_rad = total_angle_of_attack(a);
  x.accel_g = s.accel_g;
  x.thrust_accel_g = s.thrust_accel_fps2 / kG0Fps2;
  x.throttle = s.throttle;
  x.weight_lb = s.mass_slug * kG0Fps2;
  x.fuel_remaining_lb = s.propellant_slug * kG0Fps2;
  x.theta_rad = s.body.euler.theta_rad;
  x.psi_rad = s.body.euler.psi_rad;
  x.phi_rad = s.body.euler.phi_rad;
  x.theta_cmd_rad = s.cmd.attitude.theta_rad;
  x.psi_cmd_rad = s.cmd.attitude.psi_rad;
  x.phi_cmd_rad = s.cmd.attitude.phi_rad;
  x.roll_error_rad = s.ap.attitude_error_rad.x();
  x.pitch_error_rad = s.ap.attitude_error_rad.y();
  x.yaw_error_rad = s.ap.attitude_error_rad.z();
  x.p_rad_s = s.body.body_rates_rad_s.x();
  x.q_rad_s = s.body.body_rates_rad_s.y();
  x.r_rad_s = s.body.body_rates_rad_s.z();
  x.pitch_gimbal_rad = s.ap.engine_count > 0 ? s.ap.pitch_gimbal_rad[0] : 0.0;
  x.yaw_gimbal_rad = s.ap.engine_count > 0 ? s.ap.yaw_gimbal_rad[0] : 0.0;
  x.tgo_s = s.cmd.t_go_s;
  x.heating_btu_ft2_s = a.heating_btu_ft2_s();
  x.range_from_pad_nmi = range_from_pad_nmi(c, s);
  const Eigen::Vector3d site = site_platform(c, s.t);  // once: the range and the heading
  x.range_to_site_nmi = surface_range_nmi(c, site, s.body.position_ft);
  // C_bp: AERO's, of this very attitude (always, in practice), else built anew; the same bits.
  const Eigen::Matrix3d c_bp = s.env.evaluated_at(s.body.euler)
                                   ? Eigen::Matrix3d(s.env.body_to_platform.transpose())
                                   : platform_to_body(s.body.euler);
  const DisplayAngles d =
      display_angles(s.body.position_ft, a.air_velocity_platform_fps, c.init.w_ep, c_bp, site,
                     x.relative_flight_path_rad, a.beta_rad);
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
  x.pitch_gimbal_2_rad = s.ap.engine_count > 1 ? s.ap.pitch_gimbal_rad[1] : 0.0;
  x.yaw_gimbal_2_rad = s.ap.engine_count > 1 ? s.ap.yaw_gimbal_rad[1] : 0.0;
  x.surface_my_ftlbf = s.ap.surface_moment_ftlbf.y();
  x.trim_saturated = s.ap.trim_saturated[0] || s.ap.trim_saturated[1] || s.ap.trim_saturated[2];
  if (s.abort_guidance) {  // ABGUID and PBC (an abort to orbit flies GUIDAN)
    x.guidance_mode = s.phase == Phase::kAbortCoast                        ? "post_burnout"
                      : s.abort_cmd.mode == AbortGuidanceMode::kClosedLoop ? "abort_closed_loop"
                                                                           : "abort_open_loop";
    x.tag_r_fps2 = s.abort_cmd.tag_fps2.x();
    x.tag_y_fps2 = s.abort_cmd.tag_fps2.y();
    x.tag_z_fps2 = s.abort_cmd.tag_fps2.z();
    x.vg_fps = s.abort_cmd.tdvg_fps.norm();
  } else {
    x.guidance_mode = to_string(s.cmd.mode);
    const Eigen::Matrix3d plumb = platform_to_plumbline(s.body.position_ft, c.init.u_q);
    const Eigen::Vector3d tag = plumb * s.cmd.a_dp_fps2;
    x.tag_r_fps2 = tag.x();
    x.tag_y_fps2 = tag.y();
    x.tag_z_fps2 = tag.z();
    x.vg_fps = s.cmd.v_g_fps.norm();
  }
  return x;
}

}  // namespace lass
