#include "api/scenario_json.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "api/document_fields.h"
#include "api/errors.h"
#include "api/fields.h"
#include "api/free_flight_json.h"
#include "api/json_reader.h"
#include "api/limits.h"
#include "api/powered_flight_cache.h"
#include "api/result_strings.h"
#include "api/sites_json.h"
#include "api/vehicle_json.h"
#include "core/abort_targeting.h"
#include "core/constants.h"
#include "core/initia.h"
#include "core/sequencer.h"

namespace lass::api {
namespace {

using nlohmann::json;

// The built-in scenarios other than the nominal (whose values are the table's defaults): the
// fields they change, in interface units as they print.
// The range's design wind (docs/montecarlo.md, "The design wind"): a synthetic profile shaped
// like the 95th-percentile scalar wind speed envelopes of NASA-HDBK-1001 for the Cape (not their
// table): ~15 ft/s at the surface rising to a jet-stream peak of 250 ft/s (76 m/s) at 42,000 ft,
// falling to 60 ft/s by 75,000 ft; from the west, the jet stream's prevailing direction there.
json design_wind() {
  const json altitude = {0.0,     1000.0,  5000.0,  15000.0, 25000.0,  35000.0,
                         42000.0, 48000.0, 60000.0, 75000.0, 100000.0, 150000.0};
  const json speed = {15.0, 30.0, 60.0, 120.0, 180.0, 230.0, 250.0, 230.0, 120.0, 60.0, 40.0, 40.0};
  return {{"altitude_ft", altitude},
          {"speed_fps", speed},
          {"from_deg", json(std::vector<double>(altitude.size(), 270.0))}};
}

// The 1-sigma set of nominal-dispersed (docs/montecarlo.md, "The dispersed nominal", gives each
// basis): engine-to-engine thrust 0.5 %, Isp 0.1 %, propellant loads 0.1 %, dry weights 0.5 %,
// CG 0.5 ft axial and 0.2 ft vertical, aerodynamic force coefficients 5 %, density 2 %, all
// truncated at 3 sigma; the design wind's speed uniform from calm to the full profile, its
// direction turned by up to +-30 deg (1 sigma 15 deg).
json dispersed_parameters() {
  json p = json::array();
  auto normal = [&](const std::string& path, const char* kind, double sigma) {
    p.push_back(
        {{"path", path}, {"distribution", "normal"}, {kind, sigma}, {"truncate_sigma", 3.0}});
  };
  for (int i = 0; i < 12; ++i)
    normal("/vehicle/configurations/mated/engines/thrust_factors/" + std::to_string(i), "sigma",
           0.005);
  for (int i = 0; i < 2; ++i)
    normal("/vehicle/configurations/orbiter/engines/thrust_factors/" + std::to_string(i), "sigma",
           0.005);
  for (const char* c : {"mated", "orbiter"}) {
    const std::string cfg = std::string("/vehicle/configurations/") + c;
    normal(cfg + "/engines/isp_vac_s", "sigma_fraction", 0.001);
    normal(cfg + "/mass_properties/cg_offset_ft/0", "sigma", 0.5);
    normal(cfg + "/mass_properties/cg_offset_ft/2", "sigma", 0.2);
    normal(cfg + "/aero/axial_force_scale", "sigma", 0.05);
    normal(cfg + "/aero/normal_force_scale", "sigma", 0.05);
  }
  for (const char* s : {"booster", "orbiter"}) {
    normal(std::string("/vehicle/stages/") + s + "/propellant_weight_lb", "sigma_fraction", 0.001);
    normal(std::string("/vehicle/stages/") + s + "/dry_weight_lb", "sigma_fraction", 0.005);
  }
  normal("/scenario/atmosphere/density_scale", "sigma", 0.02);
  p.push_back({{"path", "/scenario/wind/speed_scale"},
               {"distribution", "uniform"},
               {"low", 0.0},
               {"high", 1.0}});
  normal("/scenario/wind/from_offset_deg", "sigma", 15.0);
  return p;
}

json builtin_changes(const std::string& name) {
  if (name == "nominal-windy")
    // The nominal launch through the design wind: q-alpha rises from ~830 to ~2,900 psf deg.
    return {{"name", name}, {"wind", design_wind()}};
  if (name == "nominal-dispersed")
    // The nominal launch's 1-sigma dispersions through the design wind (lass montecarlo).
    return {{"name", name},
            {"wind", design_wind()},
            {"dispersions", {{"seed", 1}, {"cases", 200}, {"parameters", dispersed_parameters()}}}};
  if (name == "abort-launch-site")
    // A booster-phase abort back to the pad (return to launch site, RTLS), with the heads-up
    // pitch-around: the orbiter rolls to 180 deg. At 190 s, the middle of the stretch that
    // succeeds with the whole-envelope aerodynamics (170-215 s; docs/aborts.md). Found by a scan
    // (docs/aborts.md): the weighted open loop until the closed loop's velocity to be gained is a
    // quarter of what the propellant gives (the rest goes to the VC pitch-around and the loft), so
    // the burn ends at depletion near the target as the seed intends; the closed-loop radial
    // command limited to half the thrust acceleration.
    return {{"name", name},
            {"abort",
             {{"enabled", true},
              {"time_s", 190.0},
              {"mode", "launch_site"},
              {"roll_deg", 180.0},
              {"open_loop_s", 5.0},
              {"open_loop_propellant_fraction", 0.25},
              {"max_radial_fraction", 0.5}}}};
  if (name == "abort-downrange")
    // A downrange abort to a site under the ground track: Naval Station Argentia, Newfoundland,
    // ~1,690 nmi down the 55 deg track from the pad (docs/aborts.md). At 50 s (booster phase),
    // the middle of the stretch that succeeds under the entry limits (20-80 s): orbiter-phase
    // aborts to Argentia break the heating limit on the heavy entry (the orbiter cuts off with
    // ~490,000 lb aboard and dumps it at 1,000 lb/s) or the powered q-alpha limit. Settings
    // found by an earlier scan: an intermediate target at 240,000 ft, the radial command limited
    // to half the thrust, TTDI 5 s, the fit of this vehicle's coasts at 900,000 lb (`lass
    // burnout-fit --weight-lb 900000 --from-fps 9000 --to-fps 21000 --samples 25`), the terminal
    // energy state at 3,500 ft/s.
    return {{"name", name},
            {"abort",
             {{"enabled", true},
              {"time_s", 50.0},
              {"mode", "downrange"},
              {"landing_site",
               {{"name", "Argentia, Newfoundland"}, {"lat_deg", 47.29}, {"lon_deg", -53.98}}},
              {"intermediate_altitude_ft", 240000.0},
              {"max_radial_fraction", 0.5},
              {"open_loop_s", 5.0},
              {"terminal_energy", {{"velocity_fps", 3500.0}}},
              {"burnout_fit", {{"a0", 0.24077}, {"a1", 0.93563}, {"a2", -0.38781}}}}}};
  if (name == "abort-auto")
    // The abort-mode determinator (docs/aborts.md): the nominal launch, a booster shutdown at
    // 120 s (where neither fixed default above succeeds), mode auto over the built-in sites; the
    // settings both fixed defaults share (TTDI 5 s, the radial command limited to half the
    // thrust), the rest from the determinator's profiles.
    return {{"name", name},
            {"abort",
             {{"enabled", true},
              {"time_s", 120.0},
              {"mode", "auto"},
              {"failure", "booster_shutdown"},
              {"open_loop_s", 5.0},
              {"max_radial_fraction", 0.5}}}};
  return nullptr;
}

// The canonical document: every row of the table, from a document with the defaults filled
// (with_defaults) and read without error; numbers as doubles, so that 28 and 28.0 hash alike.
json canonical_of(const json& full) {
  json out = json::object();
  for (const auto& f : launch_scenario_fields()) {
    if (f.type == FieldType::kObject) continue;
    const json* v = at_path(full, f.path);
    if (!v) continue;
    json value = *v;
    if (f.type == FieldType::kNumber && v->is_number()) value = v->get<double>();
    if (f.type == FieldType::kNumbers && v->is_array())
      for (auto& x : value) x = x.get<double>();
    out[json::json_pointer("/" + f.path)] = value;
  }
  return out;
}

// A number of the document, checked against its table row: `path` is the row, `r` the reader
// of its parent object.
double checked(JsonReader& r, const std::string& path) {
  const FieldSpec& f = launch_scenario_field(path);
  const std::string key = path.substr(path.rfind('/') + 1);
  const double v = r.number(key);
  if (r.has(key) && is_finite_number(r.node()[key]) && !in_range(f, v))
    r.fail(key, short_value(v) + ": " + range_message(f));
  return v;
}

// The numbers of an array row, each checked against the row's range (the first one outside).
void checked_items(JsonReader& r, const std::string& path, const std::vector<double>& values) {
  const FieldSpec& f = launch_scenario_field(path);
  const std::string key = path.substr(path.rfind('/') + 1);
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!in_range(f, values[i])) {
      r.fail(key + "/" + std::to_string(i), short_value(values[i]) + ": " + range_message(f));
      return;
    }
}

void check(JsonReader& r, const std::string& key, bool ok, double value, const std::string& rule) {
  if (!ok) r.fail(key, short_value(value) + ": " + rule);
}

void read_abort(JsonReader& r, AbortConfig& a) {
  a.enabled = r.boolean_or("enabled", false);
  a.time_s = checked(r, "abort/time_s");
  a.mode = abort_mode_from_string(r.one_of("mode", {"launch_site", "downrange", "orbit", "auto"}));
  a.failure =
      r.one_of("failure", {"booster_shutdown", "orbiter_engine_out"}) == "orbiter_engine_out"
          ? AbortFailure::kOrbiterEngineOut
          : AbortFailure::kBoosterShutdown;
  auto sub = [&](const std::string& key, auto&& read) {
    JsonReader x = r.object(key);
    if (x.is_object()) read(x);
    x.finish();
  };
  sub("landing_site", [&](JsonReader& ls) {
    a.site_name = ls.string("name");
    a.site_lat_rad = checked(ls, "abort/landing_site/lat_deg") * kDegToRad;
    a.site_lon_rad = checked(ls, "abort/landing_site/lon_deg") * kDegToRad;
  });
  sub("orbit_target", [&](JsonReader& ot) {
    const double perigee = checked(ot, "abort/orbit_target/perigee_alt_nmi");
    const double apogee = checked(ot, "abort/orbit_target/apogee_alt_nmi");
    if (in_range(launch_scenario_field("abort/orbit_target/apogee_alt_nmi"), apogee))
      check(ot, "apogee_alt_nmi", apogee >= perigee, apogee, "must not be below perigee_alt_nmi");
    a.orbit_perigee_altitude_ft = perigee * kFtPerNmi;
    a.orbit_apogee_altitude_ft = apogee * kFtPerNmi;
  });
  for (JsonReader& site : r.array_of("sites")) {
    AbortSite x;
    x.name = site.string("name");
    x.lat_deg = checked(site, "abort/sites/lat_deg");
    x.lon_deg = checked(site, "abort/sites/lon_deg");
    site.finish();
    a.sites.push_back(x);
  }
  if (a.sites.empty()) a.sites = builtin_sites();
  a.intermediate_altitude_ft = checked(r, "abort/intermediate_altitude_ft");
  a.max_radial_fraction = checked(r, "abort/max_radial_fraction");
  a.open_loop_s = checked(r, "abort/open_loop_s");
  a.open_loop_propellant_fraction = checked(r, "abort/open_loop_propellant_fraction");
  a.vc_rate_rad_s = checked(r, "abort/vc_rate_deg_s") * kDegToRad;
  const double roll = r.number("roll_deg");
  check(r, "roll_deg", roll == 0 || roll == 180, roll, "must be 0 or 180 (5.9.1)");
  a.roll_rad = roll * kDegToRad;
  a.high_q_psf = checked(r, "abort/high_q_psf");
  a.max_q_alpha_psf_rad = checked(r, "abort/max_q_alpha_psf_deg") * kDegToRad;
  a.max_q_psf = checked(r, "abort/max_q_psf");
  sub("terminal_energy", [&](JsonReader& te) {
    a.terminal_velocity_fps = checked(te, "abort/terminal_energy/velocity_fps");
    a.terminal_altitude_ft = checked(te, "abort/terminal_energy/altitude_ft");
  });
  sub("burnout_fit", [&](JsonReader& bf) {
    a.fit_a0 = checked(bf, "abort/burnout_fit/a0");
    a.fit_a1 = checked(bf, "abort/burnout_fit/a1");
    a.fit_a2 = checked(bf, "abort/burnout_fit/a2");
  });
  sub("success", [&](JsonReader& su) {
    a.max_range_nmi = checked(su, "abort/success/max_range_nmi");
    a.min_altitude_ft = checked(su, "abort/success/min_altitude_ft");
    a.max_altitude_ft = checked(su, "abort/success/max_altitude_ft");
    if (in_range(launch_scenario_field("abort/success/max_altitude_ft"), a.max_altitude_ft))
      check(su, "max_altitude_ft", a.max_altitude_ft > a.min_altitude_ft, a.max_altitude_ft,
            "must be above min_altitude_ft");
    a.load_limit_g = checked(su, "abort/success/load_limit_g");
  });
}

// Abort rules that need the flight: the abort time within the powered ascent (from liftoff to
// the nominal insertion cut-off, found by flying the scenario without its abort, or taken from
// the powered-flight cache under `launch_key`; "" flies without it), and a terminal energy state
// below the least energy TARGET's burnout can have (the curve fit at zero coast angle, at the
// intermediate-target altitude).
void check_abort(const LaunchScenario& s, const Vehicle& v, const std::string& launch_key,
                 std::vector<FieldError>& errors);

// The powered-flight cache's key of a canonical scenario: the document without its abort block
// (every abort of one launch shares its powered flight) and its name (a label). A vehicle file's
// contents are not in the document, so a scenario naming one gets no key ("").
std::string launch_key(const json& canonical) {
  if (!canonical.value("vehicle_file", std::string()).empty()) return "";
  json launch = canonical;
  launch.erase("abort");
  launch.erase("name");
  launch.erase("dispersions");
  return launch.dump();
}

}  // namespace

