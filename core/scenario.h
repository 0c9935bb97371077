#pragma once
// The inputs of one LASS launch run (Table II of INITIA, Table IV of GUIDAN, the master control
// data of FUN), in core units. api/scenario_json.h reads and writes it as JSON with units in the
// names and every default written out.

#include <optional>
#include <string>
#include <vector>

#include "core/constants.h"
#include "core/earth.h"
#include "core/eom.h"
#include "core/table.h"
#include "core/wind.h"

namespace lass {

enum class AutopilotKind { kIdeal, kConventional };  // KAUT: AUTOP1 + ACC, or AUTOP2 + Z2

// KLPDR, and the two modes the seed does not have: abort to orbit (E-guidance to a lower orbit
// on what is left) and auto (the abort-mode determinator, core/abort_modes.h, picks one of the
// others by fast-time flights at the abort time).
enum class AbortMode { kLaunchSite, kDownrange, kOrbit, kAuto };

// What fails at ABTT. Booster shutdown (5.1): before separation the booster engines go off and
// the separation sequence follows; after separation nothing fails (a commanded abort). Orbiter
// engine out: one of the orbiter's engines fails (valid once the orbiter has ignited).
enum class AbortFailure { kBoosterShutdown, kOrbiterEngineOut };

// A candidate landing site of the determinator: TLAT (geocentric on SRMEAN) and TLONG, kept in
// the degrees they are given in so that a site picked and written back reads as the same bits.
struct AbortSite {
  std::string name;
  double lat_deg = 0, lon_deg = 0;
};

// The abort of 5.1 and 5.9: commanded at ABTT; before separation the booster engines are shut
// off and the normal separation sequence follows; ABGUID steers the orbiter to TARGET's
// intermediate target, PBC flies it to the terminal energy state.
struct AbortConfig {
  bool enabled = false;
  double time_s = 150.0;  // ABTT
  AbortMode mode = AbortMode::kLaunchSite;
  AbortFailure failure = AbortFailure::kBoosterShutdown;
  std::string site_name = "KSC Shuttle Landing Facility";
  double site_lat_rad = 28.615 * kDegToRad;    // TLAT
  double site_lon_rad = -80.695 * kDegToRad;   // TLONG
  double open_loop_s = 20.0;                   // TTDI: weighted open-loop guidance after the abort
  double open_loop_propellant_fraction = 0.0;  // > 0: ... then until |V_GG| = this x propellant dV
  double max_radial_fraction = 1.0;            // closed-loop radial command limit, fraction of A_T
  double vc_rate_rad_s = 2.5 * kDegToRad;  // theta_m: VC turn rate, inside the autopilot 3 deg/s
  double roll_rad = 0.0;                   // commanded Euler roll, 0 or pi
  // The atmospheric part (docs/models/abort-guidance.md): above high_q_psf (> 0) the thrust is
  // flown within max_q_alpha / q of the air-relative velocity at the held roll; the burn is
  // throttled to hold max_q_psf (> 0). 0: off, the seed's law (the scenario table's defaults,
  // api/scenario_fields.cpp, turn them on).
  double high_q_psf = 0.0;
  double max_q_alpha_psf_rad = 0.0;  // ... with q x alpha at most this (0: alpha = 0)
  double max_q_psf = 0.0;
  double intermediate_altitude_ft = 200000.0;  // TARGET: R_D = |R_LS| + this (5.9.2)
  double terminal_velocity_fps = 2000.0;       // V_PB of the terminal energy state
  double terminal_altitude_ft = 100000.0;      // H_PB
  double fit_a0 = 0.06236, fit_a1 = 2.47813, fit_a2 = -3.4733;  // Figure 22, alpha_E = 50 deg
  double max_range_nmi = 50.0;  // success: terminal state within this of the site
  double min_altitude_ft = 100000.0, max_altitude_ft = 150000.0;  // and in this window
  double load_limit_g = 2.5;                                      // orbiter normal load limit
  // Abort to orbit: E-guidance to this orbit (INITIA's insertion targets at the scenario's
  // theta_PA); success = an orbit with at least this perigee.
  double orbit_perigee_altitude_ft = 50.0 * kFtPerNmi, orbit_apogee_altitude_ft = 60.0 * kFtPerNmi;
  std::vector<AbortSite> sites;  // the determinator's candidate sites (auto)
};

struct LaunchScenario {
  std::string name = "nominal";

  // INITIA (Table II)
  double pad_geodetic_latitude_rad = 0;  // SLATI
  double pad_longitude_rad = 0;          // SLONGI, east positive
  double pad_height_ft = 0;
  std::optional<double> launch_azimuth_rad;  // SLAZI; empty: the due azimuth for the inclination
  double inclination_rad = 0;                // SINCI
  double beta_rad = 0;                       // SVEII
  double perigee_altitude_ft = 0;            // SPERH
  double apogee_altitude_ft = 0;             // SAPOH
  double perigee_phase_rad = 0;              // STHETA

  // GUIDAN (Table IV)
  Table1D pitch_profile;                  // GTA(12): time s -> inertial pitch rad (Table V)
  double pitch_profile_cutoff_s = 212.0;  // GTPPCO
  double tgo_init_lead_s = 6.0;           // T_GO initialised this long before GTPPCO (5.3.2)

  // FUN: rates, sequencing, termination
  double guidance_interval_s = 1.0;  // major cycle (GDT)
  double minor_step_s = 0.2;         // EOM / AERO / autopilot cycle
  AutopilotKind autopilot = AutopilotKind::kIdeal;
  Integrator integrator = Integrator::kSeed;
  double separation_delay_s = 2.0;  // KC11: booster cut-off to separation
  double ignition_delay_s = 2.0;    // KC12: separation to orbiter ignition
  double post_insertion_coast_s = 60.0;
  double max_time_s = 1500.0;
  double loss_of_control_error_rad = 0.5236;  // attitude error that ends a run (30 deg) ...
  double loss_of_control_persist_s = 20.0;    // ... when it persists this long
  double sample_interval_s = 2.0;             // READO: every other major cycle

  EarthModel earth = EarthModel::lass_default();
  WindProfile wind;            // calm by default
  double density_scale = 1.0;  // ATMOS3's density times this (a dispersion's knob)
  AbortConfig abort;
};

}  // namespace lass
