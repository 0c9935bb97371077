#include "api/scenario_json.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "api/errors.h"
#include "api/free_flight_json.h"
#include "api/json_reader.h"
#include "api/vehicle_json.h"
#include "core/abort_targeting.h"
#include "core/constants.h"
#include "core/initia.h"
#include "core/sequencer.h"

namespace lass::api {
namespace {

using nlohmann::json;

// Table V, inertial pitch profile (seconds, radians), exactly as the seed prints it.
const std::vector<double> kTableVTime = {14, 20, 30, 40, 50, 60, 100, 120, 140, 180, 220, 240};
const std::vector<double> kTableVPitch = {-.02189,  -.06383,  -.10598,  -.15467,
                                          -.22454,  -.31066,  -.81915,  -1.04268,
                                          -1.21357, -1.41588, -1.56391, -1.59823};

LaunchScenario nominal() {
  LaunchScenario s;
  s.name = "nominal";
  s.pad_geodetic_latitude_rad = 28.5 * kDegToRad;  // Kennedy pad
  s.pad_longitude_rad = -80.6 * kDegToRad;
  s.inclination_rad = 55.0 * kDegToRad;
  s.beta_rad = -17.0 * kDegToRad;  // 5.2.2: near optimum for 55 deg
  // With beta = -17 deg the launch azimuth sets the angle between launch and orbit planes; 37.8
  // deg (the due azimuth for 55 deg is 40.7 deg) puts the orbit plane where the pitch-profile
  // flight, drifting east with the pad's velocity, arrives at GTPPCO, so E-guidance asks for
  // less than 3 deg of yaw (docs/nominal-launch.md, azimuth scan).
  s.launch_azimuth_rad = 37.8 * kDegToRad;
  s.perigee_altitude_ft = 50.0 * kFtPerNmi;
  s.apogee_altitude_ft = 100.0 * kFtPerNmi;
  s.perigee_phase_rad = 0.0;
  // Before the first row (14 s) the vehicle rises vertically: pitch 0 at t = 0.
  std::vector<double> t = {0.0}, p = {0.0};
  t.insert(t.end(), kTableVTime.begin(), kTableVTime.end());
  p.insert(p.end(), kTableVPitch.begin(), kTableVPitch.end());
  s.pitch_profile = Table1D(t, p, Extrapolation::kHold);
  return s;
}

std::string integrator_name(Integrator i) {
  return i == Integrator::kRk4 ? "rk4" : "lass";
}
std::string autopilot_name(AutopilotKind k) {
  return k == AutopilotKind::kConventional ? "conventional" : "ideal";
}

void check(JsonReader& r, const std::string& key, bool ok, double value, const std::string& rule) {
  if (!ok) r.fail(key, short_value(value) + ": " + rule);
}

json abort_to_json(const AbortConfig& a) {
  return json{
      {"enabled", a.enabled},
      {"time_s", a.time_s},
      {"mode", a.mode == AbortMode::kDownrange ? "downrange" : "launch_site"},
      {"landing_site",
       {{"name", a.site_name},
        {"lat_deg", a.site_lat_rad * kRadToDeg},
        {"lon_deg", a.site_lon_rad * kRadToDeg}}},
      {"open_loop_s", a.open_loop_s},
      {"open_loop_propellant_fraction", a.open_loop_propellant_fraction},
      {"max_radial_fraction", a.max_radial_fraction},
      {"vc_rate_deg_s", a.vc_rate_rad_s * kRadToDeg},
      {"roll_deg", a.roll_rad * kRadToDeg},
      {"intermediate_altitude_ft", a.intermediate_altitude_ft},
      {"terminal_energy",
       {{"velocity_fps", a.terminal_velocity_fps}, {"altitude_ft", a.terminal_altitude_ft}}},
      {"burnout_fit", {{"a0", a.fit_a0}, {"a1", a.fit_a1}, {"a2", a.fit_a2}}},
      {"success",
       {{"max_range_nmi", a.max_range_nmi},
        {"min_altitude_ft", a.min_altitude_ft},
        {"max_altitude_ft", a.max_altitude_ft},
        {"load_limit_g", a.load_limit_g}}}};
}

void read_abort(JsonReader& r, AbortConfig& a) {
  a.enabled = r.boolean_or("enabled", a.enabled);
  a.time_s = r.number_or("time_s", a.time_s);
  check(r, "time_s", a.time_s > 0, a.time_s, "must be after liftoff (> 0)");
  if (r.has("mode"))
    a.mode = r.one_of("mode", {"launch_site", "downrange"}) == "downrange" ? AbortMode::kDownrange
                                                                           : AbortMode::kLaunchSite;
  auto sub = [&](const std::string& key, auto&& read) {
    if (!r.has(key)) return;
    JsonReader x = r.object(key);
    if (x.is_object()) read(x);
    x.finish();
  };
  sub("landing_site", [&](JsonReader& ls) {
    a.site_name = ls.string_or("name", a.site_name);
    const double lat = ls.number_or("lat_deg", a.site_lat_rad * kRadToDeg);
    check(ls, "lat_deg", std::abs(lat) <= 90, lat, "must be between -90 and 90");
    const double lon = ls.number_or("lon_deg", a.site_lon_rad * kRadToDeg);
    check(ls, "lon_deg", std::abs(lon) <= 360, lon, "must be between -360 and 360");
    a.site_lat_rad = lat * kDegToRad;
    a.site_lon_rad = lon * kDegToRad;
  });
  a.intermediate_altitude_ft = r.number_or("intermediate_altitude_ft", a.intermediate_altitude_ft);
  check(r, "intermediate_altitude_ft", a.intermediate_altitude_ft > 50000,
        a.intermediate_altitude_ft, "must be above 50,000 ft");
  a.max_radial_fraction = r.number_or("max_radial_fraction", a.max_radial_fraction);
  check(r, "max_radial_fraction", a.max_radial_fraction > 0 && a.max_radial_fraction <= 1,
        a.max_radial_fraction, "must be in (0, 1]");
  a.open_loop_s = r.number_or("open_loop_s", a.open_loop_s);
  check(r, "open_loop_s", a.open_loop_s >= 0 && a.open_loop_s <= 600, a.open_loop_s,
        "must be between 0 and 600");
  a.open_loop_propellant_fraction =
      r.number_or("open_loop_propellant_fraction", a.open_loop_propellant_fraction);
  check(r, "open_loop_propellant_fraction",
        a.open_loop_propellant_fraction >= 0 && a.open_loop_propellant_fraction <= 1,
        a.open_loop_propellant_fraction, "must be in [0, 1] (0: TTDI only)");
  const double vc = r.number_or("vc_rate_deg_s", a.vc_rate_rad_s * kRadToDeg);
  check(r, "vc_rate_deg_s", vc > 0 && vc <= 90, vc, "must be in (0, 90]");
  a.vc_rate_rad_s = vc * kDegToRad;
  const double roll = r.number_or("roll_deg", a.roll_rad * kRadToDeg);
  check(r, "roll_deg", roll == 0 || roll == 180, roll, "must be 0 or 180 (5.9.1)");
  a.roll_rad = roll * kDegToRad;
  sub("terminal_energy", [&](JsonReader& te) {
    a.terminal_velocity_fps = te.number_or("velocity_fps", a.terminal_velocity_fps);
    check(te, "velocity_fps", a.terminal_velocity_fps > 0, a.terminal_velocity_fps,
          "must be positive");
    a.terminal_altitude_ft = te.number_or("altitude_ft", a.terminal_altitude_ft);
    check(te, "altitude_ft", a.terminal_altitude_ft > 0, a.terminal_altitude_ft,
          "must be positive");
  });
  sub("burnout_fit", [&](JsonReader& bf) {
    a.fit_a0 = bf.number_or("a0", a.fit_a0);
    a.fit_a1 = bf.number_or("a1", a.fit_a1);
    a.fit_a2 = bf.number_or("a2", a.fit_a2);
  });
  sub("success", [&](JsonReader& su) {
    a.max_range_nmi = su.number_or("max_range_nmi", a.max_range_nmi);
    check(su, "max_range_nmi", a.max_range_nmi > 0, a.max_range_nmi, "must be positive");
    a.min_altitude_ft = su.number_or("min_altitude_ft", a.min_altitude_ft);
    a.max_altitude_ft = su.number_or("max_altitude_ft", a.max_altitude_ft);
    check(su, "max_altitude_ft", a.max_altitude_ft > a.min_altitude_ft, a.max_altitude_ft,
          "must be above min_altitude_ft");
    a.load_limit_g = su.number_or("load_limit_g", a.load_limit_g);
    check(su, "load_limit_g", a.load_limit_g > 0, a.load_limit_g, "must be positive");
  });
}

// Abort rules that need the flight: the abort time within the powered ascent (from liftoff to
// the nominal insertion cut-off, found by flying the scenario without its abort), and a terminal
// energy state below the least energy TARGET's burnout can have (the curve fit at zero coast
// angle, at the intermediate-target altitude).
void check_abort(const LaunchScenario& s, const Vehicle& v, std::vector<FieldError>& errors);

}  // namespace

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<std::string> builtin_scenario_names() {
  std::vector<std::string> names = {"nominal", "abort-launch-site", "abort-downrange"};
  for (const auto& n : nesc_scenario_names()) names.push_back(n);  // free-flight check cases
  return names;
}

json scenario_to_json(const LaunchScenario& s, const std::string& vehicle_file) {
  std::vector<double> t = s.pitch_profile.x(), p = s.pitch_profile.y();
  return json{{"kind", "launch"},
              {"name", s.name},
              {"vehicle_file", vehicle_file},
              {"launch",
               {{"pad_lat_deg", s.pad_geodetic_latitude_rad * kRadToDeg},
                {"pad_lon_deg", s.pad_longitude_rad * kRadToDeg},
                {"pad_height_ft", s.pad_height_ft},
                {"azimuth_deg",
                 s.launch_azimuth_rad ? json(*s.launch_azimuth_rad * kRadToDeg) : json(nullptr)},
                {"beta_deg", s.beta_rad * kRadToDeg}}},
              {"orbit",
               {{"inclination_deg", s.inclination_rad * kRadToDeg},
                {"perigee_alt_nmi", s.perigee_altitude_ft / kFtPerNmi},
                {"apogee_alt_nmi", s.apogee_altitude_ft / kFtPerNmi},
                {"theta_pa_deg", s.perigee_phase_rad * kRadToDeg}}},
              {"guidance",
               {{"pitch_profile", {{"time_s", t}, {"pitch_rad", p}}},
                {"pitch_profile_cutoff_s", s.pitch_profile_cutoff_s},
                {"tgo_init_lead_s", s.tgo_init_lead_s},
                {"guidance_interval_s", s.guidance_interval_s}}},
              {"autopilot", autopilot_name(s.autopilot)},
              {"integrator", integrator_name(s.integrator)},
              {"minor_step_s", s.minor_step_s},
              {"sequence",
               {{"separation_delay_s", s.separation_delay_s},
                {"ignition_delay_s", s.ignition_delay_s},
                {"post_insertion_coast_s", s.post_insertion_coast_s},
                {"max_time_s", s.max_time_s},
                {"loss_of_control_error_deg", s.loss_of_control_error_rad * kRadToDeg},
                {"loss_of_control_persist_s", s.loss_of_control_persist_s}}},
              {"earth", {{"j2", s.earth.j2 != 0.0}}},
              {"abort", abort_to_json(s.abort)},
              {"sample_interval_s", s.sample_interval_s}};
}

json builtin_scenario(const std::string& name) {
  if (name == "nominal") return scenario_to_json(nominal(), "");
  if (name == "abort-launch-site") {
    // A booster-phase abort back to the pad (return to launch site, RTLS).
    LaunchScenario s = nominal();
    s.name = name;
    s.abort.enabled = true;
    s.abort.time_s = 110.0;
    s.abort.mode = AbortMode::kLaunchSite;
    s.abort.roll_rad = kPi;  // heads-up pitch-around: the orbiter rolls to 180 deg
    // Found by a scan (docs/aborts.md): the weighted open loop until the closed loop's velocity
    // to be gained is a quarter of what the propellant gives (the rest goes to the VC
    // pitch-around and the loft), so the burn ends at depletion near the target as the seed
    // intends; the closed-loop radial command limited to half the thrust acceleration.
    s.abort.open_loop_s = 5.0;
    s.abort.open_loop_propellant_fraction = 0.25;
    s.abort.max_radial_fraction = 0.5;
    return scenario_to_json(s, "");
  }
  if (name == "abort-downrange") {
    // An orbiter-phase abort to a site under the ground track: Naval Station Argentia,
    // Newfoundland, ~1,690 nmi down the 55 deg track from the pad (docs/aborts.md).
    LaunchScenario s = nominal();
    s.name = name;
    s.abort.enabled = true;
    s.abort.time_s = 245.0;
    s.abort.mode = AbortMode::kDownrange;
    s.abort.site_name = "Argentia, Newfoundland";
    s.abort.site_lat_rad = 47.29 * kDegToRad;
    s.abort.site_lon_rad = -53.98 * kDegToRad;
    // Found by a scan (docs/aborts.md). The orbiter is already at ~270,000 ft: an intermediate
    // target at 240,000 ft, the radial command limited to half the thrust, TTDI 5 s. The burn
    // ends on T_GO with ~560,000 lb of propellant aboard, so the fit is this vehicle's coasts at
    // 900,000 lb (`lass burnout-fit --weight-lb 900000 --from-fps 9000 --to-fps 21000
    // --samples 25`), and the heavy orbiter's glide crosses 100,000 ft near 3,500 ft/s.
    s.abort.intermediate_altitude_ft = 240000.0;
    s.abort.max_radial_fraction = 0.5;
    s.abort.open_loop_s = 5.0;
    s.abort.terminal_velocity_fps = 3500.0;
    s.abort.fit_a0 = 0.24077;
    s.abort.fit_a1 = 0.93563;
    s.abort.fit_a2 = -0.38781;
    return scenario_to_json(s, "");
  }
  if (is_nesc_scenario(name)) return nesc_scenario(name);
  std::string known;
  for (const auto& n : builtin_scenario_names()) known += (known.empty() ? "" : ", ") + n;
  throw ValidationError("scenario",
                        {{"", "\"" + name + "\": unknown scenario (built-in: " + known + ")"}});
}

LoadedScenario scenario_from_json(const json& doc, const std::string& source) {
  std::vector<FieldError> errors;
  if (!doc.is_object())
    throw ValidationError(source, {{"", short_value(doc) + ": a scenario must be a JSON object"}});
  LaunchScenario s = nominal();
  JsonReader root(doc, "", errors);
  if (root.has("kind"))
    root.one_of("kind", {"launch"});
  else
    root.string_or("kind", "launch");
  s.name = root.string_or("name", s.name);
  const std::string vehicle_file = root.string_or("vehicle_file", "");

  // A sub-object is optional; each of its members defaults independently.
  auto section = [&](const std::string& key, auto&& read) {
    if (!root.has(key)) {
      root.string_or(key, "");  // marks it as known
      return;
    }
    JsonReader r = root.object(key);
    if (r.is_object()) read(r);
    r.finish();
  };

  section("launch", [&](JsonReader& r) {
    s.pad_geodetic_latitude_rad =
        r.number_or("pad_lat_deg", s.pad_geodetic_latitude_rad * kRadToDeg) * kDegToRad;
    check(r, "pad_lat_deg", std::abs(s.pad_geodetic_latitude_rad) <= kPi / 2,
          s.pad_geodetic_latitude_rad * kRadToDeg, "must be between -90 and 90");
    s.pad_longitude_rad = r.number_or("pad_lon_deg", s.pad_longitude_rad * kRadToDeg) * kDegToRad;
    check(r, "pad_lon_deg", std::abs(s.pad_longitude_rad) <= 2 * kPi,
          s.pad_longitude_rad * kRadToDeg, "must be between -360 and 360");
    s.pad_height_ft = r.number_or("pad_height_ft", s.pad_height_ft);
    check(r, "pad_height_ft", s.pad_height_ft >= -1000 && s.pad_height_ft <= 30000, s.pad_height_ft,
          "must be between -1000 and 30000");
    if (r.has("azimuth_deg") && !r.node()["azimuth_deg"].is_null()) {
      const double az = r.number("azimuth_deg");
      check(r, "azimuth_deg", az >= 0 && az < 360, az, "must be in [0, 360)");
      s.launch_azimuth_rad = az * kDegToRad;
    } else {
      r.raw("azimuth_deg");
    }
    s.beta_rad = r.number_or("beta_deg", s.beta_rad * kRadToDeg) * kDegToRad;
    check(r, "beta_deg", std::abs(s.beta_rad) < kPi / 2, s.beta_rad * kRadToDeg,
          "must be between -90 and 90 (exclusive)");
  });
  section("orbit", [&](JsonReader& r) {
    s.inclination_rad = r.number_or("inclination_deg", s.inclination_rad * kRadToDeg) * kDegToRad;
    check(r, "inclination_deg", s.inclination_rad >= 0 && s.inclination_rad <= kPi,
          s.inclination_rad * kRadToDeg, "must be between 0 and 180");
    s.perigee_altitude_ft =
        r.number_or("perigee_alt_nmi", s.perigee_altitude_ft / kFtPerNmi) * kFtPerNmi;
    check(r, "perigee_alt_nmi", s.perigee_altitude_ft > 0, s.perigee_altitude_ft / kFtPerNmi,
          "must be positive");
    s.apogee_altitude_ft =
        r.number_or("apogee_alt_nmi", s.apogee_altitude_ft / kFtPerNmi) * kFtPerNmi;
    check(r, "apogee_alt_nmi", s.apogee_altitude_ft >= s.perigee_altitude_ft,
          s.apogee_altitude_ft / kFtPerNmi, "must not be below perigee_alt_nmi");
    s.perigee_phase_rad = r.number_or("theta_pa_deg", s.perigee_phase_rad * kRadToDeg) * kDegToRad;
    check(r, "theta_pa_deg", s.perigee_phase_rad >= 0 && s.perigee_phase_rad < kPi,
          s.perigee_phase_rad * kRadToDeg, "must be in [0, 180)");
  });
  section("guidance", [&](JsonReader& r) {
    if (r.has("pitch_profile")) {
      JsonReader pp = r.object("pitch_profile");
      const std::size_t before = errors.size();
      const auto t = pp.increasing("time_s", 2);
      const auto p = pp.numbers("pitch_rad", 2);
      if (errors.size() == before && t.size() != p.size())
        pp.fail("pitch_rad", std::to_string(p.size()) + " values: must match the " +
                                 std::to_string(t.size()) + " time_s break points");
      if (errors.size() == before && !t.empty() && t.front() < 0)
        pp.fail("time_s/0", short_value(t.front()) + ": must not be negative");
      pp.finish();
      if (errors.size() == before) s.pitch_profile = Table1D(t, p, Extrapolation::kHold);
    }
    s.pitch_profile_cutoff_s = r.number_or("pitch_profile_cutoff_s", s.pitch_profile_cutoff_s);
    check(r, "pitch_profile_cutoff_s", s.pitch_profile_cutoff_s > 0, s.pitch_profile_cutoff_s,
          "must be positive");
    s.tgo_init_lead_s = r.number_or("tgo_init_lead_s", s.tgo_init_lead_s);
    check(r, "tgo_init_lead_s", s.tgo_init_lead_s >= 0, s.tgo_init_lead_s, "must not be negative");
    s.guidance_interval_s = r.number_or("guidance_interval_s", s.guidance_interval_s);
    check(r, "guidance_interval_s", s.guidance_interval_s > 0 && s.guidance_interval_s <= 10,
          s.guidance_interval_s, "must be in (0, 10]");
  });
  if (root.has("autopilot"))
    s.autopilot = root.one_of("autopilot", {"ideal", "conventional"}) == "conventional"
                      ? AutopilotKind::kConventional
                      : AutopilotKind::kIdeal;
  if (root.has("integrator"))
    s.integrator =
        root.one_of("integrator", {"lass", "rk4"}) == "rk4" ? Integrator::kRk4 : Integrator::kSeed;
  s.minor_step_s = root.number_or("minor_step_s", s.minor_step_s);
  check(root, "minor_step_s", s.minor_step_s > 0 && s.minor_step_s <= 1, s.minor_step_s,
        "must be in (0, 1]");
  if (s.minor_step_s > 0 && s.guidance_interval_s > 0) {
    const double n = s.guidance_interval_s / s.minor_step_s;
    check(root, "minor_step_s", std::abs(n - std::round(n)) < 1e-9 && n >= 1, s.minor_step_s,
          "must divide guidance_interval_s into a whole number of minor cycles");
  }
  section("sequence", [&](JsonReader& r) {
    s.separation_delay_s = r.number_or("separation_delay_s", s.separation_delay_s);
    check(r, "separation_delay_s", s.separation_delay_s >= 0, s.separation_delay_s,
          "must not be negative");
    s.ignition_delay_s = r.number_or("ignition_delay_s", s.ignition_delay_s);
    check(r, "ignition_delay_s", s.ignition_delay_s >= 0, s.ignition_delay_s,
          "must not be negative");
    s.post_insertion_coast_s = r.number_or("post_insertion_coast_s", s.post_insertion_coast_s);
    check(r, "post_insertion_coast_s",
          s.post_insertion_coast_s >= 0 && s.post_insertion_coast_s <= 86400,
          s.post_insertion_coast_s, "must be between 0 and 86400");
    s.max_time_s = r.number_or("max_time_s", s.max_time_s);
    check(r, "max_time_s", s.max_time_s > 0 && s.max_time_s <= 86400, s.max_time_s,
          "must be in (0, 86400]");
    const double loc =
        r.number_or("loss_of_control_error_deg", s.loss_of_control_error_rad * kRadToDeg);
    check(r, "loss_of_control_error_deg", loc > 0 && loc <= 180, loc, "must be in (0, 180]");
    s.loss_of_control_error_rad = loc * kDegToRad;
    s.loss_of_control_persist_s =
        r.number_or("loss_of_control_persist_s", s.loss_of_control_persist_s);
    check(r, "loss_of_control_persist_s", s.loss_of_control_persist_s >= 0,
          s.loss_of_control_persist_s, "must not be negative");
  });
  section("earth", [&](JsonReader& r) {
    if (r.boolean_or("j2", false)) s.earth.j2 = 1.08262668e-3;  // EGM96 J2
  });
  section("abort", [&](JsonReader& r) { read_abort(r, s.abort); });
  s.sample_interval_s = root.number_or("sample_interval_s", s.sample_interval_s);
  check(root, "sample_interval_s", s.sample_interval_s > 0, s.sample_interval_s,
        "must be positive");
  root.finish();

  // Cross-field rules: the inclination must be reachable from the pad latitude, and INITIA must
  // find an orbit plane through S-hat for the given azimuth and beta.
  if (errors.empty()) {
    const double lat_c = std::atan((1 - s.earth.flattening) * (1 - s.earth.flattening) *
                                   std::tan(s.pad_geodetic_latitude_rad));
    if (!due_azimuth_for_inclination(lat_c, s.inclination_rad)) {
      std::ostringstream msg;
      msg << short_value(s.inclination_rad * kRadToDeg) << ": unreachable from the launch latitude "
          << s.pad_geodetic_latitude_rad * kRadToDeg
          << " deg (an orbit's inclination must be at least the pad latitude and at most 180 deg "
             "minus it)";
      errors.push_back({"/orbit/inclination_deg", msg.str()});
    } else {
      InitiaInput in;
      in.pad_latitude_rad = lat_c;
      in.pad_longitude_rad = s.pad_longitude_rad;
      in.pad_height_ft = s.pad_height_ft;
      in.launch_azimuth_rad =
          s.launch_azimuth_rad.value_or(*due_azimuth_for_inclination(lat_c, s.inclination_rad));
      in.inclination_rad = s.inclination_rad;
      in.beta_rad = s.beta_rad;
      in.perigee_altitude_ft = s.perigee_altitude_ft;
      in.apogee_altitude_ft = s.apogee_altitude_ft;
      in.perigee_phase_rad = s.perigee_phase_rad;
      const InitiaOutcome out = initia(in, s.earth);
      if (!out.result)
        errors.push_back({"/launch/azimuth_deg",
                          "INITIA finds no orbit plane for this azimuth, "
                          "beta and inclination: " +
                              out.error});
    }
  }
  if (!errors.empty()) throw ValidationError(source, errors);

  LoadedScenario out;
  out.scenario = s;
  try {
    out.vehicle = vehicle_file.empty() ? load_builtin_vehicle() : load_vehicle(vehicle_file);
  } catch (const ValidationError& e) {
    std::vector<FieldError> ve;
    for (const auto& fe : e.errors())
      ve.push_back({"/vehicle_file",
                    e.source() + ": " + (fe.path.empty() ? "/" : fe.path) + ": " + fe.message});
    throw ValidationError(source, ve);
  }
  if (s.abort.enabled) {
    check_abort(s, out.vehicle, errors);
    if (!errors.empty()) throw ValidationError(source, errors);
  }
  out.canonical = scenario_to_json(s, vehicle_file);
  out.hash = fnv1a_hex(out.canonical.dump());
  return out;
}

namespace {

void check_abort(const LaunchScenario& s, const Vehicle& v, std::vector<FieldError>& errors) {
  const AbortConfig& a = s.abort;
  const double unit = burnout_velocity_unit_fps(s.earth, a.intermediate_altitude_ft);
  const double v_bo_min = std::max(0.0, a.fit_a0) * unit;
  const double e_burnout = 0.5 * v_bo_min * v_bo_min + kG0Fps2 * a.intermediate_altitude_ft;
  const double e_terminal =
      0.5 * a.terminal_velocity_fps * a.terminal_velocity_fps + kG0Fps2 * a.terminal_altitude_ft;
  if (e_terminal >= e_burnout) {
    std::ostringstream msg;
    msg << "velocity " << a.terminal_velocity_fps << " ft/s at " << a.terminal_altitude_ft
        << " ft: the terminal energy state must be below the burnout energy (" << v_bo_min
        << " ft/s at " << a.intermediate_altitude_ft << " ft)";
    errors.push_back({"/abort/terminal_energy", msg.str()});
  }
  LaunchScenario nominal_flight = s;
  nominal_flight.abort.enabled = false;
  nominal_flight.post_insertion_coast_s = 0;
  const SimulationResult r = simulate(v, nominal_flight);
  const double end = r.insertion ? r.insertion->t_s : r.end_t_s;
  if (!(a.time_s > 0 && a.time_s < end)) {
    std::ostringstream msg;
    msg << a.time_s << ": the abort time must lie within the powered flight (0, " << end
        << ") s of this scenario";
    errors.push_back({"/abort/time_s", msg.str()});
  }
}

}  // namespace

LoadedScenario load_scenario(const std::string& path) {
  json doc;
  try {
    if (path == "-") {
      doc = json::parse(std::cin);
    } else {
      std::ifstream in(path);
      if (!in) throw ValidationError(path, {{"", "cannot open the file for reading"}});
      doc = json::parse(in);
    }
  } catch (const json::exception& e) {  // parse_error; out_of_range for 1e400 (docs/fuzzing.md)
    throw ValidationError(path == "-" ? "<stdin>" : path,
                          {{"", std::string("malformed JSON: ") + e.what()}});
  }
  return scenario_from_json(doc, path == "-" ? "<stdin>" : path);
}

}  // namespace lass::api
