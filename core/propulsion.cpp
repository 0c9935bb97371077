// EOM thrust model (5.4.2, 5.4.3) and AUTOPI propellant flow (5.7.3.1).
#include "core/propulsion.h"

#include <Eigen/Geometry>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>

#include "core/constants.h"
#include "core/gimbal.h"
#include "core/small_angle_trig.h"

namespace lass {
namespace {

double entry(std::span<const double> v, std::size_t i, double missing) {
  return i < v.size() ? v[i] : missing;
}

// Force and moment about the CG of the engines along one gimbal pair (bP, bY), from their thrust
// t = sum T_i and moment point tl = sum T_i L_i: t u and sum (L_i - CG) x (T_i u) =
// (tl - t CG) x u, u the unit thrust direction. The pairs mostly differ in pitch only (one common
// yaw): the yaw's cos and sin are kept from the last pair.
class DirectionSums {
 public:
  explicit DirectionSums(const Eigen::Vector3d& cg_ft) : cg_(cg_ft) {}
  void add(double bp, double by, double t, const Eigen::Vector3d& tl) {
    // gimbaled_thrust_body(1.0, bp, by) term for term (1.0 * x == x).
    if (!(by == yaw_)) yaw_ = by, small_angle_sin_cos(by, sy_, cy_);
    double sp, cp;
    small_angle_sin_cos(bp, sp, cp);
    const Eigen::Vector3d u(cp * cy_, sy_, -sp * cy_);
    force_ += t * u;
    moment_ += (tl - t * cg_).cross(u);
  }
  // Into `sum` (its force and moment were zero).
  void write(ThrustSum& sum) const {
    sum.force_body_lbf = force_;
    sum.moment_body_ftlbf = moment_;
  }