WindProfile read_wind(JsonReader& r, std::vector<FieldError>& errors) {
  const std::size_t before = errors.size();
  const auto h = r.increasing("altitude_ft", 0);
  const auto v = r.numbers("speed_fps", 0);
  auto from = r.numbers("from_deg", 0);
  if (errors.size() == before && (v.size() != h.size() || from.size() != h.size()))
    r.fail("speed_fps", std::to_string(v.size()) + " speeds and " + std::to_string(from.size()) +
                            " directions: must match the " + std::to_string(h.size()) +
                            " altitude_ft break points");
  if (errors.size() == before) {
    checked_items(r, "wind/altitude_ft", h);
    checked_items(r, "wind/speed_fps", v);
    checked_items(r, "wind/from_deg", from);
  }
  for (double& x : from) x *= kDegToRad;
  WindProfile w;
  w.altitude_ft = h;
  w.speed_fps = v;
  w.from_rad = from;
  w.speed_scale = checked(r, "wind/speed_scale");
  w.from_offset_rad = checked(r, "wind/from_offset_deg") * kDegToRad;
  return w;
}

json wind_to_json(const WindProfile& w) {
  json from = json::array();
  for (const double x : w.from_rad) from.push_back(x * kRadToDeg);
  return {{"altitude_ft", w.altitude_ft},
          {"speed_fps", w.speed_fps},
          {"from_deg", from},
          {"speed_scale", w.speed_scale},
          {"from_offset_deg", w.from_offset_rad * kRadToDeg}};
}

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
  std::vector<std::string> names = {"nominal",           "nominal-windy",   "nominal-dispersed",
                                    "abort-launch-site", "abort-downrange", "abort-auto"};
  for (const auto& n : nesc_scenario_names()) names.push_back(n);  // free-flight check cases
  return names;
}

