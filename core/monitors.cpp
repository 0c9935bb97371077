#include "core/monitors.h"

#include <algorithm>
#include <cmath>

#include "core/sequencing_tolerances.h"

namespace lass {

bool non_finite_state(const RigidBodyState& s, double altitude_ft) {
  return !s.position_ft.allFinite() || !s.velocity_fps.allFinite() ||
         !s.body_rates_rad_s.allFinite() || !std::isfinite(altitude_ft);
}

bool ground_impact(double t_s, double altitude_ft) {
  return t_s > kLiftoffClearanceS && altitude_ft < 0.0;
}

bool coast_complete(double t_s, std::optional<double> insertion_t_s, double coast_s) {
  return insertion_t_s && t_s >= *insertion_t_s + coast_s - kScheduleToleranceS;
}

bool time_limit(double t_s, double max_time_s) {
  return t_s >= max_time_s - kScheduleToleranceS;
}

bool propellant_depleted(Phase phase, bool engines_cut, bool insertion_velocity_reached) {
  return phase == Phase::kOrbiterBurn && engines_cut && !insertion_velocity_reached;
}

bool LossOfControlMonitor::update(double t_s, const Eigen::Vector3d& body_rates_rad_s,
                                  const Eigen::Vector3d& attitude_error_rad,
                                  const LossOfControlLimits& limits) {
  if (body_rates_rad_s.norm() > kTumbleRateRadS) {
    if (!tumbling_since_s_) tumbling_since_s_ = t_s;
    if (t_s - *tumbling_since_s_ > kTumblePersistS) return true;
  } else {
    tumbling_since_s_.reset();
  }
  const double err = attitude_error_rad.cwiseAbs().maxCoeff();
  if (err <= limits.error_rad) {
    beyond_since_s_.reset();
    return false;
  }
  if (!beyond_since_s_) {
    beyond_since_s_ = t_s;
    beyond_peak_rad_ = err;
  }
  beyond_peak_rad_ = std::max(beyond_peak_rad_, err);
  if (t_s - *beyond_since_s_ <= limits.persist_s) return false;
  if (err < beyond_peak_rad_ - kMinProgressRad) {  // closing from the peak: restart the window
    beyond_since_s_ = t_s;
    beyond_peak_rad_ = err;
    return false;
  }
  return true;
}

double total_angle_of_attack(const Eigen::Vector3d& air_velocity_body_fps) {
  const double v = air_velocity_body_fps.norm();
  if (!(v > 0)) return 0.0;
  return std::acos(std::clamp(air_velocity_body_fps.x() / v, -1.0, 1.0));
}

namespace {

// The body-axis air velocity as AERO judged it: with beta zero, without the side velocity it
// ignored (both q-alpha forms below read this one).
Eigen::Vector3d aero_air_velocity_body_fps(const AeroOutput& aero) {
  const Eigen::Vector3d& vb = aero.air_velocity_body_fps;
  return aero.beta_rad == 0.0 ? Eigen::Vector3d(vb.x(), 0.0, vb.z()) : vb;
}

}  // namespace

double total_angle_of_attack(const AeroOutput& aero) {
  return total_angle_of_attack(aero_air_velocity_body_fps(aero));
}

double q_alpha_bound_psf_deg(const AeroOutput& aero) {
  const Eigen::Vector3d va = aero_air_velocity_body_fps(aero);
  const double v = va.norm();
  if (!(v > 0)) return 0.0;
  const double c = std::clamp(va.x() / v, -1.0, 1.0);
  // 1e-9 over: the bound's own rounding never puts it below the arc cosine's.
  return aero.q_psf * kPi * std::sqrt((1.0 - c) / 2.0) * kRadToDeg * (1.0 + 1e-9);
}

std::optional<LimitBreach> entry_limit_breach(const OrbiterLimits& l, const EntryLimitInput& in) {
  auto breach = [&](const char* name, double v, double limit) -> std::optional<LimitBreach> {
    if (v > limit) return LimitBreach{name, v, limit, in.t_s};
    return std::nullopt;
  };
  if (auto b = breach("max_q_psf", in.q_psf, l.max_q_psf)) return b;
  if (auto b =
          breach("max_heating_rate_btu_ft2_s", in.heating_btu_ft2_s, l.max_heating_rate_btu_ft2_s))
    return b;
  if (auto b = breach("max_normal_load_g", std::abs(in.normal_load_g), l.max_normal_load_g))
    return b;
  if (in.powered)
    return breach("max_q_alpha_psf_deg", in.q_psf * in.total_alpha_rad * kRadToDeg,
                  l.max_q_alpha_psf_deg);
  return std::nullopt;
}

std::optional<TerminationReason> first_termination(const MonitorInput& in,
                                                   LossOfControlMonitor& loss_of_control) {
  if (non_finite_state(*in.body, in.altitude_ft)) return TerminationReason::kNonFiniteState;
  if (ground_impact(in.t_s, in.altitude_ft)) return TerminationReason::kGroundImpact;
  if (coast_complete(in.t_s, in.insertion_t_s, in.post_insertion_coast_s))
    return TerminationReason::kCoastComplete;
  if (time_limit(in.t_s, in.max_time_s)) return TerminationReason::kTimeLimit;
  if (loss_of_control.update(in.t_s, in.body->body_rates_rad_s, in.attitude_error_rad,
                             in.loss_of_control))
    return TerminationReason::kLossOfControl;
  return std::nullopt;
}

RunStatus status_of(TerminationReason r, bool abort_run) {
  if (abort_run) return RunStatus::kCompleted;
  switch (r) {
    case TerminationReason::kNone:
    case TerminationReason::kCoastComplete:
    case TerminationReason::kTerminalEnergyState:
      return RunStatus::kCompleted;
    default:
      return RunStatus::kFailed;
  }
}

}  // namespace lass