 private:
  Eigen::Vector3d cg_;
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero(), moment_ = Eigen::Vector3d::Zero();
  double yaw_ = NAN, sy_ = 0, cy_ = 1;
};

// Whether each engine has the gimbal pair of its group's first engine.
bool pairs_by_group(const EngineGroups& groups, std::span<const double> pitch,
                    std::span<const double> yaw) {
  for (std::size_t i = 0; i < pitch.size(); ++i) {
    const std::size_t first =
        static_cast<std::size_t>(groups.first[static_cast<std::size_t>(groups.group[i])]);
    if (!(pitch[i] == pitch[first] && yaw[i] == yaw[first])) return false;
  }
  return true;
}

// The thrust sums from the roll-sign groups (core/gimbal.h) when each group's engines share one
// gimbal pair (that of its first engine: `known`, or checked here); false, nothing added, when
// some engine differs.
bool grouped_sum(const EngineGroups& groups, std::span<const double> pitch,
                 std::span<const double> yaw, bool known, DirectionSums& directions,
                 ThrustSum& sum) {
  const std::size_t n = pitch.size();  // the engines' count (and yaw's)
  if (static_cast<std::size_t>(groups.count) != n) return false;
  std::array<double, 3> group_pitch{}, group_yaw{};
  for (std::size_t k = 0; k < 3; ++k) {
    if (groups.first[k] < 0) continue;
    group_pitch[k] = pitch[static_cast<std::size_t>(groups.first[k])];
    group_yaw[k] = yaw[static_cast<std::size_t>(groups.first[k])];
  }
  assert(!known || pairs_by_group(groups, pitch, yaw));
  if (!known && !pairs_by_group(groups, pitch, yaw)) return false;
  const double t = sum.thrust_per_engine_lbf;
  for (std::size_t k = 0; k < 3; ++k) {
    if (groups.first[k] < 0) continue;
    directions.add(group_pitch[k], group_yaw[k], t * groups.weight[k],
                   t * groups.weighted_position_ft[k]);
  }
  directions.write(sum);
  sum.thrust_total_lbf = t * groups.running;
  return true;
}

}  // namespace

double EngineSet::thrust_sea_level_lbf() const {
  return thrust_vac_lbf - exit_area_ft2 * kSeaLevelPressurePsf;
}

// Isp is a weight-flow impulse: W-dot (lbf/s) = T / Isp, mass flow = T / (g0 Isp).
double EngineSet::mass_flow_slug_s() const {
  return thrust_vac_lbf / exhaust_velocity_fps();
}

double EngineSet::exhaust_velocity_fps() const {
  return kG0Fps2 * isp_vac_s;
}

// 5.4.2: T_TA = T_SL + A (P_A1 - P), P_A1 = 2116.22 psf; identical to T_vac - A P.
double engine_thrust_lbf(const EngineSet& engines, double pressure_psf) {
  return engines.thrust_sea_level_lbf() +
         engines.exit_area_ft2 * (kSeaLevelPressurePsf - pressure_psf);
}

// The OCR of 5.4.2 reads T_BYA = T_TA sin(bP) and T_BZA = sin(bP) cos(bY) (no thrust factor, no
// sign). The consistent decomposition of a thrust vector pitched by bP and yawed by bY is
// (T cos bP cos bY, T sin bY, -T sin bP cos bY): its length is T, the yaw term belongs to Y, and
// 5.7.3.4 gives F_TZ = -F_T sin(bP) cos(bY), "the minus sign is due to a positive pitch angle
// creating a force in the negative Z direction". sin and cos by core/small_angle_trig.h.
Eigen::Vector3d gimbaled_thrust_body(double thrust_lbf, double pitch_gimbal_rad,
                                     double yaw_gimbal_rad) {
  double sp, cp, sy, cy;
  small_angle_sin_cos(pitch_gimbal_rad, sp, cp);
  small_angle_sin_cos(yaw_gimbal_rad, sy, cy);
  return thrust_lbf * Eigen::Vector3d(cp * cy, sy, -sp * cy);
}

// r x F with r = L(I) - CG. Expanded with Y_CG = 0 this is exactly the seed's set of 5.4.3:
//   M_TXB = T_BZ L(I,2) - T_BY [L(I,3) - Z_CG]
//   M_TYB = T_BX [L(I,3) - Z_CG] + T_BZ [X_CG - L(I,1)]
//   M_TZB = -T_BX L(I,2) - T_BY [X_CG - L(I,1)]
// (the seed omits Y_CG because of assumption 4.0 item 1; the cross product keeps it).
Eigen::Vector3d thrust_moment_about_cg(const Eigen::Vector3d& engine_position_ft,
                                       const Eigen::Vector3d& cg_ft,
                                       const Eigen::Vector3d& force_body_lbf) {
  return (engine_position_ft - cg_ft).cross(force_body_lbf);
}

ThrustSum total_thrust(const EngineSet& engines, double pressure_psf, const Eigen::Vector3d& cg_ft,
                       const EngineCommand& command) {
  const std::size_t n = engines.positions_ft.size();
  assert(command.pitch_gimbal_rad.size() >= n && command.yaw_gimbal_rad.size() >= n);
  assert(command.engine_factor.empty() || command.engine_factor.size() >= n);
  ThrustSum sum;
  // 5.4.3: T_T = T_TA * EPT, the same fraction on every engine.
  sum.thrust_per_engine_lbf = engine_thrust_lbf(engines, pressure_psf) * command.throttle;
  // Engines of a cluster share few distinct gimbal pairs (common pitch +/- the roll
  // differential, common yaw). For the engines of one direction u the moment sum is
  // sum (L_i - CG) x (T_i u) = (sum T_i L_i - CG sum T_i) x u: per engine only T_i and T_i L_i
  // are summed, and the direction, force and moment are formed once per distinct pair.
  struct Direction {
    double pitch, yaw;   // the gimbal pair
    double t;            // sum T_i
    Eigen::Vector3d tl;  // sum T_i L_i
  };
  constexpr int kDirections = 4;  // the roll-sign groups of 5.7.3.4.3 and one more
  std::array<Direction, kDirections> dirs;
  int count = 0;
  DirectionSums directions(cg_ft);
  // Without engine factors every engine gives thrust_per_engine_lbf (x * 1.0 == x exactly).
  const bool all_running = command.engine_factor.empty();
  double running = 0;  // sum of P_E(i), for the propellant flow
  const auto add_engine = [&](std::size_t i, double factor, double bp, double by) {
    const double t = all_running ? sum.thrust_per_engine_lbf : sum.thrust_per_engine_lbf * factor;
    running += factor;
    sum.thrust_total_lbf += t;
    int k = 0;
    while (k < count && !(dirs[k].pitch == bp && dirs[k].yaw == by)) ++k;
    if (k == kDirections) {  // more distinct pairs than kept: this engine on its own
      directions.add(bp, by, t, t * engines.positions_ft[i]);
      return;
    }
    if (k == count) dirs[count++] = {bp, by, 0.0, Eigen::Vector3d::Zero()};
    dirs[k].t += t;
    dirs[k].tl += t * engines.positions_ft[i];
  };
  const std::span<const double> pitch = command.pitch_gimbal_rad, yaw = command.yaw_gimbal_rad,
                                factor = command.engine_factor;
  const bool full = pitch.size() >= n && yaw.size() >= n && (all_running || factor.size() >= n);
  if (full && command.groups &&
      grouped_sum(*command.groups, pitch.first(n), yaw.first(n), command.by_group, directions,
                  sum)) {
    sum.mass_flow_slug_s = engines.mass_flow_slug_s() * command.throttle * command.groups->running;
    return sum;
  }
  if (full) {
    // Every span full (always, from the sequencer): no per-entry bounds tests.
    for (std::size_t i = 0; i < n; ++i)
      add_engine(i, all_running ? 1.0 : factor[i], pitch[i], yaw[i]);
  } else {
    for (std::size_t i = 0; i < n; ++i)
      add_engine(i, entry(factor, i, 1.0), entry(pitch, i, 0.0), entry(yaw, i, 0.0));
  }
  for (int k = 0; k < count; ++k) directions.add(dirs[k].pitch, dirs[k].yaw, dirs[k].t, dirs[k].tl);
  directions.write(sum);
  // mass_flow_slug_s(engines, command.throttle, command.engine_factor), its sum formed above.
  sum.mass_flow_slug_s = engines.mass_flow_slug_s() * command.throttle * running;
  return sum;
}

double mass_flow_slug_s(const EngineSet& engines, double throttle,
                        std::span<const double> engine_factor) {
  const std::size_t n = engines.positions_ft.size();
  double running = 0;  // sum of P_E(i)
  for (std::size_t i = 0; i < n; ++i) running += entry(engine_factor, i, 1.0);
  return engines.mass_flow_slug_s() * throttle * running;
}

// 5.4.2: A_BA = (T_BA + F_AB) / M_T, "converted to units of g's", EPT = A_L / |A_BA|. EPT scales
// the thrust only (5.4.3), so with large aerodynamic forces the limited acceleration is not
// exactly A_L; that is the seed's model and is kept.
ThrottleLimit thrust_limit_throttle(const EngineSet& engines,
                                    const Eigen::Vector3d& thrust_unlimited_body_lbf,
                                    const Eigen::Vector3d& aero_force_body_lbf, double mass_slug,
                                    double accel_limit_g) {
  ThrottleLimit out;
  if (!(mass_slug > 0)) return out;
  out.unlimited_accel_g =
      (thrust_unlimited_body_lbf + aero_force_body_lbf).norm() / mass_slug / kG0Fps2;
  if (accel_limit_g <= 0 || out.unlimited_accel_g <= accel_limit_g) return out;
  out.limited = true;
  out.throttle = accel_limit_g / out.unlimited_accel_g;
  if (out.throttle < engines.min_throttle) {
    out.throttle = engines.min_throttle;
    out.floor_binds = true;
  }
  return out;
}

}  // namespace lass
