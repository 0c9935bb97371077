// AUTOPI engine gimbal model (5.7.3.4.1-5.7.3.4.4) and AUTOP2's thrust-through-CG bias (5.8.1).
#include "core/gimbal.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>

#include "core/small_angle_trig.h"

namespace lass {
namespace {

constexpr double kOnPlaneFt = 1e-6;

double thrust_of(std::span<const double> t, std::size_t i) {
  return i < t.size() ? t[i] : 0.0;
}

// x with R sin(x + phi) = c, R = hypot(a, b), phi = atan2(b, a): solves a sin x + b cos x = c.
// Clamps c / R to [-1, 1] and reports it; R == 0 gives x = 0 (unreachable unless c == 0).
double solve_sin_cos(double a, double b, double c, bool& unreachable) {
  const double r = std::hypot(a, b);
  if (!(r > 0)) {
    unreachable = unreachable || c != 0;
    return 0;
  }
  double s = c / r;
  if (s > 1 || s < -1) {
    unreachable = true;
    s = std::clamp(s, -1.0, 1.0);
  }
  return std::asin(s) - std::atan2(b, a);
}

// Thrust-weighted lever arms of each roll-sign group g = s + 1 (s = -1, 0, +1): the moment
// equations depend on the engines only through these sums.
struct GroupSums {
  std::array<double, 3> ty{}, tz{}, td{};  // sum T y', sum T z', sum T d per group
  double sum_d = 0, sum_z = 0;             // over all engines
  double total = 0;                        // sum T
};

// Newton's method on the three moment equations of the header (the pitch of group g is
// bP + s bR). Returns the iterations taken, 0 when it did not converge; then `inverse` holds the
// last iteration's inverse Jacobian (the next solve's carry, GimbalAngles).
int solve_newton(const GroupSums& g, const Eigen::Vector3d& m, const GimbalOptions& o, double& bp,
                 double& by, double& br, Eigen::Matrix3d& inverse) {
  for (int k = 1; k <= o.newton_iterations; ++k) {
    double sp, cp, sy, cy, sr, cr;
    small_angle_sin_cos(bp, sp, cp);
    small_angle_sin_cos(by, sy, cy);
    small_angle_sin_cos(br, sr, cr);
    // sin and cos of bP - bR, bP, bP + bR by the angle sums.
    const double sn[3] = {sp * cr - cp * sr, sp, sp * cr + cp * sr};
    const double cs[3] = {cp * cr + sp * sr, cp, cp * cr - sp * sr};
    // Per group: T y' sin, T y' cos, M_Y's and its derivative's terms; summed over the groups,
    // and weighted by s = -1, 0, +1 (group 2 less group 0).
    double a[3], b[3], zc3[3], w3[3];
    for (std::size_t i = 0; i < 3; ++i) {
      a[i] = g.ty[i] * sn[i];
      b[i] = g.ty[i] * cs[i];
      zc3[i] = g.tz[i] * cs[i] - g.td[i] * sn[i];
      w3[i] = -g.tz[i] * sn[i] - g.td[i] * cs[i];
    }
    const double py = a[0] + a[1] + a[2], pyg = a[2] - a[0];
    const double cyy = b[0] + b[1] + b[2], cyg = b[2] - b[0];
    const double zc = zc3[0] + zc3[1] + zc3[2];
    const double w = w3[0] + w3[1] + w3[2], wg = w3[2] - w3[0];
    const Eigen::Vector3d residual(-cy * py - sy * g.sum_z - m.x(), cy * zc - m.y(),
                                   -sy * g.sum_d - cy * cyy - m.z());
    Eigen::Matrix3d jac;                                  // rows M_X, M_Y, M_Z; columns bP, bY, bR
    jac << -cy * cyy, sy * py - cy * g.sum_z, -cy * cyg,  //
        cy * w, -sy * zc, cy * wg,                        //
        cy * py, -cy * g.sum_d + sy * cyy, cy * pyg;
    // Cramer's rule by the adjugate: J^-1 = adj(J) / det J, with the cofactors as cross
    // products of the columns.
    const Eigen::Vector3d c0 = jac.col(1).cross(jac.col(2)), c1 = jac.col(2).cross(jac.col(0)),
                          c2 = jac.col(0).cross(jac.col(1));
    const double det = jac.col(0).dot(c0);
    // Singular against the columns' scale (|det| = product of the norms for orthogonal ones),
    // compared squared: no square roots.
    if (!(det * det > 1e-24 * jac.col(0).squaredNorm() * c0.squaredNorm())) return 0;
    const double inv_det = 1.0 / det;  // for the step and, once converged, the carry
    const Eigen::Vector3d step =
        Eigen::Vector3d(c0.dot(residual), c1.dot(residual), c2.dot(residual)) * inv_det;
    bp -= step.x();
    by -= step.y();
    br -= step.z();
    if (!std::isfinite(bp + by + br)) return 0;
    if (step.cwiseAbs().maxCoeff() <= o.newton_step_rad) {
      inverse << c0.transpose(), c1.transpose(), c2.transpose();
      inverse *= inv_det;
      return k;
    }
  }
  return 0;
}

}  // namespace

int roll_sign(const Eigen::Vector3d& engine_position_ft) {
  const double y = engine_position_ft.y();
  return y > kOnPlaneFt ? 1 : (y < -kOnPlaneFt ? -1 : 0);
}

namespace {

// The common angles bP, bY, bR for the moment m: Newton from `start` when asked for and it
// converges, else the sweeps of 5.7.3.4.1-5.7.3.4.3.
void solve_common(const GroupSums& g, const Eigen::Vector3d& moment_ftlbf,
                  const GimbalOptions& options, const GimbalAngles* start, GimbalSolution& out) {
  double bp = 0, by = 0, br = 0;
  Eigen::Matrix3d inverse = Eigen::Matrix3d::Zero();
  if (start && options.iterations > 1 && options.yaw_factor == 1.0) {
    // The start carried to this moment by the inverse Jacobian where it was found (zero: none).
    const Eigen::Vector3d carry = start->angles_per_moment * (moment_ftlbf - start->moment_ftlbf);
    bp = start->pitch_rad + carry.x();
    by = start->yaw_rad + carry.y();
    br = start->roll_rad + carry.z();
    out.newton_iterations = solve_newton(g, moment_ftlbf, options, bp, by, br, inverse);
    // The sweeps' branch: every angle within a quarter turn (a Newton step can leave it only
    // for a moment at the edge of what the thrust can give).
    constexpr double kQuarter = 1.5707963267948966;
    if (std::abs(bp) >= kQuarter || std::abs(by) >= kQuarter || std::abs(br) >= kQuarter)
      out.newton_iterations = 0;
    if (out.newton_iterations == 0) bp = by = br = 0;
  }
  const double mx = moment_ftlbf.x(), my = moment_ftlbf.y(), mz = moment_ftlbf.z();
  // The roll sums of 5.7.3.4.3 (see the roll step): Y1 = sum_{s != 0} T y',
  // Y0 = sum_{s = 0} T y', Ys = sum T s y'.
  const double y1 = g.ty[0] + g.ty[2], y0 = g.ty[1], ys = g.ty[2] - g.ty[0];
  const int sweeps = out.newton_iterations > 0 ? 0 : std::max(1, options.iterations);
  double cy = sweeps > 0 ? std::cos(by) : 1.0;  // cos bY of the latest yaw, sweep to sweep
  for (int k = 0; k < sweeps; ++k) {
    out.moment_unreachable = {};
    const double bp_old = bp, by_old = by, br_old = br;
    // 5.7.3.4.1 pitch: M_Y = cos bY [A cos bP - B sin bP]. With the roll differential s_i bR in
    // each engine's angle, A = sum T (z' cos(s bR) - d sin(s bR)), B = sum T (z' sin(s bR) +
    // d cos(s bR)); with bR = 0 these are the seed's A = sum T_i (Z_i - Z_cg), B = sum T_i X_cg.
    // Writing A cos x - B sin x = -(B sin x - A cos x) gives bP = atan2(A, B) - asin(M_Y / R),
    // the seed's asin(A / R) - asin(M_Y / R) (atan2 keeps the quadrant when B < 0).
    // s is -1, 0 or +1: cos(s bR) = cos bR (1 for s = 0), sin(s bR) = s sin bR, so A and B
    // follow from the groups' sums.
    const double cr = std::cos(br), sr = std::sin(br);
    const double a = (g.tz[0] + g.tz[2]) * cr + (g.td[0] - g.td[2]) * sr + g.tz[1];
    const double b = (g.td[0] + g.td[2]) * cr + (g.tz[2] - g.tz[0]) * sr + g.td[1];
    bp = solve_sin_cos(b, -a, -my / cy, out.moment_unreachable[1]);

    // 5.7.3.4.2 yaw: M_Z = -[sum T d] sin bY - [sum T y' cos bPT] cos bY. The OCR prints
    // sum M_Z = F_TX (Y_i - Y_cg) + F_TY X_cg, the negative of r x F for these force signs
    // (its bY is positive for a nose-left force); the consistent form is solved here.
    const double cp = std::cos(bp), sp = std::sin(bp);
    const double ay = g.ty[0] * std::cos(bp - br) + g.ty[1] * cp + g.ty[2] * std::cos(bp + br);
    by = options.yaw_factor * solve_sin_cos(g.sum_d, ay, -mz, out.moment_unreachable[2]);

    // 5.7.3.4.3 / 5.7.3.4.4 roll by differential pitch: M_X = -cos bY sum T y' sin(bP + s bR)
    // - sin bY sum T z' (the second term is M_XFY, the roll from the yaw gimbal). Expanded,
    // sum T y' sin(bP + s bR) = sin bP (cos bR Y1 + Y0) + cos bP sin bR Ys (Ys = sum T |y'| for
    // Y_CG = 0, the seed's denominator F_Ti |Y_i - Y_cg|).
    cy = std::cos(by);
    const double sy = std::sin(by);
    const double target = -(mx + sy * g.sum_z) / cy - sp * y0;
    br = solve_sin_cos(cp * ys, sp * y1, target, out.moment_unreachable[0]);
    const double change =
        std::max({std::abs(bp - bp_old), std::abs(by - by_old), std::abs(br - br_old)});
    if (change <= options.tolerance_rad) break;
  }
  out.pitch_common_rad = bp;
  out.yaw_common_rad = by;
  out.roll_differential_rad = br;
  out.next_start = {bp, by, br, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()};
  if (out.newton_iterations > 0) {
    out.next_start.moment_ftlbf = moment_ftlbf;
    out.next_start.angles_per_moment = inverse;
  }
}

// Each engine's angles within the gimbal limit: bP + s bR for its group (three values), bY.
// present: bit g set when some engine is in group g.
void limit_per_engine(const EngineSet& engines, const signed char* group, unsigned present,
                      GimbalSolution& out) {
  const double lim = engines.gimbal_limit_rad;
  const bool limited = lim > 0;
  const auto limit = [&](double x, bool& saturated) {
    saturated = limited && std::abs(x) > lim;
    return saturated ? std::copysign(lim, x) : x;
  };
  const double bp = out.pitch_common_rad, br = out.roll_differential_rad;
  std::array<bool, 3> saturated;
  const std::array<double, 3> pitch = {limit(bp - br, saturated[0]), limit(bp, saturated[1]),
                                       limit(bp + br, saturated[2])};
  const double yaw = limit(out.yaw_common_rad, out.yaw_saturated);
  const std::size_t n = static_cast<std::size_t>(out.count);  // a local: group may alias out
  for (std::size_t u = 0; u < n; ++u) out.pitch_rad[u] = pitch[static_cast<std::size_t>(group[u])];
  std::fill_n(out.yaw_rad.begin(), n, yaw);
  for (unsigned k = 0; k < 3; ++k)
    if ((present >> k & 1u) && saturated[k]) out.pitch_saturated = true;
}

}  // namespace

EngineGroups engine_groups(const EngineSet& engines, std::span<const double> engine_factor) {
  EngineGroups g;
  const int n = engines.count();
  if (n > kMaxEngines) return g;
  g.count = n;
  for (int i = 0; i < n; ++i) {
    const std::size_t u = static_cast<std::size_t>(i);
    const Eigen::Vector3d& p = engines.positions_ft[u];
    const double f = u < engine_factor.size() ? engine_factor[u] : 1.0;
    const int k = roll_sign(p) + 1;
    g.group[u] = static_cast<signed char>(k);
    g.present |= 1u << k;
    if (g.first[static_cast<std::size_t>(k)] < 0) g.first[static_cast<std::size_t>(k)] = i;
    g.weight[static_cast<std::size_t>(k)] += f;
    g.weighted_position_ft[static_cast<std::size_t>(k)] += f * p;
    g.running += f;
  }
  if (!engine_factor.empty())
    g.lone = lone_running_engine(engine_factor.first(static_cast<std::size_t>(n)));
  return g;
}

GimbalSolution solve_gimbals(const EngineSet& engines, std::span<const double> thrust_lbf,
                             const Eigen::Vector3d& cg_ft, const Eigen::Vector3d& moment_ftlbf,
                             const GimbalOptions& options, const GimbalAngles* start) {
  GimbalSolution out;
  const int n = engines.count();
  if (n > kMaxEngines) {
    out.too_many_engines = true;
    return out;
  }
  out.count = n;
  std::array<signed char, kMaxEngines> group;
  unsigned present = 0;  // bit g: some engine is in group g
  double total = 0, sum_d = 0, sum_z = 0;
  // The roll-sign groups' sums, accumulated without indexing by the sign (which would chain
  // every engine's additions through memory): over all engines, weighted by s, and by |s|.
  double ty = 0, tz = 0, ty_s = 0, tz_s = 0, td_s = 0, ty_a = 0, tz_a = 0, td_a = 0;
  for (int i = 0; i < n; ++i) {
    const std::size_t u = static_cast<std::size_t>(i);
    const Eigen::Vector3d& p = engines.positions_ft[u];
    const double t = thrust_of(thrust_lbf, u);
    const int sign = roll_sign(p);
    group[u] = static_cast<signed char>(sign + 1);
    present |= 1u << (sign + 1);
    const double s = sign, abs_s = s * s;
    const double t_d = t * (cg_ft.x() - p.x()), t_y = t * (p.y() - cg_ft.y()),
                 t_z = t * (p.z() - cg_ft.z());
    total += t;
    sum_d += t_d;
    sum_z += t_z;
    ty += t_y;
    tz += t_z;
    ty_s += s * t_y;
    tz_s += s * t_z;
    td_s += s * t_d;
    ty_a += abs_s * t_y;
    tz_a += abs_s * t_z;
    td_a += abs_s * t_d;
  }
  if (!(total > 0)) return out;
  GroupSums g;  // group g = s + 1: s = +1 takes (|s| + s) / 2, s = -1 (|s| - s) / 2, s = 0 the rest
  g.ty = {(ty_a - ty_s) / 2, ty - ty_a, (ty_a + ty_s) / 2};
  g.tz = {(tz_a - tz_s) / 2, tz - tz_a, (tz_a + tz_s) / 2};
  g.td = {(td_a - td_s) / 2, sum_d - td_a, (td_a + td_s) / 2};
  g.sum_d = sum_d;
  g.sum_z = sum_z;
  g.total = total;
  solve_common(g, moment_ftlbf, options, start, out);
  limit_per_engine(engines, group.data(), present, out);
  return out;
}

GimbalSolution solve_gimbals(const EngineSet& engines, const EngineGroups& groups,
                             double thrust_lbf, const Eigen::Vector3d& cg_ft,
                             const Eigen::Vector3d& moment_ftlbf, const GimbalOptions& options,
                             const GimbalAngles* start) {
  GimbalSolution out;
  const int n = engines.count();
  if (n > kMaxEngines) {
    out.too_many_engines = true;
    return out;
  }
  assert(groups.count == n);
  out.count = n;
  // sum T_i (L_i - CG) over a group = T (sum P_E L_i - CG sum P_E).
  GroupSums g;
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Vector3d arm =
        thrust_lbf * (groups.weighted_position_ft[k] - groups.weight[k] * cg_ft);
    g.td[k] = -arm.x();  // d = X_CG - x
    g.ty[k] = arm.y();
    g.tz[k] = arm.z();
  }
  g.total = thrust_lbf * groups.running;
  if (!(g.total > 0)) return out;
  g.sum_d = g.td[0] + g.td[1] + g.td[2];
  g.sum_z = g.tz[0] + g.tz[1] + g.tz[2];
  solve_common(g, moment_ftlbf, options, start, out);
  limit_per_engine(engines, groups.group.data(), groups.present, out);
  return out;
}

