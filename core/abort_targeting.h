#pragma once
// TARGET (5.9.2): abort targeting. The landing-site radial in platform coordinates with earth
// rotation, the guidance frame of Figure 21, the landing-site velocity, the intermediate target
// (R_D, Y_D, Z_D, R-dot_D, Y-dot_D, Z-dot_D), the burnout-velocity / coast-angle / burn-angle
// iteration with the curve fit of Figure 22, and the effective gravity at the target (TGFIN).
// Also the re-derivation of the Figure 22 coefficients from unpowered coasts of a given vehicle.
// Pure functions, no state. Derivations and OCR corrections: docs/models/abort-guidance.md.

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "core/earth.h"

namespace lass {

// Figure 22 curve fit v_bo = a0 + a1 theta_C + a2 theta_C^2 in normalised units: v_bo is the
// burnout speed relative to the landing site divided by burnout_velocity_unit_fps (the circular
// speed at the burnout radius), theta_C the coast central angle in rad. Seed values: alpha_E = 50.
struct BurnoutFit {
  double a0 = 0.06236;
  double a1 = 2.47813;
  double a2 = -3.4733;

  double operator()(double theta_c_rad) const { return a0 + (a1 + a2 * theta_c_rad) * theta_c_rad; }
  // The coast angle at which the fit peaks (-a1 / 2 a2); +inf when a2 >= 0 (no peak).
  double peak_theta_rad() const;
};

// The seed's velocity unit sqrt(g (R_E + H_BO)) with g the inverse-square gravity at the burnout
// radius: sqrt(mu / (R_E + H_BO)), the circular speed there (25,828 ft/s for the LASS earth at
// H_BO = 200,000 ft above SRMEAN; the seed's fixed 25,984.5 is 0.6 % higher, see the doc).
double burnout_velocity_unit_fps(const EarthModel& earth, double burnout_altitude_ft);

struct LandingSite {
  double latitude_rad = 0;   // TLAT, geocentric on the sphere of SRMEAN
  double longitude_rad = 0;  // TLONG, east positive, earth-fixed
};

struct TargetingConfig {
  EarthModel earth;                                   // mu, omega_e, SRMEAN
  Eigen::Matrix3d tip = Eigen::Matrix3d::Identity();  // INITIA TIP: r_P = TIP r_F
  Eigen::Vector3d w_ep = Eigen::Vector3d::Zero();     // INITIA WEP, rad/s, platform
  LandingSite site;
  BurnoutFit fit;
  double target_altitude_ft = 200000.0;  // R_D = |R_LS| + this (also H_BO of the unit)
  double tolerance_fps = 10.0;           // V_BO change that ends the iteration
  int max_iterations = 20;
};

// What TARGET needs each pass.
struct TargetingInput {
  double time_s = 0;                                  // since launch (earth rotation angle)
  Eigen::Vector3d r_p_ft = Eigen::Vector3d::Zero();   // ERP
  Eigen::Vector3d v_p_fps = Eigen::Vector3d::Zero();  // EVP, inertial
  double t_go_s = 0;                                  // ABGUID's burn-time estimate
  double v_bo_guess_fps = 0;  // previous V_BO (0: start from theta_C = theta_R)
};

struct AbortTarget {
  Eigen::Vector3d r_lsp_ft = Eigen::Vector3d::Zero();  // landing site, platform
  // Rows U_XGP (radial), U_YGP = unit(R_LSP x R_P), U_ZGP = U_XGP x U_YGP (toward the site):
  // v_G = platform_to_guidance * v_P.
  Eigen::Matrix3d platform_to_guidance = Eigen::Matrix3d::Identity();
  bool frame_degenerate = false;  // site on the vehicle's radial: launch plane used instead
  Eigen::Vector3d v_lsp_fps = Eigen::Vector3d::Zero();  // W_EP x R_LSP
  Eigen::Vector3d v_lsg_fps = Eigen::Vector3d::Zero();  // the same in guidance coordinates
  Eigen::Vector3d r_dg_ft = Eigen::Vector3d::Zero();   // [R_D, Y_D, Z_D] = [|R_LS| + 200 kft, 0, 0]
  Eigen::Vector3d v_dg_fps = Eigen::Vector3d::Zero();  // TVDG: [R-dot_D, Y-dot_D, Z-dot_D]
  double theta_r_rad = 0;                              // THETR: central angle vehicle -> site
  double theta_c_rad = 0;                              // THETC: coast angle
  double theta_b_rad = 0;        // THETB: burn angle T_GO (z-dot + Z-dot_D) / 2 R_E
  double v_bo_fps = 0;           // TVBO: burnout speed relative to the site
  double velocity_unit_fps = 0;  // sqrt(mu / (R_E + H_BO))
  double g_fin_fps2 = 0;         // TGFIN, signed like effective_gravity (< 0 below orbit speed)
  int iterations = 0;
  bool converged = false;
  bool fit_clamped = false;  // theta_C outside [0, peak]: the fit read at the nearer end
};

// One TARGET pass (5.9.2).
AbortTarget abort_target(const TargetingConfig& config, const TargetingInput& in);

// R_LSP (5.9.2): R_LSE = SRMEAN [cos lat cos lon, cos lat sin lon, sin lat] earth-fixed, turned by
// omega_e t into F, then TIP.
Eigen::Vector3d landing_site_platform(const TargetingConfig& config, double time_s);

// Central angle between two position vectors, atan2(|a x b|, a . b), in [0, pi].
double central_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// Re-derived Figure 22 coefficients: least squares of v_bo / unit = a0 + a1 theta + a2 theta^2
// over `samples` burnout speeds evenly spaced in [v_min_fps, v_max_fps], theta from
// coast_range_angle(v_fps) (the central angle an unpowered coast at alpha_E from the intermediate
// target, flight-path angle 0, covers to the terminal energy state). Samples whose angle is not
// finite are skipped; fewer than 3 usable samples give ok = false.
struct BurnoutFitResult {
  BurnoutFit fit;
  double rms_residual = 0;  // normalised velocity units
  int samples_used = 0;
  bool ok = false;
};
// The same least squares over given (burnout speed, coast angle) pairs; non-finite angles skipped.
BurnoutFitResult fit_burnout_points(const std::vector<double>& speeds_fps,
                                    const std::vector<double>& theta_rad, double velocity_unit_fps);
BurnoutFitResult fit_burnout_curve(const std::function<double(double)>& coast_range_angle,
                                   double v_min_fps, double v_max_fps, int samples,
                                   double velocity_unit_fps);

}  // namespace lass
