// GUIDAN (5.3): pitch profile (5.3.2) and E-guidance (5.3.3).

#include "core/guidance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace lass {

namespace {

bool no_limit(double a_l) {
  return !(a_l > 0.0) || !std::isfinite(a_l);
}

}  // namespace

const char* to_string(GuidanceMode mode) {
  switch (mode) {
    case GuidanceMode::kPitchProfile:
      return "pitch_profile";
    case GuidanceMode::kEGuidanceConstantThrust:
      return "e_guidance_constant_thrust";
    case GuidanceMode::kEGuidanceMixed:
      return "e_guidance_mixed";
    case GuidanceMode::kEGuidanceConstantAcceleration:
      return "e_guidance_constant_acceleration";
  }
  return "unknown";
}

SteeringIntegrals steering_integrals_mixed(double v_e, double tau, double t_fl, double a_l,
                                           double t_go) {
  // 5.3.3 closed forms with A_T(s) = V_e / (tau - s) on [0, T_FL] and A_L on [T_FL, T_GO]. The OCR
  // prints tau as "T"; ln = ln(1 - T_FL / tau) < 0. These equal the moments M_k = int A_T s^k as
  // A11 = M0, A12 = M1, A21 = T_GO M0 - M1, A22 = T_GO M1 - M2 (checked by quadrature in tests).
  const double ln = std::log1p(-t_fl / tau);
  const double dt = t_go - t_fl;
  SteeringIntegrals s;
  s.a11 = -v_e * ln + a_l * dt;
  s.a12 = -v_e * tau * ln - v_e * t_fl + 0.5 * a_l * (t_go * t_go - t_fl * t_fl);
  const double a21_thrust = v_e * tau * ln + v_e * t_fl - v_e * t_go * ln;
  s.a21 = a21_thrust + 0.5 * a_l * dt * dt;
  s.a22 = tau * a21_thrust + v_e * t_fl * (0.5 * t_fl - t_go) +
          a_l / 6.0 * (t_go * t_go * t_go - 3.0 * t_go * t_fl * t_fl + 2.0 * t_fl * t_fl * t_fl);
  return s;
}

SteeringIntegrals steering_integrals_constant_thrust(double v_e, double tau, double t_go) {
  // The mixed forms with the limited phase of zero length (T_FL = T_GO).
  return steering_integrals_mixed(v_e, tau, t_go, 0.0, t_go);
}

SteeringIntegrals steering_integrals_constant_acceleration(double a_l, double t_go) {
  SteeringIntegrals s;
  s.a11 = a_l * t_go;
  s.a12 = 0.5 * a_l * t_go * t_go;
  s.a21 = s.a12;
  s.a22 = a_l / 6.0 * t_go * t_go * t_go;
  return s;
}

TimeToGo time_to_go(double v_g, double a_t, double a_l, double v_e) {
  TimeToGo r;
  if (!no_limit(a_l) && a_t >= a_l) {
    // Throttled already: constant acceleration.
    r.mode = GuidanceMode::kEGuidanceConstantAcceleration;
    r.t_go_s = v_g / a_l;
    return r;
  }
  r.tau_s = v_e / a_t;  // time to burn the whole mass at the present flow
  if (!no_limit(a_l)) {
    // A_T = V_e / (tau - t) reaches A_L after T_FL = V_e/A_T - V_e/A_L, having gained
    // dV_FL = -V_e ln(1 - T_FL / tau) = V_e ln(A_L / A_T). The OCR's "|V_G| + dV_i" takes dV_i as
    // the negative logarithm, i.e. |V_G| - dV_FL here.
    r.t_fl_s = r.tau_s - v_e / a_l;
    r.dv_fl_fps = -v_e * std::log1p(-r.t_fl_s / r.tau_s);
    if (v_g > r.dv_fl_fps) {
      r.mode = GuidanceMode::kEGuidanceMixed;
      r.t_go_s = r.t_fl_s + (v_g - r.dv_fl_fps) / a_l;
      return r;
    }
  }
  // Constant thrust to the end: |V_G| = -V_e ln(1 - T_GO / tau) (5.3.3 first approximation).
  r.mode = GuidanceMode::kEGuidanceConstantThrust;
  r.t_go_s = -r.tau_s * std::expm1(-v_g / v_e);
  return r;
}

