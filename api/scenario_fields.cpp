// The field tables of the two scenario kinds (docs/scenario.md). The launch table holds the
// nominal's values as its defaults; the reader (api/scenario_json.cpp) fills absent fields from
// it and checks the rules written here, the canonical writer writes every row.
#include <stdexcept>

#include "api/document_fields.h"
#include "core/constants.h"

namespace lass::api {

using nlohmann::json;
using T = FieldType;

const FieldSpec& launch_scenario_field(const std::string& path) {
  for (const auto& f : launch_scenario_fields())
    if (f.path == path) return f;
  throw std::logic_error("no scenario field " + path);
}

const std::vector<double>& table_v_time_s() {
  static const std::vector<double> t = {14, 20, 30, 40, 50, 60, 100, 120, 140, 180, 220, 240};
  return t;
}
const std::vector<double>& table_v_pitch_rad() {
  static const std::vector<double> p = {-.02189, -.06383,  -.10598,  -.15467,  -.22454,  -.31066,
                                        -.81915, -1.04268, -1.21357, -1.41588, -1.56391, -1.59823};
  return p;
}
double pitch_deg_to_rad(double deg) {
  return deg / kRadToDeg;
}

namespace {

// The physical ranges of the launch table (docs/scenario.md, "Ranges"). Times within the ascent
// (delays, lead times, cut-offs, the abort time, break points): the vehicle burns out by ~425 s,
// so 1,000 s is past any event of a powered flight. Durations: a day, the longest run. Orbits: a
// perigee below 50 nmi (the nominal's) decays within a revolution, 2,000 nmi is the top of low
// earth orbit, far beyond this vehicle. Altitudes of the abort (targets, windows, the terminal
// state): 1,000,000 ft (~165 nmi), above the nominal's apogee; speeds below 30,000 ft/s (insertion
// is ~25,800). The burnout fit gives V_BO in units of circular velocity over coast angles below ~1
// rad: its coefficients are of order one, |a| <= 100 is generous. A miss distance of half the
// earth's circumference (10,800 nmi) is anywhere on it. Pitch: a turn either way.
constexpr double kMaxAscentS = 1000;
constexpr double kMaxRunS = 86400;
constexpr double kMinOrbitNmi = 50, kMaxOrbitNmi = 2000;
constexpr double kMaxAltitudeFt = 1.0e6;
constexpr double kMaxSpeedFps = 30000;
constexpr double kMaxFit = 100;
constexpr double kMaxRangeNmi = 10800;
// A dispersed or overridden number: any value of the documents' fields (thrust 1e6 lbf, weights
// 1e7 lb) with room; the field's own rule then holds the case.
constexpr double kMaxStudyValue = 1e12;

// The nominal's pitch profile: before Table V's first row (14 s) the vehicle rises vertically,
// pitch 0 at t = 0.
json nominal_pitch_profile() {
  json t = json::array({0.0}), p = json::array({0.0});
  for (const double x : table_v_time_s()) t.push_back(x);
  for (const double x : table_v_pitch_rad()) p.push_back(x * kRadToDeg);
  return {{"time_s", t}, {"pitch_deg", p}};
}

std::vector<FieldSpec> launch_fields() {
  return {
      one_of("kind", {"launch"}, "scenario kind (absent: a launch)").def("launch"),
      field("name", T::kString, "label").def("nominal"),
      field("vehicle_file", T::kString,
            "vehicle data file; empty = the built-in data/vehicles/lass-161c.json (over HTTP it "
            "must be empty)")
          .def(""),
      field("launch", T::kObject, "the pad and the launch plane (INITIA, Table II)"),
      field("launch/pad_lat_deg", T::kNumber,
            "geodetic pad latitude SLATI; converted to geocentric for INITIA")
          .between(-90, 90)
          .def(28.5),
      field("launch/pad_lon_deg", T::kNumber, "pad longitude SLONGI, east positive")
          .between(-360, 360)
          .def(-80.6),
      field("launch/pad_height_ft", T::kNumber, "pad height").between(-1000, 30000).def(0.0),
      // 37.8 deg (the due azimuth for 55 deg is 40.7 deg) with beta = -17 deg puts the orbit
      // plane where the pitch-profile flight, drifting east with the pad's velocity, arrives at
      // GTPPCO, so E-guidance asks for less than 3 deg of yaw (docs/nominal-launch.md).
      field("launch/azimuth_deg", T::kNumber,
            "launch azimuth SLAZI; null = the due azimuth for the inclination (delta i = 0). "
            "INITIA must find an orbit plane for it, beta and the inclination")
          .range(0, false, 360, true)
          .null_ok()
          .def(37.8),
      field("launch/beta_deg", T::kNumber,
            "SVEII, central angle from the pad to the launch/orbit plane intersection (-17: "
            "near optimum for 55 deg, 5.2.2)")
          .range(-90, true, 90, true)
          .def(-17.0),
      field("orbit", T::kObject, "the target orbit (INITIA, Table II)"),
      field("orbit/inclination_deg", T::kNumber,
            "SINCI; at least the pad latitude and at most 180 deg minus it")
          .between(0, 180)
          .def(55.0),
      field("orbit/perigee_alt_nmi", T::kNumber, "SPERH, above the mean radius SRMEAN")
          .between(kMinOrbitNmi, kMaxOrbitNmi)
          .def(50.0),
      field("orbit/apogee_alt_nmi", T::kNumber,
            "SAPOH, above the mean radius; not below perigee_alt_nmi")
          .between(kMinOrbitNmi, kMaxOrbitNmi)
          .def(100.0),
      field("orbit/theta_pa_deg", T::kNumber, "STHETA, insertion true anomaly")
          .range(0, false, 180, true)
          .def(0.0),
      field("guidance", T::kObject, "GUIDAN (Table IV)"),
      field("guidance/pitch_profile", T::kObject,
            "inertial pitch profile GMT/GTA, held beyond its ends; both arrays, of one length, "
            "when given. Default: Table V (seed radians, converted once to degrees) with (0, 0) "
            "prepended")
          .def(nominal_pitch_profile()),
      field("guidance/pitch_profile/time_s", T::kNumbers, "break points, strictly increasing")
          .between(0, kMaxAscentS)
          .items(2)
          .req(),
      field("guidance/pitch_profile/pitch_deg", T::kNumbers,
            "inertial pitch at each break point (one per time_s)")
          .between(-360, 360)
          .items(2)
          .req(),
      field("guidance/pitch_profile_cutoff_s", T::kNumber, "GTPPCO")
          .range(0, true, kMaxAscentS, false)
          .def(212.0),
      field("guidance/tgo_init_lead_s", T::kNumber, "T_GO initialised this long before GTPPCO")
          .between(0, kMaxAscentS)
          .def(6.0),
      field("guidance/guidance_interval_s", T::kNumber, "major cycle (GUIDAN rate)")
          .range(0, true, 10, false)
          .def(1.0),
      one_of("autopilot", {"ideal", "conventional"},
             "`ideal` (AUTOP1 + ACC) or `conventional` (AUTOP2 + Z2; the ideal autopilot "
             "serves as pseudo-RCS with engines off)")
          .def("ideal"),
      one_of("integrator", {"lass", "rk4"}, "`lass` (the seed's scheme of 5.4.3) or `rk4`")
          .def("lass"),
      field("minor_step_s", T::kNumber,
            "EOM/AERO/autopilot step; must divide guidance_interval_s into whole cycles; "
            "max_time_s / minor_step_s within the work budget")
          .range(0, true, 1, false)
          .def(0.2),
      field("sequence", T::kObject, "FUN: sequencing and termination"),
      field("sequence/separation_delay_s", T::kNumber, "KC11: booster cut-off to separation")
          .between(0, kMaxAscentS)
          .def(2.0),
      field("sequence/ignition_delay_s", T::kNumber, "KC12: separation to orbiter ignition")
          .between(0, kMaxAscentS)
          .def(2.0),
      field("sequence/post_insertion_coast_s", T::kNumber,
            "coast after insertion before the run ends")
          .between(0, kMaxRunS)
          .def(60.0),
      field("sequence/max_time_s", T::kNumber,
            "time limit; with minor_step_s and sample_interval_s within the work budget "
            "(docs/api.md, Limits)")
          .range(0, true, kMaxRunS, false)
          .def(1500.0),
      field("sequence/loss_of_control_error_deg", T::kNumber,
            "attitude error that ends a run when it persists")
          .range(0, true, 180, false)
          .def(30.0),
      field("sequence/loss_of_control_persist_s", T::kNumber, "... this long")
          .between(0, kMaxRunS)
          .def(20.0),
      field("earth", T::kObject, "the earth model"),
      field("earth/j2", T::kBoolean, "J2 gravity (EGM96 J2) instead of the seed's inverse square")
          .def(false),
      field("wind", T::kObject,
            "winds aloft (the seed's limitation 2 removed): a horizontal profile over altitude "
            "(geometric; a free flight's geodetic height), linear between break points and held "
            "beyond them; the aerodynamics fly the air-relative velocity (alpha, beta, Mach, q "
            "include the wind). Empty or all-zero speeds: calm, the no-wind flight bit for bit"),
      field("wind/altitude_ft", T::kNumbers, "break points, strictly increasing")
          .between(-1000, kMaxAltitudeFt)
          .def(json::array()),
      field("wind/speed_fps", T::kNumbers, "wind speed at each break point (one per altitude)")
          .between(0, 1000)
          .def(json::array()),
      field("wind/from_deg", T::kNumbers,
            "meteorological direction the wind blows FROM, clockwise from north, at each break "
            "point; interpolated as written (no wrap at 360)")
          .between(-720, 720)
          .def(json::array()),
      field("wind/speed_scale", T::kNumber, "every speed times this (a dispersion's knob)")
          .between(0, 10)
          .def(1.0),
      field("wind/from_offset_deg", T::kNumber, "every direction turned by this")
          .between(-360, 360)
          .def(0.0),
      field("atmosphere", T::kObject, "the atmosphere (ATMOS3, US Standard Atmosphere 1962)"),
      field("atmosphere/density_scale", T::kNumber,
            "ATMOS3's density times this (a dispersion's knob; 1: the standard atmosphere)")
          .between(0.5, 1.5)
          .def(1.0),
      field("insertion_tolerance", T::kObject,
            "a launch succeeds (a Monte Carlo row's success) when its insertion is within these "
            "of INITIA's target and no structural limit was exceeded"),
      field("insertion_tolerance/velocity_fps", T::kNumber, "|V| - target")
          .range(0, true, kMaxSpeedFps, false)
          .def(10.0),
      field("insertion_tolerance/altitude_ft", T::kNumber, "altitude - target")
          .range(0, true, kMaxAltitudeFt, false)
          .def(2000.0),
      field("insertion_tolerance/flight_path_deg", T::kNumber, "inertial flight-path angle")
          .range(0, true, 90, false)
          .def(0.1),
      field("insertion_tolerance/inclination_deg", T::kNumber, "")
          .range(0, true, 180, false)
          .def(0.1),
      field("vehicle_overrides", T::kObjects,
            "numbers written into the vehicle document before it is read (what a Monte Carlo "
            "case scenario carries); each path must name a number there")
          .def(json::array()),
      field("vehicle_overrides/path", T::kString,
            "JSON pointer into the vehicle document, e.g. "
            "/configurations/mated/engines/thrust_vac_lbf"),
      field("vehicle_overrides/value", T::kNumber, "").between(-kMaxStudyValue, kMaxStudyValue),
      field("dispersions", T::kObject,
            "a Monte Carlo study of this scenario (`lass montecarlo`, POST /api/studies; "
            "docs/montecarlo.md); a single run flies the nominal values"),
      field("dispersions/seed", T::kInteger, "the study's seed").at_least(0).def(1),
      field("dispersions/cases", T::kInteger, "number of cases").between(1, 100000).def(100),
      field("dispersions/parameters", T::kObjects,
            "the dispersed parameters; every path must exist and hold a number")
          .def(json::array()),
      field("dispersions/parameters/path", T::kString,
            "JSON pointer: /scenario/... into this document (defaults written out), "
            "/vehicle/... into the vehicle document it flies")
          .req(),
      one_of("dispersions/parameters/distribution", {"normal", "uniform", "choice"}, "").req(),
      field("dispersions/parameters/sigma", T::kNumber, "normal: 1 sigma, absolute")
          .between(0, kMaxStudyValue),
      field("dispersions/parameters/sigma_fraction", T::kNumber,
            "normal: 1 sigma as a fraction of |nominal| (exactly one of sigma, sigma_fraction)")
          .between(0, 10),
      field("dispersions/parameters/truncate_sigma", T::kNumber,
            "normal: values beyond this many sigma are redrawn; absent: not truncated")
          .between(1, 10),
      field("dispersions/parameters/low", T::kNumber, "uniform: [low, high)")
          .between(-kMaxStudyValue, kMaxStudyValue),
      field("dispersions/parameters/high", T::kNumber, "uniform")
          .between(-kMaxStudyValue, kMaxStudyValue),
      field("dispersions/parameters/values", T::kNumbers, "choice: equally likely values")
          .between(-kMaxStudyValue, kMaxStudyValue),
      field("abort", T::kObject, "the abort (5.1, 5.9; docs/aborts.md)"),
      field("abort/enabled", T::kBoolean, "fly an abort").def(false),
      field("abort/time_s", T::kNumber,
            "ABTT, abort command time since liftoff; must lie within the powered flight")
          .range(0, true, kMaxAscentS, false)
          .def(150.0),
      one_of("abort/mode", {"launch_site", "downrange", "orbit", "auto"},
             "KLPDR: `launch_site` (a return with the VC pitch-around, to the landing site), "
             "`downrange` (on to the landing site), `orbit` (abort to orbit: E-guidance to "
             "orbit_target), or `auto` (the abort-mode determinator flies every candidate of "
             "`sites` in fast time at the abort time and flies the pick; docs/aborts.md)")
          .def("launch_site"),
      one_of("abort/failure", {"booster_shutdown", "orbiter_engine_out"},
             "what fails at ABTT: `booster_shutdown` (before separation the booster engines go "
             "off, then KC11 / KC12; after separation nothing fails), `orbiter_engine_out` (one "
             "of the orbiter's engines; the abort time must follow the orbiter's ignition)")
          .def("booster_shutdown"),
      field("abort/orbit_target", T::kObject,
            "abort to orbit: the lower safe orbit flown to; success = perigee at least this"),
      field("abort/orbit_target/perigee_alt_nmi", T::kNumber, "above SRMEAN")
          .range(0, true, kMaxAltitudeFt / kFtPerNmi, false)
          .def(50.0),
      field("abort/orbit_target/apogee_alt_nmi", T::kNumber, "not below perigee_alt_nmi")
          .range(0, true, kMaxAltitudeFt / kFtPerNmi, false)
          .def(60.0),
      field("abort/sites", T::kObjects,
            "mode auto: the candidate landing sites; empty = the built-in list "
            "(data/sites/landing-sites.json, geodetic latitudes turned geocentric)")
          .def(nlohmann::json::array()),
      field("abort/sites/name", T::kString, "label"),
      field("abort/sites/lat_deg", T::kNumber, "TLAT, geocentric").between(-90, 90),
      field("abort/sites/lon_deg", T::kNumber, "TLONG, east positive").between(-360, 360),
      field("abort/landing_site", T::kObject, "TLAT, TLONG (geocentric on SRMEAN)"),
      field("abort/landing_site/name", T::kString, "label").def("KSC Shuttle Landing Facility"),
      field("abort/landing_site/lat_deg", T::kNumber, "TLAT").between(-90, 90).def(28.615),
      field("abort/landing_site/lon_deg", T::kNumber, "TLONG").between(-360, 360).def(-80.695),
      field("abort/open_loop_s", T::kNumber, "TTDI: weighted open loop this long after the abort")
          .between(0, 600)
          .def(20.0),
      field("abort/open_loop_propellant_fraction", T::kNumber,
            "> 0: the open loop lasts (at least TTDI and) until the closed loop's |V_GG| reaches "
            "this fraction of the velocity the remaining propellant gives; 0: TTDI alone")
          .between(0, 1)
          .def(0.0),
      field("abort/max_radial_fraction", T::kNumber,
            "closed-loop radial command (eqs 11/12) limited to this fraction of A_T; 1 = the "
            "seed's law")
          .range(0, true, 1, false)
          .def(1.0),
      field("abort/vc_rate_deg_s", T::kNumber,
            "theta_m per second, the Figure 19 VC turn rate (return to launch site)")
          .range(0, true, 90, false)
          .def(2.5),
      one_of("abort/roll_deg", {0.0, 180.0}, "commanded Euler roll (5.9.1)").def(0.0),
      field("abort/high_q_psf", T::kNumber,
            "atmospheric part: above this dynamic pressure (and before the loop closes) body X is "
            "flown within max_q_alpha_psf_deg / q of the air-relative velocity at the roll held "
            "from the abort; the roll and the pitch-around wait for q to fall; 0: off")
          .between(0, 2000)
          .def(100.0),
      field("abort/max_q_alpha_psf_deg", T::kNumber,
            "high-q phase: the open loop's direction is turned back to within this / q of the "
            "air-relative velocity (q alpha limit); 0: alpha = beta = 0")
          .between(0, 20000)
          .def(2000.0),
      field("abort/max_q_psf", T::kNumber,
            "the abort burn is throttled to hold the dynamic pressure at or below this (never "
            "below the engines' min_throttle); 0: no limit")
          .between(0, 2000)
          .def(500.0),
      field("abort/intermediate_altitude_ft", T::kNumber,
            "TARGET: R_D = |R_LS| + this (also H_BO of the burnout fit)")
          .range(50000, true, kMaxAltitudeFt, false)
          .def(200000.0),
      field("abort/terminal_energy", T::kObject,
            "PBC's terminal energy state V_PB, H_PB; must lie below the burnout energy"),
      field("abort/terminal_energy/velocity_fps", T::kNumber, "V_PB")
          .range(0, true, kMaxSpeedFps, false)
          .def(2000.0),
      field("abort/terminal_energy/altitude_ft", T::kNumber, "H_PB")
          .range(0, true, kMaxAltitudeFt, false)
          .def(100000.0),
      field("abort/burnout_fit", T::kObject,
            "Figure 22 curve fit V_BO/unit = a0 + a1 theta_C + a2 theta_C^2 (alpha_E = 50 deg); "
            "`lass burnout-fit` re-derives it for the vehicle"),
      field("abort/burnout_fit/a0", T::kNumber, "").between(-kMaxFit, kMaxFit).def(0.06236),
      field("abort/burnout_fit/a1", T::kNumber, "").between(-kMaxFit, kMaxFit).def(2.47813),
      field("abort/burnout_fit/a2", T::kNumber, "").between(-kMaxFit, kMaxFit).def(-3.4733),
      field("abort/success", T::kObject, "the success criteria"),
      field("abort/success/max_range_nmi", T::kNumber,
            "success: terminal state within this of the site ...")
          .range(0, true, kMaxRangeNmi, false)
          .def(50.0),
      field("abort/success/min_altitude_ft", T::kNumber, "... in this altitude window ...")
          .between(0, kMaxAltitudeFt)
          .def(100000.0),
      field("abort/success/max_altitude_ft", T::kNumber, "... (above min_altitude_ft) ...")
          .between(0, kMaxAltitudeFt)
          .def(150000.0),
      field("abort/success/load_limit_g", T::kNumber,
            "... with the post-burnout normal load within this")
          .range(0, true, 100, false)
          .def(2.5),
      field("sample_interval_s", T::kNumber,
            "READO sample interval; max_time_s / sample_interval_s within the work budget")
          .range(0, true, kMaxRunS, false)
          .def(2.0),
  };
}

// The physical ranges of the free-flight table: planets from a small moon to a few earths
// (radius 1e6..1e8 ft, mu up to 1e18 ft^3/s^2, a day of at least six minutes: 1 deg/s), bodies
// up to a fully fuelled heavy launcher (1e7 slug, 1e12 slug ft^2, 1e5 ft^2 of reference area),
// dimensionless force coefficients of order one (|C| <= 100; drag does not push), damping
// derivatives up to 1,000 per radian, speeds below escape from the earth (50,000 ft/s each
// way), rates below ten turns a second.
std::vector<FieldSpec> free_flight_fields() {
  auto number = [](const std::string& path, const std::string& meaning) {
    return field(path, T::kNumber, meaning);
  };
  constexpr double kInertia = 1e12, kCoefficient = 100, kDamping = 1000;
  std::vector<FieldSpec> f = {
      one_of("kind", {"free_flight"}, "scenario kind").req(),
      field("name", T::kString, "label"),
      field("earth", T::kObject, "the planet; each constant defaults to the model's"),
      one_of("earth/model", {"wgs84_j2", "round_rotating", "round_fixed"},
             "WGS-84 with J2, or the round earth rotating or fixed (the NESC planets)"),
      number("earth/radius_ft", "equatorial radius").between(1e6, 1e8),
      number("earth/flattening", "").range(0, false, 0.1, true),
      number("earth/mu_ft3_s2", "gravitational parameter").range(0, true, 1e18, false),
      number("earth/rotation_deg_s", "rotation rate (WGS-84: 0.004178073)").between(-1, 1),
      number("earth/j2", "").range(-0.01, true, 0.01, true),
      one_of("atmosphere", {"us1976", "us1962"}, "standard atmosphere"),
      field("body", T::kObject, "the rigid body"),
      number("body/mass_slug", "").range(0, true, 1e7, false),
      field("body/inertia_slug_ft2", T::kObject,
            "moments and products (positive integrals); the principal moments must be positive "
            "and each at most the sum of the other two"),
      number("body/inertia_slug_ft2/ixx", "").range(0, true, kInertia, false),
      number("body/inertia_slug_ft2/iyy", "").range(0, true, kInertia, false),
      number("body/inertia_slug_ft2/izz", "").range(0, true, kInertia, false),
      number("body/inertia_slug_ft2/ixy", "").between(-kInertia, kInertia),
      number("body/inertia_slug_ft2/ixz", "").between(-kInertia, kInertia),
      number("body/inertia_slug_ft2/iyz", "").between(-kInertia, kInertia),
      field("body/reference", T::kObject, "aerodynamic reference area and lengths"),
      number("body/reference/area_ft2", "").between(0, 1e5),
      number("body/reference/span_ft", "").between(0, 1e4),
      number("body/reference/chord_ft", "").between(0, 1e4),
      field("body/aero", T::kObject,
            "constant coefficients: CD along -V_air, CL normal to it in the body X-Z plane, CY "
            "along body Y; damping per radian of p b/2V, q c/2V, r b/2V"),
      number("body/aero/cd", "").between(0, kCoefficient),
      number("body/aero/cl", "").between(-kCoefficient, kCoefficient),
      number("body/aero/cy", "").between(-kCoefficient, kCoefficient),
      number("body/aero/clp", "").between(-kDamping, kDamping),
      number("body/aero/cmq", "").between(-kDamping, kDamping),
      number("body/aero/cnr", "").between(-kDamping, kDamping),
      field("initial", T::kObject, "the initial state"),
      number("initial/lat_deg", "geodetic latitude (exclusive: local north is undefined at a pole)")
          .range(-90, true, 90, true),
      number("initial/lon_deg", "").between(-360, 360),
      number("initial/altitude_msl_ft", "above the ellipsoid").between(-16000, 3.0e7),
      field("initial/v_ned_fps", T::kNumbers, "earth-relative velocity, local north, east, down")
          .between(-50000, 50000)
          .items(3, 3),
      field("initial/euler_ned_deg", T::kObject, "3-2-1 attitude from local NED"),
      number("initial/euler_ned_deg/yaw", "").between(-360, 360),
      number("initial/euler_ned_deg/pitch", "").between(-90, 90),
      number("initial/euler_ned_deg/roll", "").between(-360, 360),
      field("initial/pqr_deg_s", T::kNumbers, "body rates relative to inertial space")
          .between(-3600, 3600)
          .items(3, 3),
      number("duration_s",
             "with step_s and sample_interval_s within the work budget (docs/api.md, "
             "Limits)")
          .range(0, true, 86400, false),
      one_of("integrator", {"rk4", "rk4_euler", "lass"},
             "RK4 on the quaternion, RK4 on the Euler angles, or the seed's scheme"),
      number("step_s", "duration_s / step_s within the work budget").range(0, true, 1, false),
      number("sample_interval_s",
             "a whole number of steps; duration_s / sample_interval_s "
             "within the work budget")
          .range(0, true, 86400, false),
  };
  // The launch scenario's wind block, as it is (one set of rows and rules for both).
  for (const FieldSpec& w : launch_scenario_fields())
    if (w.path == "wind" || w.path.rfind("wind/", 0) == 0) f.push_back(w);
  return f;
}

}  // namespace

const std::vector<FieldSpec>& launch_scenario_fields() {
  static const std::vector<FieldSpec> f = launch_fields();
  return f;
}

const std::vector<FieldSpec>& free_flight_scenario_fields() {
  static const std::vector<FieldSpec> f = free_flight_fields();
  return f;
}

}  // namespace lass::api