json builtin_scenario(const std::string& name) {
  if (name == "nominal" || !builtin_changes(name).is_null()) {
    const json changes = name == "nominal" ? json::object() : builtin_changes(name);
    return canonical_of(with_defaults(changes, launch_scenario_fields()));
  }
  if (is_nesc_scenario(name)) return nesc_scenario(name);
  std::string known;
  for (const auto& n : builtin_scenario_names()) known += (known.empty() ? "" : ", ") + n;
  throw ValidationError("scenario",
                        {{"", "\"" + name + "\": unknown scenario (built-in: " + known + ")"}});
}

namespace {

LoadedScenario load(const json& user_doc, const json* vehicle_given, const std::string& source,
                    bool check_flight) {
  std::vector<FieldError> errors;
  if (!user_doc.is_object())
    throw ValidationError(source,
                          {{"", short_value(user_doc) + ": a scenario must be a JSON object"}});
  // Every absent field takes the table's default; the reader then reads a complete document, in
  // interface units, and converts once into the core's.
  const json doc = with_defaults(user_doc, launch_scenario_fields());
  LaunchScenario s;
  JsonReader root(doc, "", errors);
  root.one_of("kind", {"launch"});
  s.name = root.string("name");
  const std::string vehicle_file = root.string("vehicle_file");

  auto section = [&](const std::string& key, auto&& read) {
    JsonReader r = root.object(key);
    if (r.is_object()) read(r);
    r.finish();
  };

  section("launch", [&](JsonReader& r) {
    s.pad_geodetic_latitude_rad = checked(r, "launch/pad_lat_deg") * kDegToRad;
    s.pad_longitude_rad = checked(r, "launch/pad_lon_deg") * kDegToRad;
    s.pad_height_ft = checked(r, "launch/pad_height_ft");
    if (r.raw("azimuth_deg").is_null())
      s.launch_azimuth_rad.reset();  // the due azimuth for the inclination
    else
      s.launch_azimuth_rad = checked(r, "launch/azimuth_deg") * kDegToRad;
    s.beta_rad = checked(r, "launch/beta_deg") * kDegToRad;
  });
  double perigee_nmi = 0;
  section("orbit", [&](JsonReader& r) {
    s.inclination_rad = checked(r, "orbit/inclination_deg") * kDegToRad;
    perigee_nmi = checked(r, "orbit/perigee_alt_nmi");
    s.perigee_altitude_ft = perigee_nmi * kFtPerNmi;
    const double apogee_nmi = checked(r, "orbit/apogee_alt_nmi");
    if (in_range(launch_scenario_field("orbit/apogee_alt_nmi"), apogee_nmi) &&
        in_range(launch_scenario_field("orbit/perigee_alt_nmi"), perigee_nmi))
      check(r, "apogee_alt_nmi", apogee_nmi >= perigee_nmi, apogee_nmi,
            "must not be below perigee_alt_nmi");
    s.apogee_altitude_ft = apogee_nmi * kFtPerNmi;
    s.perigee_phase_rad = checked(r, "orbit/theta_pa_deg") * kDegToRad;
  });
  section("guidance", [&](JsonReader& r) {
    const std::size_t before = errors.size();  // before the object: it may not be one
    JsonReader pp = r.object("pitch_profile");
    const auto t = pp.increasing("time_s", 2);
    auto p = pp.numbers("pitch_deg", 2);
    if (errors.size() == before && t.size() != p.size())
      pp.fail("pitch_deg", std::to_string(p.size()) + " values: must match the " +
                               std::to_string(t.size()) + " time_s break points");
    if (errors.size() == before) {
      checked_items(pp, "guidance/pitch_profile/time_s", t);
      checked_items(pp, "guidance/pitch_profile/pitch_deg", p);
    }
    pp.finish();
    for (double& x : p) x = pitch_deg_to_rad(x);
    if (errors.size() == before) s.pitch_profile = Table1D(t, p, Extrapolation::kHold);
    s.pitch_profile_cutoff_s = checked(r, "guidance/pitch_profile_cutoff_s");
    s.tgo_init_lead_s = checked(r, "guidance/tgo_init_lead_s");
    s.guidance_interval_s = checked(r, "guidance/guidance_interval_s");
  });
  s.autopilot = root.one_of("autopilot", {"ideal", "conventional"}) == "conventional"
                    ? AutopilotKind::kConventional
                    : AutopilotKind::kIdeal;
  s.integrator =
      root.one_of("integrator", {"lass", "rk4"}) == "rk4" ? Integrator::kRk4 : Integrator::kSeed;
  s.minor_step_s = checked(root, "minor_step_s");
  if (s.minor_step_s > 0 && s.guidance_interval_s > 0) {
    const double n = s.guidance_interval_s / s.minor_step_s;
    check(root, "minor_step_s", std::abs(n - std::round(n)) < 1e-9 && n >= 1, s.minor_step_s,
          "must divide guidance_interval_s into a whole number of minor cycles");
  }
  section("sequence", [&](JsonReader& r) {
    s.separation_delay_s = checked(r, "sequence/separation_delay_s");
    s.ignition_delay_s = checked(r, "sequence/ignition_delay_s");
    s.post_insertion_coast_s = checked(r, "sequence/post_insertion_coast_s");
    s.max_time_s = checked(r, "sequence/max_time_s");
    s.loss_of_control_error_rad = checked(r, "sequence/loss_of_control_error_deg") * kDegToRad;
    s.loss_of_control_persist_s = checked(r, "sequence/loss_of_control_persist_s");
  });
  section("earth", [&](JsonReader& r) {
    if (r.boolean_or("j2", false)) s.earth.j2 = 1.08262668e-3;  // EGM96 J2
  });
  section("abort", [&](JsonReader& r) { read_abort(r, s.abort); });
  section("wind", [&](JsonReader& r) { s.wind = read_wind(r, errors); });
  section("atmosphere",
          [&](JsonReader& r) { s.density_scale = checked(r, "atmosphere/density_scale"); });
  InsertionTolerance tolerance;
  section("insertion_tolerance", [&](JsonReader& r) {
    tolerance.velocity_fps = checked(r, "insertion_tolerance/velocity_fps");
    tolerance.altitude_ft = checked(r, "insertion_tolerance/altitude_ft");
    tolerance.flight_path_deg = checked(r, "insertion_tolerance/flight_path_deg");
    tolerance.inclination_deg = checked(r, "insertion_tolerance/inclination_deg");
  });
  // Read below, against the vehicle document.
  const json& overrides = root.raw("vehicle_overrides");
  if (!overrides.is_array())
    errors.push_back({"/vehicle_overrides", short_value(overrides) + ": must be an array"});
  const json& dispersions_block = root.raw("dispersions");
  s.sample_interval_s = checked(root, "sample_interval_s");
  // The work budget (api/limits.h): checked before anything is flown, so that validating an
  // abort (which flies the launch) is bounded too.
  if (in_range(launch_scenario_field("sequence/max_time_s"), s.max_time_s)) {
    check_work(root, "minor_step_s", s.minor_step_s, "max_time_s", s.max_time_s, kWorkLimits.steps,
               "minor cycles");
    check_work(root, "sample_interval_s", s.sample_interval_s, "max_time_s", s.max_time_s,
               kWorkLimits.samples, "samples");
  }
  root.finish();

  // Cross-field rules: the inclination must be reachable from the pad latitude, and INITIA must
  // find an orbit plane through S-hat for the given azimuth and beta.
  if (errors.empty()) {
    const double lat_c = std::atan((1 - s.earth.flattening) * (1 - s.earth.flattening) *
                                   std::tan(s.pad_geodetic_latitude_rad));
    if (!due_azimuth_for_inclination(lat_c, s.inclination_rad)) {
      std::ostringstream msg;
      msg << short_value(*at_path(doc, "orbit/inclination_deg"))
          << ": unreachable from the launch latitude "
          << short_value(*at_path(doc, "launch/pad_lat_deg"))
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
  out.tolerance = tolerance;
  auto vehicle_error = [&](const ValidationError& e) {
    std::vector<FieldError> ve;
    for (const auto& fe : e.errors())
      ve.push_back({"/vehicle_file",
                    e.source() + ": " + (fe.path.empty() ? "/" : fe.path) + ": " + fe.message});
    return ValidationError(source, ve);
  };
  try {
    out.vehicle_document = vehicle_given          ? *vehicle_given
                           : vehicle_file.empty() ? builtin_vehicle_document()
                                                  : load_vehicle_document(vehicle_file);
  } catch (const ValidationError& e) {
    throw vehicle_error(e);
  }
  apply_vehicle_overrides(overrides, out.vehicle_document, errors);
  out.dispersions = read_dispersions(dispersions_block, doc, out.vehicle_document, errors);
  if (!errors.empty()) throw ValidationError(source, errors);
  try {
    out.vehicle = vehicle_from_json(out.vehicle_document,
                                    vehicle_file.empty() ? builtin_vehicle_path() : vehicle_file);
  } catch (const ValidationError& e) {
    throw vehicle_error(e);
  }
  out.canonical = canonical_of(doc);
  if (s.abort.enabled && check_flight) {
    check_abort(s, out.vehicle, launch_key(out.canonical), errors);
    if (!errors.empty()) throw ValidationError(source, errors);
  }
  out.hash = fnv1a_hex(out.canonical.dump());
  return out;
}

}  // namespace

LoadedScenario scenario_from_json(const json& user_doc, const std::string& source) {
  return load(user_doc, nullptr, source, true);
}

LoadedScenario scenario_from_documents(const json& doc, const json& vehicle_document,
                                       const std::string& source, bool check_flight) {
  return load(doc, &vehicle_document, source, check_flight);
}

namespace {

// The nominal flight's (the scenario without its abort) end of powered flight, or (`ignition`)
// its orbiter ignition: from the powered-flight cache under `launch_key` ("" flies it).
double nominal_time_s(const LaunchScenario& s, const Vehicle& v, const std::string& launch_key,
                      bool ignition) {
  auto fly = [&] {
    LaunchScenario nominal_flight = s;
    nominal_flight.abort.enabled = false;
    nominal_flight.post_insertion_coast_s = 0;
    const SimulationResult r = simulate(v, nominal_flight);
    if (ignition) {
      for (const Event& e : r.events)
        if (e.kind == "orbiter_ignition") return e.t_s;
      return r.end_t_s;
    }
    return r.insertion ? r.insertion->t_s : r.end_t_s;
  };
  if (launch_key.empty()) return fly();
  return powered_flight_cache().end_s(ignition ? launch_key + "\n#orbiter_ignition" : launch_key,
                                      fly);
}

void check_abort(const LaunchScenario& s, const Vehicle& v, const std::string& launch_key,
                 std::vector<FieldError>& errors) {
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
  auto cached = [&](bool ignition) { return nominal_time_s(s, v, launch_key, ignition); };
  const double end = cached(false);
  if (!(a.time_s > 0 && a.time_s < end)) {
    std::ostringstream msg;
    msg << a.time_s << ": the abort time must lie within the powered flight (0, " << end
        << ") s of this scenario";
    errors.push_back({"/abort/time_s", msg.str()});
  } else if (a.failure == AbortFailure::kOrbiterEngineOut) {
    const double ignition = cached(true);
    if (!(a.time_s > ignition)) {
      std::ostringstream msg;
      msg << a.time_s << ": an orbiter engine can fail only after the orbiter's ignition at "
          << ignition << " s (failure orbiter_engine_out)";
      errors.push_back({"/abort/time_s", msg.str()});
    }
  }
}

}  // namespace

double orbiter_ignition_s(const LoadedScenario& sc) {
  return nominal_time_s(sc.scenario, sc.vehicle, launch_key(sc.canonical), true);
}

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
