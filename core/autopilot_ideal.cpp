// AUTOPI and ACC, the ideal autopilot (5.7.2, 5.7.3.2-5.7.3.4).
#include "core/autopilot_ideal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <optional>

#include "core/propulsion.h"

namespace lass {
namespace {

// Fortran SIGN(1, x): zero counts as positive, as in the seed's sign tests.
int sgn(double x) {
  return x >= 0 ? 1 : -1;
}

}  // namespace

// A lone engine off the X-Z plane (an engine out of the orbiter's two) has two gimbal angles for
// three moments. Its gimbals make pitch and yaw, solved as an engine on the plane (y = 0: no roll
// differential) with the yaw its offset y_i makes, -y_i F_x, taken out of the command (F_x of the
// last solution: converges in a few passes); the orbiter's RCS makes roll, the command less the
// roll y_i F_z the engine's pitch gimbal couples in (M_real = M_plane + y_i e_Y x F).
void IdealAutopilot::one_engine_left(const EngineSet& engines, int lone, double thrust_lbf,
                                     const Eigen::Vector3d& cg_ft, const Eigen::Vector3d& moment,
                                     AutopilotOutput& out) const {
  const Eigen::Vector3d at = engines.positions_ft[static_cast<std::size_t>(lone)];
  const double y = at.y();
  EngineSet one = engines;
  one.positions_ft = {Eigen::Vector3d(at.x(), 0.0, at.z())};
  const std::array<double, 1> thrust = {thrust_lbf};
  GimbalSolution g;
  double fx = thrust_lbf;
  for (int pass = 0; pass < 3; ++pass) {
    g = solve_gimbals(one, thrust, cg_ft, Eigen::Vector3d(0.0, moment.y(), moment.z() + y * fx),
                      p_.gimbal);
    fx = thrust_lbf * std::cos(g.pitch_rad[0]) * std::cos(g.yaw_rad[0]);
  }
  const auto k = static_cast<std::size_t>(lone);
  out.pitch_gimbal_rad[k] = g.pitch_rad[0];
  out.yaw_gimbal_rad[k] = g.yaw_rad[0];
  out.pitch_gimbal_saturated = g.pitch_saturated;
  out.yaw_gimbal_saturated = g.yaw_saturated;
  out.moment_unreachable = g.moment_unreachable;
  const Eigen::Vector3d f = gimbaled_thrust_body(thrust_lbf, g.pitch_rad[0], g.yaw_rad[0]);
  const Eigen::Vector3d engine_roll = thrust_moment_about_cg(at, cg_ft, f);
  out.rcs_torque_ftlbf = Eigen::Vector3d(moment.x() - engine_roll.x(), 0.0, 0.0);
}

Eigen::Vector3d moment_for_acceleration(const MassPoint& m, const Eigen::Vector3d& a,
                                        bool product_of_inertia) {
  const double ixz = product_of_inertia ? m.ixz : 0.0;
  return {m.ixx * a.x() - ixz * a.z(), m.iyy * a.y(), m.izz * a.z() - ixz * a.x()};
}

IdealAutopilot::IdealAutopilot(const IdealAutopilotParams& params) : p_(params) {}

void IdealAutopilot::reset() {
  axes_ = {};
  started_ = false;
  gimbal_start_.reset();
}

double IdealAutopilot::acc(AccAxisState& a, int ij, int prev, bool residual, bool separated,
                           double limit, bool& limited) const {
  const std::size_t i = static_cast<std::size_t>(ij), l = static_cast<std::size_t>(prev);
  const double tc = p_.minor_cycle_s;
  const double rate = a.rate[i];

  // omega = Delta_D / T_MAX, limited to omega_LIM with its sign.
  a.omega =
      std::clamp(a.delta_desired / p_.major_cycle_s, -p_.rate_limit_rad_s, p_.rate_limit_rad_s);

  // System gain from the last pass's command and the acceleration it produced; the first pass
  // compares with pass 5 of the last cycle (IJ + 4), later passes with IJ - 1 (prev covers both).
  const double last_com = a.alpha_com[l], act = a.alpha_act[i];
  if (std::abs(last_com) < p_.alpha_csm_rad_s2) {
    a.gain = p_.g1;
  } else if (sgn(act) != sgn(last_com)) {
    a.gain = p_.g2;
  } else if (std::abs(act) > p_.gain_ratio_max * std::abs(last_com)) {
    a.gain = p_.g3;
  } else {
    a.gain = std::max(act / last_com, p_.g_min);
  }

  // 5.7.3.3.1: the branches. "stop" cancels the rate in one minor cycle; "toward omega" drives
  // the rate to the desired rate.
  const double d_end = std::abs(a.delta_end), d_des = std::abs(a.delta_desired);
  const double stop = -rate / tc;
  const auto toward_omega = [&]() {
    if (sgn(rate) != sgn(a.omega) || std::abs(rate) < p_.rate_fraction * std::abs(a.omega))
      return (a.omega - rate) / tc;
    if (std::abs(rate) <= p_.rate_limit_rad_s) return 0.0;
    const double rate_max = std::copysign(p_.rate_limit_rad_s, rate);  // Delta-dot_MAX
    return (rate_max - rate) / tc;
  };
  double alpha;
  if (residual) {
    alpha = stop;
  } else {
    const bool overshoot = sgn(a.delta_impending) != sgn(rate);
    const bool end_like = sgn(a.delta_end) == sgn(a.delta_desired);
    if (!end_like) {
      alpha = toward_omega();
    } else if (!overshoot) {
      alpha = d_end > p_.stop_fraction_low * d_des ? stop : toward_omega();
    } else if (d_end < p_.stop_fraction_low * d_des) {
      alpha = (a.omega - rate) / tc;
    } else if (d_end <= p_.stop_fraction_high * d_des) {
      alpha = stop;
    } else {
      alpha = p_.overshoot_factor * stop;  // -1.2 Delta-dot / t_c: reduce the overshoot
    }
  }

  // 5.7.3.3.2: divide by G when this command and the last have like signs (or the last was
  // zero, or after separation, where aerodynamic moments are small); multiply when they differ.
  if (alpha != 0) {
    if (separated || std::abs(last_com) < p_.alpha_csm_rad_s2 || sgn(alpha) == sgn(last_com))
      alpha /= a.gain;
    else
      alpha *= a.gain;
  }
  limited = std::abs(alpha) > limit;
  return std::clamp(alpha, -limit, limit);
}

AutopilotOutput IdealAutopilot::step(const Configuration& config, const AutopilotInput& in) {
  AutopilotOutput out;
  step(config, in, out);
  return out;
}

void IdealAutopilot::step(const Configuration& config, const AutopilotInput& in,
                          AutopilotOutput& out) {
  // A new output in place: assigning a temporary would build it and then copy it over.
  std::destroy_at(&out);
  std::construct_at(&out);
  const int ij = ((in.pass - 1) % 5 + 5) % 5;  // J = 1..5 -> 0..4
  const int prev = (ij + 4) % 5;               // IJ + 4 on the first pass, IJ - 1 after
  const bool first = ij == 0;
  const double tc = p_.minor_cycle_s;
  const Eigen::Vector3d& w = in.body_rates_rad_s;  // p (roll), q (pitch), r (yaw)

  // Start with a history at the present rate, so the first alpha_ACT is zero rather than the
  // whole initial rate over one pass.
  if (!started_) {
    for (int k = 0; k < 3; ++k) axes_[static_cast<std::size_t>(k)].rate.fill(w[k]);
    started_ = true;
  }

  // 5.7.2, 5.7.3.2: on the first pass, the desired Euler changes, wrapped, transformed to body
  // angle changes [d_phi_D, d_theta_D, d_psi_D].
  if (first) {
    const Eigen::Vector3d d =
        body_angle_error(in.attitude, wrapped_difference(in.command, in.attitude));
    for (int k = 0; k < 3; ++k) {
      AccAxisState& a = axes_[static_cast<std::size_t>(k)];
      a.delta_desired = d[k];
      a.delta_impending = d[k] - w[k] * p_.major_cycle_s;
      a.delta_total = 0;
      a.delta_end = 0;
    }
  }

  double limit =
      config.max_angular_accel_rad_s2 > 0 ? config.max_angular_accel_rad_s2 : p_.accel_limit_rad_s2;
  if (in.pressure_psf < p_.low_pressure_psf)
    limit = std::min(limit, p_.low_pressure_accel_limit_rad_s2);

  Eigen::Vector3d alpha = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    AccAxisState& a = axes_[static_cast<std::size_t>(k)];
    const std::size_t i = static_cast<std::size_t>(ij), l = static_cast<std::size_t>(prev);
    // Every pass: present rate, the acceleration actually experienced over the last pass, the
    // angle accumulated since the start of the cycle, and the angle if stopped this pass. The
    // seed does this inside ACC, i.e. only on passes where a deadband is exceeded; it is kept
    // current on every pass here so that Delta_TOT never misses a pass.
    a.rate[i] = w[k];
    a.alpha_act[i] = (a.rate[i] - a.rate[l]) / tc;
    if (!first) a.delta_total += a.alpha_act[i] * tc * tc / 2 + a.rate[l] * tc;
    a.delta_end = a.delta_total + tc * a.rate[i] / 2;

    // Deadbands (5.7.3.2): the angle, else the residual rate (I_R), else no command.
    const bool angle_out = std::abs(a.delta_desired) > p_.angle_deadband_rad;
    const bool rate_out = std::abs(w[k]) > p_.rate_deadband_rad_s;
    double alpha_k = 0;
    if (angle_out || rate_out) {
      bool lim = false;
      alpha_k = acc(a, ij, prev, !angle_out, in.separated, limit, lim);
      out.accel_limited[static_cast<std::size_t>(k)] = lim;
    }
    a.alpha_com[i] = alpha_k;
    alpha[k] = alpha_k;
  }