double effective_gravity(const Eigen::Vector3d& r_p, const Eigen::Vector3d& v_p, double mu) {
  // Radial equation of motion in polar form: r'' = -mu / r^2 + v_h^2 / r + a_thrust,r. Without
  // thrust r'' = g_eff, negative (downward) below circular speed and 0 on a circular orbit. The
  // seed's A_R = A_T (A + B t) - g_eff then adds |g_eff| to the radial thrust and
  // V_G = ... - 1/2 g_eff T_GO U_RP adds the gravity loss upward (the average of g_eff now and
  // ~0 at insertion, over T_GO).
  const double r = r_p.norm();
  const double rdot = r_p.dot(v_p) / r;
  const double vh2 = std::max(0.0, v_p.squaredNorm() - rdot * rdot);
  return -(mu / (r * r) - vh2 / r);
}

Table1D seed_pitch_profile() {
  // Table V (GMT, GTA).
  return Table1D({14, 20, 30, 40, 50, 60, 100, 120, 140, 180, 220, 240},
                 {-.02189, -.06383, -.10598, -.15467, -.22454, -.31066, -.81915, -1.04268, -1.21357,
                  -1.41588, -1.56391, -1.59823},
                 Extrapolation::kHold);
}

LaunchGuidance::LaunchGuidance(LaunchGuidanceConfig config, const LaunchTargets& targets,
                               const Eigen::Vector3d& u_q)
    : config_(std::move(config)), targets_(targets), u_q_(u_q.normalized()) {}

Eigen::Vector3d LaunchGuidance::velocity_to_be_gained(const Eigen::Matrix3d& plumb,
                                                      const Eigen::Vector3d& v_p, double g_eff,
                                                      double t_go) const {
  // 5.3.3: [R-dot_G, Y-dot_G, Z-dot_G] = targets - plumb * V_P, carried back to platform with
  // plumb^T, minus 1/2 g_eff T_GO along U_RP.
  const Eigen::Vector3d v_d(targets_.rdot_d_fps, targets_.ydot_d_fps, targets_.zdot_d_fps);
  return plumb.transpose() * (v_d - plumb * v_p) - 0.5 * g_eff * t_go * plumb.row(0).transpose();
}

TimeToGo LaunchGuidance::iterate_time_to_go(const Eigen::Matrix3d& plumb, const GuidanceInput& in,
                                            double g_eff, Eigen::Vector3d* v_g) {
  // Start from last cycle's estimate, aged by the time since (0: no gravity term, first pass).
  double t_go = t_go_initialised_ ? std::max(0.0, t_go_ - (in.time_s - t_go_time_s_)) : 0.0;
  TimeToGo r;
  for (int i = 0; i < std::max(1, config_.max_tgo_iterations); ++i) {
    *v_g = velocity_to_be_gained(plumb, in.v_p_fps, g_eff, t_go);
    r = time_to_go(v_g->norm(), in.thrust_accel_fps2, in.accel_limit_fps2, in.exhaust_velocity_fps);
    const bool done = std::abs(r.t_go_s - t_go) < config_.tgo_tolerance_s;
    t_go = r.t_go_s;
    if (done) break;
  }
  *v_g = velocity_to_be_gained(plumb, in.v_p_fps, g_eff, t_go);
  t_go_ = t_go;
  t_go_time_s_ = in.time_s;
  t_go_initialised_ = true;
  return r;
}

