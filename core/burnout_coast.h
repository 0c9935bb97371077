#pragma once
// The coasts behind TARGET's Figure 22 fit (5.9.2): the central angle an unpowered orbiter covers
// from the intermediate target (burnout at H_BO, flight-path angle 0) to PBC's terminal energy
// state, flown with the loaded vehicle's own orbiter aerodynamics and burnout mass. The seed
// takes the fit from Reference 4's curves for another vehicle; flying these coasts and fitting
// them (fit_burnout_curve) makes the targeting match the vehicle simulated.
//
// The coast is a trimmed point mass (the ideal autopilot holds the commanded alpha; bank 0, in
// the plane of the trajectory) over a spherical, non-rotating earth, velocities relative to the
// landing site as the fit's V_BO is. Lift and drag come from COEFO's body coefficients at the
// flight Mach. Angle of attack: constant alpha_E (the seed's fit), or PBC's own law (50 deg above
// 220,000 ft, 25 deg - gamma_R below, load relief), the law the abort actually flies.

#include <vector>

#include "core/abort_targeting.h"
#include "core/earth.h"
#include "core/post_burnout.h"
#include "core/vehicle.h"

namespace lass {

struct BurnoutCoastConfig {
  EarthModel earth = EarthModel::lass_default();  // mu and SRMEAN; rotation ignored
  double mass_slug = 0;                           // orbiter at burnout
  double reference_area_ft2 = 0;                  // S of the orbiter tables
  double burnout_altitude_ft = 200000.0;          // H_BO = TARGET's intermediate altitude
  bool pbc_alpha_law = false;                     // false: constant alpha_E
  double alpha_e_rad = 50.0 * kDegToRad;
  PbcConfig pbc;               // terminal energy state (V_PB, H_PB) and, if used, the alpha law
  double step_s = 0.5;         // RK4 step; alpha is commanded once per step
  double max_time_s = 5000.0;  // a coast that has not reached the terminal state by then fails
  double floor_altitude_ft = 30000.0;  // below it without the terminal state: not reached
};

struct BurnoutCoast {
  bool reached = false;  // the energy test was met
  double theta_rad = 0;  // central angle covered (THETC of the fit)
  double time_s = 0;
  double altitude_ft = 0;   // at the end
  double velocity_fps = 0;  // at the end
  double max_normal_load_g = 0;
};

// One coast from burnout speed v_bo_fps.
BurnoutCoast fly_burnout_coast(const AeroTables& orbiter_aero, const BurnoutCoastConfig& config,
                               double v_bo_fps);

// Figure 22 re-derived: coasts at `samples` burnout speeds evenly spaced in [v_min, v_max]
// fitted by fit_burnout_curve in the unit of TARGET (burnout_velocity_unit_fps at H_BO). Coasts
// that never reach the terminal state are left out of the fit (reached = false in `coasts`).
struct BurnoutFitDerivation {
  BurnoutFitResult fit;
  double velocity_unit_fps = 0;
  std::vector<double> speeds_fps;
  std::vector<BurnoutCoast> coasts;
};
BurnoutFitDerivation derive_burnout_fit(const AeroTables& orbiter_aero,
                                        const BurnoutCoastConfig& config, double v_min_fps,
                                        double v_max_fps, int samples);

// The loaded vehicle's coast configuration: burnout with the ascent propellant gone.
BurnoutCoastConfig burnout_coast_config(const Vehicle& vehicle);

}  // namespace lass
