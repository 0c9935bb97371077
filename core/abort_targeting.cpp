// TARGET (5.9.2): abort targeting and the Figure 22 curve fit.

#include "core/abort_targeting.h"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/frames.h"
#include "core/guidance.h"

namespace lass {

double BurnoutFit::peak_theta_rad() const {
  return a2 < 0.0 ? -a1 / (2.0 * a2) : std::numeric_limits<double>::infinity();
}

double burnout_velocity_unit_fps(const EarthModel& earth, double burnout_altitude_ft) {
  // 5.9.2 prints V_BO(ft/s) = V_BO [g (R_E + H_BO)]^1/2. With g = mu / (R_E + H_BO)^2, the local
  // gravity at burnout, the unit is the circular speed there: the usual non-dimensional entry
  // speed, which is what Reference 4's curves are drawn in. The printed 25,984.5 ft/s cannot be
  // reproduced from Table II (it implies mu / r at r = 20.85e6 ft, below the surface), so the
  // formula is used throughout, and fit_burnout_curve normalises with the same unit.
  return std::sqrt(earth.mu_ft3_s2 / (earth.mean_radius_ft + burnout_altitude_ft));
}

double central_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Eigen::Vector3d landing_site_platform(const TargetingConfig& c, double time_s) {
  // R_LSE on the sphere of SRMEAN (earth-fixed), R_LSI = rot3(-omega_e t) R_LSE, R_LSP = TIP R_LSI.
  GeocentricPosition site;
  site.latitude_rad = c.site.latitude_rad;
  site.longitude_rad = c.site.longitude_rad;
  site.radius_ft = c.earth.mean_radius_ft;
  return c.tip * inertial_from_geocentric(site, c.earth.rotation_rad_s, time_s);
}

AbortTarget abort_target(const TargetingConfig& c, const TargetingInput& in) {
  AbortTarget t;
  t.r_lsp_ft = landing_site_platform(c, in.time_s);

  // Figure 21: U_XGP = unit(R_P), U_YGP = unit(R_LSP x R_P) ("R_LSP into R_P"), U_ZGP = U_XGP x
  // U_YGP. With r = unit(R_P), r x (s x r) = s - (r . s) r: U_ZGP is the part of the site
  // direction normal to the radial, i.e. it points at the site as the text says, so the printed
  // order of the cross product is the consistent one.
  const Eigen::Vector3d u_x = in.r_p_ft.normalized();
  const Eigen::Vector3d n = t.r_lsp_ft.cross(in.r_p_ft);
  if (n.norm() > 1e-9 * t.r_lsp_ft.norm() * in.r_p_ft.norm()) {
    const Eigen::Vector3d u_y = n.normalized();
    t.platform_to_guidance.row(0) = u_x.transpose();
    t.platform_to_guidance.row(1) = u_y.transpose();
    t.platform_to_guidance.row(2) = u_x.cross(u_y).transpose();
  } else {
    // Site on the vehicle's radial (directly below or antipodal): no direction to it. Use the
    // launch plane (Z_G downrange, Y_G right), the plumbline frame with U_q = Y_P.
    t.platform_to_guidance = platform_to_plumbline(in.r_p_ft, Eigen::Vector3d::UnitY());
    t.frame_degenerate = true;
  }
  const Eigen::Matrix3d& g = t.platform_to_guidance;

  // Landing-site velocity from earth rotation.
  t.v_lsp_fps = c.w_ep.cross(t.r_lsp_ft);
  t.v_lsg_fps = g * t.v_lsp_fps;

  // Intermediate target: 200,000 ft above the site's radius, on the vehicle's radial (Y_D =
  // Z_D = 0), horizontal (R-dot_D = 0), no cross-range speed relative to the site.
  const double r_ls = t.r_lsp_ft.norm();
  t.r_dg_ft = Eigen::Vector3d(r_ls + c.target_altitude_ft, 0.0, 0.0);
  t.theta_r_rad = central_angle(in.r_p_ft, t.r_lsp_ft);
  t.velocity_unit_fps = burnout_velocity_unit_fps(c.earth, c.target_altitude_ft);

  // V_BO = unit * fit(theta_C), Z-dot_D = V_BO + V_LSG(3), theta_C = theta_R - T_GO (z-dot +
  // Z-dot_D) / 2 R_E: fixed point in V_BO, the seed's iteration to a change below 10 ft/s. Its
  // gain is |d V_BO / d theta_C| T_GO / 2 R_E (about 0.5 at T_GO = 300 s), so it contracts over
  // the burns of interest; a cap stops it otherwise (converged = false).
  const double zdot = (g * in.v_p_fps).z();
  const double r_e = c.earth.mean_radius_ft;
  const double peak = c.fit.peak_theta_rad();
  auto fit_at = [&](double theta_c, bool* clamped) {
    const double th = std::clamp(theta_c, 0.0, peak);
    *clamped = th != theta_c;
    return t.velocity_unit_fps * c.fit(th);
  };
  bool clamped = false;
  double v_bo = in.v_bo_guess_fps > 0.0 ? in.v_bo_guess_fps : fit_at(t.theta_r_rad, &clamped);
  double theta_c = t.theta_r_rad;
  for (int i = 1; i <= std::max(1, c.max_iterations); ++i) {
    theta_c = t.theta_r_rad - in.t_go_s * (zdot + v_bo + t.v_lsg_fps.z()) / (2.0 * r_e);
    const double v_new = fit_at(theta_c, &clamped);
    t.iterations = i;
    const bool done = std::abs(v_new - v_bo) < c.tolerance_fps;
    v_bo = v_new;
    if (done) {
      t.converged = true;
      break;
    }
  }
  // Report the pair (theta_C, V_BO = fit(theta_C)) of the last pass exactly; theta_B closes
  // theta_R = theta_B + theta_C (THETR is their sum).
  t.fit_clamped = clamped;
  t.v_bo_fps = v_bo;
  t.theta_c_rad = theta_c;
  t.theta_b_rad = t.theta_r_rad - theta_c;
  t.v_dg_fps = Eigen::Vector3d(0.0, t.v_lsg_fps.y(), v_bo + t.v_lsg_fps.z());

  // TGFIN: the effective (signed radial) gravity of GUIDAN at the target state, guidance axes.
  t.g_fin_fps2 = effective_gravity(t.r_dg_ft, t.v_dg_fps, c.earth.mu_ft3_s2);
  return t;
}

BurnoutFitResult fit_burnout_curve(const std::function<double(double)>& coast_range_angle,
                                   double v_min_fps, double v_max_fps, int samples,
                                   double velocity_unit_fps) {
  std::vector<double> speeds, angles;
  const int n = std::max(samples, 1);
  for (int i = 0; i < n; ++i) {
    speeds.push_back(n == 1 ? v_min_fps : v_min_fps + (v_max_fps - v_min_fps) * i / (n - 1));
    angles.push_back(coast_range_angle(speeds.back()));
  }
  return fit_burnout_points(speeds, angles, velocity_unit_fps);
}

BurnoutFitResult fit_burnout_points(const std::vector<double>& speeds_fps,
                                    const std::vector<double>& theta_rad,
                                    double velocity_unit_fps) {
  BurnoutFitResult r;
  std::vector<double> th, v;
  for (std::size_t i = 0; i < speeds_fps.size() && i < theta_rad.size(); ++i) {
    if (!std::isfinite(theta_rad[i])) continue;
    th.push_back(theta_rad[i]);
    v.push_back(speeds_fps[i] / velocity_unit_fps);
  }
  r.samples_used = static_cast<int>(th.size());
  if (r.samples_used < 3 || !(velocity_unit_fps > 0.0)) return r;
  Eigen::MatrixXd m(r.samples_used, 3);
  Eigen::VectorXd y(r.samples_used);
  for (int i = 0; i < r.samples_used; ++i) {
    m(i, 0) = 1.0;
    m(i, 1) = th[i];
    m(i, 2) = th[i] * th[i];
    y(i) = v[i];
  }
  const auto qr = m.colPivHouseholderQr();
  if (qr.rank() < 3) return r;
  const Eigen::Vector3d a = qr.solve(y);
  r.fit = BurnoutFit{a(0), a(1), a(2)};
  r.rms_residual = std::sqrt((m * a - y).squaredNorm() / r.samples_used);
  r.ok = true;
  return r;
}

}  // namespace lass