EulerAngles attitude_for_acceleration(const Eigen::Vector3d& a_dp, const Eigen::Vector3d& cg,
                                      double z_cf) {
  // 5.3.1, Figure 8. theta_D1 locates A_D from X_P toward Z_P; body X sits at -theta from X_P
  // (frames.cpp), hence theta = -theta_D1. psi_D1 = asin(A_D2 / |A_D|) is body X's Y_P component.
  const double theta_d1 = std::atan2(a_dp.z(), a_dp.x());
  const double psi_d1 = std::asin(std::clamp(a_dp.y() / a_dp.norm(), -1.0, 1.0));
  // CG correction: trimmed engines point the thrust from the cluster (0, 0, Z_CF) through the CG,
  // i.e. at atan(Y_CG / X_CG) toward +Y_body and atan((Z_CG - Z_CF) / X_CG) toward +Z_body (the
  // gimbal trim of 5.7.3.4 is tan beta_P = (Z_CF - Z_CG) / X_CG with T_BZ = -T sin beta_P). The
  // body is turned back by these so the thrust, not the body axis, lies along A_D. Body Y lies
  // +90 deg from X in psi, so psi_D = psi_D1 - atan(Y_CG / X_CG) as printed; body Z lies +90 deg
  // from X in -theta, so theta_D = -theta_D1 + atan((Z_CG - Z_CF) / X_CG). The OCR prints
  // atan((Z_CF - Z_CG) / Z_CG): the denominator is X_CG (the lever arm) and with the Z-down body
  // axes of vehicle.h the printed numerator sign would double the thrust misalignment rather than
  // cancel it (test GuidanceAttitude.ThrustThroughCgLiesAlongDesiredAcceleration).
  EulerAngles e;
  e.theta_rad = -theta_d1;
  e.psi_rad = psi_d1;
  const double x_cg = cg.x();
  if (x_cg > 0.0) {
    e.theta_rad += std::atan((cg.z() - z_cf) / x_cg);
    e.psi_rad -= std::atan(cg.y() / x_cg);
  }
  e.phi_rad = 0.0;  // GPHID held at zero (5.3.1)
  return e;
}