  out.engines_on = in.engines_on;
  trim_with_surfaces(config, in, out);
  out.engine_count = std::min(config.engines.count(), kMaxEngines);
  out.too_many_engines = config.engines.count() > kMaxEngines;
  out.commanded_accel_rad_s2 = alpha;
  out.attitude_error_rad =
      Eigen::Vector3d(axes_[0].delta_desired, axes_[1].delta_desired, axes_[2].delta_desired);
  out.commanded_moment_ftlbf = moment_for_acceleration(in.mass, alpha, p_.product_of_inertia);

  // With aerosurfaces, the static aero moment they cannot cancel is fed forward too, so the
  // gimbals or the pseudo-RCS supply M = I alpha on top of the trimmed vehicle (a vehicle
  // without surfaces, the mated stack, flies as the seed's: the aero moment is a disturbance the
  // ACC gains see).
  const Eigen::Vector3d untrimmed =
      config.surfaces.empty() ? Eigen::Vector3d::Zero()
                              : Eigen::Vector3d(-(in.aero_moment_ftlbf + out.surface_moment_ftlbf));
  if (!in.engines_on) {
    // 4.0 item 14: engines off, the pseudo-RCS supplies M directly; gimbals at zero (5.7.2).
    // With surfaces it supplies the untrimmed moment as well, within what it could give as
    // M = I alpha at the ACC limit (its authority before the surfaces were added).
    out.rcs_torque_ftlbf = out.commanded_moment_ftlbf + untrimmed;
    if (!config.surfaces.empty()) {
      const Eigen::Vector3d cap(in.mass.ixx * limit, in.mass.iyy * limit, in.mass.izz * limit);
      for (int k = 0; k < 3; ++k) {
        if (std::abs(out.rcs_torque_ftlbf[k]) > cap[k]) {
          out.rcs_torque_ftlbf[k] = std::copysign(cap[k], out.rcs_torque_ftlbf[k]);
          out.rcs_limited[static_cast<std::size_t>(k)] = true;
        }
      }
    }
    const double cap = config.rcs_torque_limit_ftlbf;
    if (cap > 0) {
      for (int k = 0; k < 3; ++k) {
        if (std::abs(out.rcs_torque_ftlbf[k]) > cap) {
          out.rcs_torque_ftlbf[k] = std::copysign(cap, out.rcs_torque_ftlbf[k]);
          out.rcs_limited[static_cast<std::size_t>(k)] = true;
        }
      }
    }
    return;
  }