ThrustThroughCg thrust_through_cg(const EngineSet& engines, std::span<const double> thrust_lbf,
                                  const Eigen::Vector3d& cg_ft) {
  const std::size_t n = engines.positions_ft.size();
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) total += thrust_of(thrust_lbf, i);
  double sd = 0, sy = 0, sz = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = total > 0 ? thrust_of(thrust_lbf, i) : 1.0;
    const Eigen::Vector3d& p = engines.positions_ft[i];
    sd += w * (cg_ft.x() - p.x());
    sy += w * (p.y() - cg_ft.y());
    sz += w * (p.z() - cg_ft.z());
  }
  ThrustThroughCg out;
  // M_Y = A cos bP - B sin bP = 0 and M_Z = -B sin bY - cos bP (sum T y') cos bY = 0.
  out.pitch_rad = std::atan2(sz, sd);
  out.yaw_rad = std::atan2(-std::cos(out.pitch_rad) * sy, sd);
  return out;
}

int lone_running_engine(std::span<const double> thrust_lbf) {
  if (thrust_lbf.size() < 2) return -1;
  int index = -1;
  for (std::size_t i = 0; i < thrust_lbf.size(); ++i) {
    if (!(thrust_lbf[i] > 0)) continue;
    if (index >= 0) return -1;  // a second one runs (the usual case: stop looking)
    index = static_cast<int>(i);
  }
  return index;
}

}  // namespace lass