GuidanceOutput LaunchGuidance::update(const GuidanceInput& in) {
  GuidanceOutput out;
  const Eigen::Matrix3d plumb = platform_to_plumbline(in.r_p_ft, u_q_);
  out.g_eff_fps2 = effective_gravity(in.r_p_ft, in.v_p_fps, in.mu_ft3_s2);
  const bool thrusting = in.engines_on && in.thrust_accel_fps2 > 0.0;
  const double a_now = no_limit(in.accel_limit_fps2)
                           ? in.thrust_accel_fps2
                           : std::min(in.thrust_accel_fps2, in.accel_limit_fps2);

  if (!thrusting) {
    // Engines off (staging coast, after cut-off): hold the last commanded attitude.
    out = have_output_ ? last_ : out;
    out.g_eff_fps2 = effective_gravity(in.r_p_ft, in.v_p_fps, in.mu_ft3_s2);
    out.a_dp_fps2.setZero();
    out.v_g_fps = velocity_to_be_gained(plumb, in.v_p_fps, out.g_eff_fps2, t_go_);
    out.attitude_held = true;
    last_ = out;
    have_output_ = true;
    return last_;
  }

  if (in.time_s < config_.pitch_profile_cutoff_s) {
    // 5.3.2: canned inertial pitch, 0 (vertical) before the first row.
    const Table1D& p = config_.pitch_profile;
    out.mode = GuidanceMode::kPitchProfile;
    out.attitude.theta_rad = (p.empty() || in.time_s < p.x().front()) ? 0.0 : p(in.time_s);
    if (in.time_s >= config_.pitch_profile_cutoff_s - config_.tgo_init_lead_s) {
      // Initialise T_GO ahead of E-guidance (5.3.2) from the present velocity to be gained.
      iterate_time_to_go(plumb, in, out.g_eff_fps2, &out.v_g_fps);
    } else {
      out.v_g_fps = velocity_to_be_gained(plumb, in.v_p_fps, out.g_eff_fps2, 0.0);
    }
    out.t_go_s = t_go_initialised_ ? t_go_ : 0.0;
    // A_DP "computed but not used": the available acceleration along the profile's body X.
    out.a_dp_fps2 = a_now * body_to_platform(out.attitude).col(0);
    last_ = out;
    have_output_ = true;
    return last_;
  }

  // 5.3.3 E-guidance, present state in the plumbline frame.
  const double r = in.r_p_ft.norm();
  const Eigen::Vector3d v_pl = plumb * in.v_p_fps;  // R-dot, Y-dot, Z-dot
  const double y = u_q_.dot(in.r_p_ft);             // out-of-plane position U_q . R_P

  if (!frozen_) {
    Eigen::Vector3d v_g;
    const TimeToGo tg = iterate_time_to_go(plumb, in, out.g_eff_fps2, &v_g);
    if (tg.t_go_s < config_.tgo_freeze_s && has_solution_) {
      frozen_ = true;  // keep the last solution (made at T_GO >= the threshold)
    } else {
      SteeringIntegrals s;
      switch (tg.mode) {
        case GuidanceMode::kEGuidanceConstantThrust:
          s = steering_integrals_constant_thrust(in.exhaust_velocity_fps, tg.tau_s, tg.t_go_s);
          break;
        case GuidanceMode::kEGuidanceMixed:
          s = steering_integrals_mixed(in.exhaust_velocity_fps, tg.tau_s, tg.t_fl_s,
                                       in.accel_limit_fps2, tg.t_go_s);
          break;
        default:
          s = steering_integrals_constant_acceleration(in.accel_limit_fps2, tg.t_go_s);
          break;
      }
      const double det = s.a11 * s.a22 - s.a12 * s.a21;
      if (std::abs(det) > std::numeric_limits<double>::min() && tg.t_go_s > 0.0) {
        // 2x2 solves of 5.3.3: [A11 A12; A21 A22] [A; B] = [dR-dot; dR] (and C, D for Y).
        const double drdot = targets_.rdot_d_fps - v_pl.x();
        const double dr = targets_.r_d_ft - r - v_pl.x() * tg.t_go_s;
        const double dydot = targets_.ydot_d_fps - v_pl.y();
        const double dy = targets_.y_d_ft - y - v_pl.y() * tg.t_go_s;
        coef_a_ = (s.a22 * drdot - s.a12 * dr) / det;
        coef_b_ = (s.a11 * dr - s.a21 * drdot) / det;
        coef_c_ = (s.a22 * dydot - s.a12 * dy) / det;
        coef_d_ = (s.a11 * dy - s.a21 * dydot) / det;
      }
      has_solution_ = true;
      solve_time_s_ = in.time_s;
      solve_t_go_s_ = tg.t_go_s;
      solve_mode_ = tg.mode;
      if (tg.t_go_s < config_.tgo_freeze_s) frozen_ = true;  // first solve already short
    }
  }

  // Steering law A_R = A_T (A + B t) - g_eff, A_Y = A_T (C + D t), t since the last solution
  // (0 while the coefficients are being refreshed every cycle).
  const double dt = in.time_s - solve_time_s_;
  out.coef_a = coef_a_;
  out.coef_b = coef_b_;
  out.coef_c = coef_c_;
  out.coef_d = coef_d_;
  out.mode = solve_mode_;
  out.coefficients_frozen = frozen_;
  if (frozen_) t_go_ = std::max(0.0, solve_t_go_s_ - dt);
  out.t_go_s = t_go_;
  out.v_g_fps = velocity_to_be_gained(plumb, in.v_p_fps, out.g_eff_fps2, t_go_);

  double a_r = a_now * (out.coef_a + out.coef_b * dt) - out.g_eff_fps2;
  double a_y = a_now * (out.coef_c + out.coef_d * dt);
  double a_h2 = a_now * a_now - a_r * a_r - a_y * a_y;
  if (a_h2 < 0.0) {
    // More than the available thrust asked for in R and Y: keep their direction, use it all.
    const double k = a_now / std::hypot(a_r, a_y);
    a_r *= k;
    a_y *= k;
    a_h2 = 0.0;
    out.acceleration_limited = true;
  }
  out.a_dp_fps2 = plumb.transpose() * Eigen::Vector3d(a_r, a_y, std::sqrt(a_h2));
  out.attitude = attitude_for_acceleration(out.a_dp_fps2, in.cg_ft, in.z_cf_ft);
  last_ = out;
  have_output_ = true;
  return last_;
}

void LaunchGuidance::retarget(const LaunchTargets& targets, double time_s) {
  targets_ = targets;
  config_.pitch_profile_cutoff_s = std::min(config_.pitch_profile_cutoff_s, time_s);
  frozen_ = false;
  has_solution_ = false;
}

}  // namespace lass