  if (out.too_many_engines) return;  // no gimbal model: angles zero
  // The engines by their roll-sign groups (core/gimbal.h): the sequencer's, else (none given,
  // or another configuration's) formed here.
  const bool given = in.engine_groups && in.engine_groups->count == config.engines.count();
  std::optional<EngineGroups> formed;
  const EngineGroups& groups =
      given ? *in.engine_groups : formed.emplace(engine_groups(config.engines, in.engine_factor));
  // 5.7.3.1: total thrust below T_MIN, gimbals zero.
  if (in.engine_thrust_lbf * groups.running < p_.min_thrust_lbf) {
    out.thrust_below_min = true;
    return;
  }
  const Eigen::Vector3d moment = out.commanded_moment_ftlbf + untrimmed;
  // (T > 0 here: an engine runs exactly when its factor is positive.)
  if (groups.lone >= 0) {
    const double thrust_lbf =
        in.engine_thrust_lbf * in.engine_factor[static_cast<std::size_t>(groups.lone)];
    one_engine_left(config.engines, groups.lone, thrust_lbf, in.mass.cg_ft, moment, out);
    return;
  }
  const GimbalAngles* start = gimbal_start_ ? &*gimbal_start_ : nullptr;
  const GimbalSolution g = solve_gimbals(config.engines, groups, in.engine_thrust_lbf,
                                         in.mass.cg_ft, moment, p_.gimbal, start);
  gimbal_start_ = g.next_start;
  out.pitch_gimbal_rad = g.pitch_rad;
  out.yaw_gimbal_rad = g.yaw_rad;
  out.gimbals_by_group = true;  // limit_per_engine: bP + s bR of the engine's group, bY
  out.pitch_gimbal_saturated = g.pitch_saturated;
  out.yaw_gimbal_saturated = g.yaw_saturated;
  out.moment_unreachable = g.moment_unreachable;
}

}  // namespace lass
