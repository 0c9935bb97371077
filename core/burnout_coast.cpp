// Burnout coasts for TARGET's Figure 22 fit (5.9.2).

#include "core/burnout_coast.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/aero.h"
#include "core/atmosphere.h"

namespace lass {

namespace {

// Planar point mass: radius, speed, flight-path angle, central angle.
using State = std::array<double, 4>;

struct Loads {
  double lift_accel = 0, drag_accel = 0, normal_load_g = 0;
};

Loads loads_at(const AeroTables& aero, const BurnoutCoastConfig& c, double altitude_ft, double v,
               double alpha) {
  Loads l;
  const double h_m = altitude_ft * kMPerFt;
  if (!(h_m < 700000.0)) return l;  // above ATMOS3's top: vacuum
  const AtmosphereProperties atm = dimensional(atmos3(std::max(h_m, -5000.0)));
  const double q_s_over_m = 0.5 * atm.density_slug_ft3 * v * v * c.reference_area_ft2 / c.mass_slug;
  const AeroCoefficients k = aero_coefficients(
      aero, alpha / kDegToRad, 0.0, v / atm.speed_of_sound_fps, Eigen::Vector3d::Zero(), v);
  // Body X forward, Z down; the air flows along -V at alpha in the X-Z plane.
  const double sa = std::sin(alpha), ca = std::cos(alpha);
  l.lift_accel = (k.cx * sa - k.cz * ca) * q_s_over_m;
  l.drag_accel = (-k.cx * ca - k.cz * sa) * q_s_over_m;
  l.normal_load_g = -k.cz * q_s_over_m / kG0Fps2;  // A_N of PBC: -F_z / (m g0)
  return l;
}

State derivative(const AeroTables& aero, const BurnoutCoastConfig& c, const State& s,
                 double alpha) {
  const double r = s[0], v = s[1], gamma = s[2];
  const Loads l = loads_at(aero, c, r - c.earth.mean_radius_ft, v, alpha);
  const double grav = c.earth.mu_ft3_s2 / (r * r);
  const double cg = std::cos(gamma);
  return {v * std::sin(gamma), -l.drag_accel - grav * std::sin(gamma),
          (l.lift_accel - grav * cg + v * v * cg / r) / v, v * cg / r};
}

}  // namespace

BurnoutCoastConfig burnout_coast_config(const Vehicle& vehicle) {
  BurnoutCoastConfig c;
  c.mass_slug = vehicle.orbiter_dry_weight_lb / kG0Fps2;
  c.reference_area_ft2 = vehicle.orbiter.aero.reference.area_ft2;
  return c;
}

BurnoutCoast fly_burnout_coast(const AeroTables& aero, const BurnoutCoastConfig& c,
                               double v_bo_fps) {
  BurnoutCoast out;
  const double re = c.earth.mean_radius_ft;
  State s{re + c.burnout_altitude_ft, v_bo_fps, 0.0, 0.0};
  double alpha = c.pbc_alpha_law ? c.pbc.alpha_high_rad : c.alpha_e_rad;
  PbcConfig pbc = c.pbc;
  pbc.cycle_s = c.step_s;
  const double dt = c.step_s;
  for (double t = 0; t <= c.max_time_s; t += dt) {
    const double h = s[0] - re;
    const Loads l = loads_at(aero, c, h, s[1], alpha);
    out.max_normal_load_g = std::max(out.max_normal_load_g, l.normal_load_g);
    out.time_s = t;
    out.altitude_ft = h;
    out.velocity_fps = s[1];
    out.theta_rad = s[3];
    const double v_energy = energy_equivalent_velocity(h, pbc.terminal_velocity_fps,
                                                       pbc.terminal_altitude_ft, pbc.gravity_fps2);
    if (v_energy > 0.0 && s[1] <= v_energy) {
      out.reached = true;
      return out;
    }
    if (h < c.floor_altitude_ft || !std::isfinite(h)) return out;
    if (c.pbc_alpha_law) alpha = pbc_alpha_command(pbc, h, alpha, s[2], l.normal_load_g);
    // Classical RK4 with alpha held over the step.
    const State k1 = derivative(aero, c, s, alpha);
    State m;
    for (int i = 0; i < 4; ++i) m[i] = s[i] + 0.5 * dt * k1[i];
    const State k2 = derivative(aero, c, m, alpha);
    for (int i = 0; i < 4; ++i) m[i] = s[i] + 0.5 * dt * k2[i];
    const State k3 = derivative(aero, c, m, alpha);
    for (int i = 0; i < 4; ++i) m[i] = s[i] + dt * k3[i];
    const State k4 = derivative(aero, c, m, alpha);
    for (int i = 0; i < 4; ++i) s[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  return out;
}

BurnoutFitDerivation derive_burnout_fit(const AeroTables& aero, const BurnoutCoastConfig& c,
                                        double v_min_fps, double v_max_fps, int samples) {
  BurnoutFitDerivation d;
  d.velocity_unit_fps = burnout_velocity_unit_fps(c.earth, c.burnout_altitude_ft);
  const int n = std::max(samples, 1);
  for (int i = 0; i < n; ++i) {
    d.speeds_fps.push_back(n == 1 ? v_min_fps : v_min_fps + (v_max_fps - v_min_fps) * i / (n - 1));
    d.coasts.push_back(fly_burnout_coast(aero, c, d.speeds_fps.back()));
  }
  std::vector<double> angles;
  for (const BurnoutCoast& k : d.coasts)
    angles.push_back(k.reached ? k.theta_rad : std::numeric_limits<double>::quiet_NaN());
  d.fit = fit_burnout_points(d.speeds_fps, angles, d.velocity_unit_fps);
  return d;
}

}  // namespace lass
