#include "api/free_flight_json.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "api/csv_writer.h"
#include "api/document_fields.h"
#include "api/errors.h"
#include "api/json_reader.h"
#include "api/limits.h"
#include "api/request_json.h"
#include "api/result_json.h"
#include "api/scenario_json.h"
#include "core/constants.h"

namespace lass::api {
namespace {

using nlohmann::json;

const std::vector<std::string> kEarthNames = {"wgs84_j2", "round_rotating", "round_fixed"};
const std::vector<std::string> kAtmosphereNames = {"us1976", "us1962"};
const std::vector<std::string> kIntegratorNames = {"rk4", "rk4_euler", "lass"};

std::string earth_name(FreeFlightEarth e) {
  return kEarthNames[static_cast<std::size_t>(e)];
}
std::string atmosphere_name(FreeFlightAtmosphere a) {
  return kAtmosphereNames[static_cast<std::size_t>(a)];
}
std::string integrator_name(FreeFlightIntegrator i) {
  return kIntegratorNames[static_cast<std::size_t>(i)];
}
template <class E>
E index_of(const std::vector<std::string>& names, const std::string& name) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<E>(i);
  return static_cast<E>(0);
}

void check(JsonReader& r, const std::string& key, bool ok, double value, const std::string& rule) {
  if (!ok) r.fail(key, short_value(value) + ": " + rule);
}

// The NESC sphere ("cannonball", cannonball_*.dml) and brick (brick_*.dml).
FreeFlightBody sphere(double cd) {
  FreeFlightBody b;
  b.mass_slug = 1.0;
  b.ixx = b.iyy = b.izz = 3.6;
  b.area_ft2 = 0.1963495;
  b.cd = cd;
  return b;
}
// Case 3's brick has the damping moments (Clp = Cmq = Cnr = -1) and no drag: brick_aero.dml
// carries a "fake" CD 0.01, but the six tools flew case 3 without it (their altitude at 30 s is
// case 2's, 15,598.9 ft), and the check case is theirs.
FreeFlightBody brick(bool damping) {
  FreeFlightBody b;
  b.mass_slug = 0.155404754;
  b.ixx = 0.00189422;
  b.iyy = 0.006211019;
  b.izz = 0.007194665;
  b.area_ft2 = 0.22222;
  b.span_ft = 0.33333;
  b.chord_ft = 0.66667;
  if (damping) b.clp = b.cmq = b.cnr = -1.0;
  return b;
}

// Case 6, the default of every absent field.
FreeFlightScenario default_scenario() {
  FreeFlightScenario s;
  s.name = "free_flight";
  s.body = sphere(0.1);
  s.initial.altitude_ft = 30000.0;
  return s;
}

FreeFlightScenario nesc(int n) {
  FreeFlightScenario s = default_scenario();
  char name[16];
  std::snprintf(name, sizeof name, "nesc-%02d", n);
  s.name = name;
  const Eigen::Vector3d tumble = Eigen::Vector3d(10, 20, 30) * kDegToRad;
  // The first rows of the results: the initial body rate of the cannonballs (cases 9, 10, "no
  // rotation relative to the local frame") is the earth rate, 0.004178073 deg/s about north, in
  // body axes (q = -0.0041781 with the nose east), without the transport rate.
  const double earth_rate = 0.004178073 * kDegToRad;
  switch (n) {
    case 1:
      s.body = sphere(0.0);
      break;
    case 2:
      s.body = brick(false);
      s.initial.pqr_rad_s = tumble;
      break;
    case 3:
      s.body = brick(true);
      s.initial.pqr_rad_s = tumble;
      break;
    case 4:
    case 5:
      s.earth_kind = n == 4 ? FreeFlightEarth::kRoundFixed : FreeFlightEarth::kRoundRotating;
      s.earth = free_flight_earth(s.earth_kind);
      s.initial.pqr_rad_s = tumble;
      break;
    case 6:
      break;
    case 7:  // case 6 in a steady wind of 20 ft/s toward the east
      s.wind.altitude_ft = {0.0};
      s.wind.speed_fps = {20.0};
      s.wind.from_rad = {270.0 * kDegToRad};
      break;
    case 8: {
      // Case 6 in a wind shear: the east component linear in altitude, +70 ft/s at 30,000 ft to
      // -20 ft/s at sea level. A profile of speed and direction writes it as two segments that
      // meet at the calm altitude (20/90 of 30,000 ft): from the east below, from the west
      // above, the turn between them taken within 1 mm of height, at under 3e-6 ft/s.
      const double calm_ft = 30000.0 * 20.0 / 90.0, turn_ft = 0.001;
      s.wind.altitude_ft = {0.0, calm_ft, calm_ft + turn_ft, 30000.0};
      s.wind.speed_fps = {20.0, 0.0, 90.0 * turn_ft / 30000.0, 70.0};
      s.wind.from_rad = {90.0 * kDegToRad, 90.0 * kDegToRad, 270.0 * kDegToRad, 270.0 * kDegToRad};
      break;
    }
    case 9:
      s.initial.altitude_ft = 0.0;
      s.initial.v_ned_fps = {0.0, 1000.0, -1000.0};
      s.initial.attitude.yaw_rad = 90.0 * kDegToRad;
      s.initial.pqr_rad_s = {0.0, -earth_rate, 0.0};
      break;
    case 10:
      s.initial.altitude_ft = 0.0;
      s.initial.v_ned_fps = {1000.0, 0.0, -1000.0};
      s.initial.pqr_rad_s = {earth_rate, 0.0, 0.0};
      break;
    default:
      break;
  }
  return s;
}

json vec_deg(const Eigen::Vector3d& v_rad) {
  return json::array({v_rad.x() * kRadToDeg, v_rad.y() * kRadToDeg, v_rad.z() * kRadToDeg});
}

const FieldSpec& row(const std::string& path) {
  for (const auto& f : free_flight_scenario_fields())
    if (f.path == path) return f;
  throw std::logic_error("no free-flight field " + path);
}

std::string key_of(const std::string& path) {
  return path.substr(path.rfind('/') + 1);
}

// A number at the table row `path` (its parent's reader `r`): it keeps `target` (the default)
// when absent and must lie within the row's range when present.
void ranged(JsonReader& r, const std::string& path, double& target) {
  const FieldSpec& f = row(path);
  const std::string key = key_of(path);
  target = r.number_or(key, target);
  if (r.has(key) && is_finite_number(r.node()[key]) && !in_range(f, target))
    r.fail(key, short_value(target) + ": " + range_message(f));
}

// Three numbers at the table row `path`, each within its range.
Eigen::Vector3d vector3(JsonReader& r, const std::string& path, const Eigen::Vector3d& fallback,
                        std::vector<FieldError>& errors) {
  const std::string key = key_of(path);
  if (!r.has(key)) {
    r.number_or(key, 0.0);  // marks it as known
    return fallback;
  }
  const std::size_t before = errors.size();
  const std::vector<double> v = r.numbers(key, 3);
  if (errors.size() == before && v.size() != 3)
    r.fail(key, std::to_string(v.size()) + " elements: needs exactly 3");
  if (v.size() != 3) return fallback;
  const FieldSpec& f = row(path);
  for (std::size_t i = 0; i < 3 && errors.size() == before; ++i)
    if (!in_range(f, v[i]))
      r.fail(key + "/" + std::to_string(i), short_value(v[i]) + ": " + range_message(f));
  return {v[0], v[1], v[2]};
}

}  // namespace

bool is_free_flight(const json& doc) {
  return doc.is_object() && doc.contains("kind") && doc["kind"] == "free_flight";
}

json free_flight_to_json(const FreeFlightScenario& s) {
  const FreeFlightBody& b = s.body;
  const FreeFlightInitial& in = s.initial;
  return json{
      {"kind", "free_flight"},
      {"name", s.name},
      {"earth",
       {{"model", earth_name(s.earth_kind)},
        {"radius_ft", s.earth.equatorial_radius_ft},
        {"flattening", s.earth.flattening},
        {"mu_ft3_s2", s.earth.mu_ft3_s2},
        {"rotation_deg_s", s.earth.rotation_rad_s * kRadToDeg},
        {"j2", s.earth.j2}}},
      {"atmosphere", atmosphere_name(s.atmosphere)},
      {"body",
       {{"mass_slug", b.mass_slug},
        {"inertia_slug_ft2",
         {{"ixx", b.ixx},
          {"iyy", b.iyy},
          {"izz", b.izz},
          {"ixy", b.ixy},
          {"ixz", b.ixz},
          {"iyz", b.iyz}}},
        {"reference", {{"area_ft2", b.area_ft2}, {"span_ft", b.span_ft}, {"chord_ft", b.chord_ft}}},
        {"aero",
         {{"cd", b.cd},
          {"cl", b.cl},
          {"cy", b.cy},
          {"clp", b.clp},
          {"cmq", b.cmq},
          {"cnr", b.cnr}}}}},
      {"initial",
       {{"lat_deg", in.lat_rad * kRadToDeg},
        {"lon_deg", in.lon_rad * kRadToDeg},
        {"altitude_msl_ft", in.altitude_ft},
        {"v_ned_fps", json::array({in.v_ned_fps.x(), in.v_ned_fps.y(), in.v_ned_fps.z()})},
        {"euler_ned_deg",
         {{"yaw", in.attitude.yaw_rad * kRadToDeg},
          {"pitch", in.attitude.pitch_rad * kRadToDeg},
          {"roll", in.attitude.roll_rad * kRadToDeg}}},
        {"pqr_deg_s", vec_deg(in.pqr_rad_s)}}},
      {"wind", wind_to_json(s.wind)},
      {"duration_s", s.duration_s},
      {"integrator", integrator_name(s.integrator)},
      {"step_s", s.step_s},
      {"sample_interval_s", s.sample_interval_s}};
}

LoadedFreeFlight free_flight_from_json(const json& doc, const std::string& source) {
  std::vector<FieldError> errors;
  if (!doc.is_object())
    throw ValidationError(source, {{"", short_value(doc) + ": a scenario must be a JSON object"}});
  FreeFlightScenario s = default_scenario();
  JsonReader root(doc, "", errors);
  root.one_of("kind", {"free_flight"});
  s.name = root.string_or("name", s.name);

  auto section = [&](JsonReader& parent, const std::string& key, auto&& read) {
    if (!parent.has(key)) {
      parent.string_or(key, "");  // marks it as known
      return;
    }
    JsonReader r = parent.object(key);
    if (r.is_object()) read(r);
    r.finish();
  };

  section(root, "earth", [&](JsonReader& r) {
    if (r.has("model")) {
      const std::string m = r.one_of("model", kEarthNames);
      s.earth_kind = index_of<FreeFlightEarth>(kEarthNames, m);
      s.earth = free_flight_earth(s.earth_kind);
    } else {
      r.string_or("model", "");
    }
    ranged(r, "earth/radius_ft", s.earth.equatorial_radius_ft);
    s.earth.mean_radius_ft = s.earth.equatorial_radius_ft;
    ranged(r, "earth/flattening", s.earth.flattening);
    ranged(r, "earth/mu_ft3_s2", s.earth.mu_ft3_s2);
    double rotation_deg_s = s.earth.rotation_rad_s * kRadToDeg;
    ranged(r, "earth/rotation_deg_s", rotation_deg_s);
    s.earth.rotation_rad_s = rotation_deg_s * kDegToRad;
    ranged(r, "earth/j2", s.earth.j2);
  });
  if (root.has("atmosphere"))
    s.atmosphere = index_of<FreeFlightAtmosphere>(kAtmosphereNames,
                                                  root.one_of("atmosphere", kAtmosphereNames));

  section(root, "body", [&](JsonReader& r) {
    FreeFlightBody& b = s.body;
    ranged(r, "body/mass_slug", b.mass_slug);
    section(r, "inertia_slug_ft2", [&](JsonReader& i) {
      ranged(i, "body/inertia_slug_ft2/ixx", b.ixx);
      ranged(i, "body/inertia_slug_ft2/iyy", b.iyy);
      ranged(i, "body/inertia_slug_ft2/izz", b.izz);
      ranged(i, "body/inertia_slug_ft2/ixy", b.ixy);
      ranged(i, "body/inertia_slug_ft2/ixz", b.ixz);
      ranged(i, "body/inertia_slug_ft2/iyz", b.iyz);
    });
    section(r, "reference", [&](JsonReader& f) {
      ranged(f, "body/reference/area_ft2", b.area_ft2);
      ranged(f, "body/reference/span_ft", b.span_ft);
      ranged(f, "body/reference/chord_ft", b.chord_ft);
    });
    section(r, "aero", [&](JsonReader& a) {
      ranged(a, "body/aero/cd", b.cd);
      ranged(a, "body/aero/cl", b.cl);
      ranged(a, "body/aero/cy", b.cy);
      ranged(a, "body/aero/clp", b.clp);
      ranged(a, "body/aero/cmq", b.cmq);
      ranged(a, "body/aero/cnr", b.cnr);
    });
  });

  section(root, "initial", [&](JsonReader& r) {
    FreeFlightInitial& in = s.initial;
    double lat = in.lat_rad * kRadToDeg, lon = in.lon_rad * kRadToDeg;
    ranged(r, "initial/lat_deg", lat);  // exclusive: local north is undefined at a pole
    ranged(r, "initial/lon_deg", lon);
    in.lat_rad = lat * kDegToRad;
    in.lon_rad = lon * kDegToRad;
    ranged(r, "initial/altitude_msl_ft", in.altitude_ft);
    in.v_ned_fps = vector3(r, "initial/v_ned_fps", in.v_ned_fps, errors);
    section(r, "euler_ned_deg", [&](JsonReader& e) {
      double yaw = in.attitude.yaw_rad * kRadToDeg, pitch = in.attitude.pitch_rad * kRadToDeg,
             roll = in.attitude.roll_rad * kRadToDeg;
      ranged(e, "initial/euler_ned_deg/yaw", yaw);
      ranged(e, "initial/euler_ned_deg/pitch", pitch);
      ranged(e, "initial/euler_ned_deg/roll", roll);
      in.attitude = {yaw * kDegToRad, pitch * kDegToRad, roll * kDegToRad};
    });
    in.pqr_rad_s = vector3(r, "initial/pqr_deg_s", in.pqr_rad_s * kRadToDeg, errors) * kDegToRad;
  });

  // The launch scenario's wind block and rules, its absent members at their defaults (calm).
  section(root, "wind", [&](JsonReader& r) {
    json full = wind_to_json(WindProfile{});
    for (auto it = full.begin(); it != full.end(); ++it)
      if (r.has(it.key())) *it = r.raw(it.key());  // read here; other keys stay unknown to `r`
    JsonReader w(full, r.path(), errors);
    s.wind = read_wind(w, errors);
  });

  ranged(root, "duration_s", s.duration_s);
  if (root.has("integrator"))
    s.integrator = index_of<FreeFlightIntegrator>(kIntegratorNames,
                                                  root.one_of("integrator", kIntegratorNames));
  ranged(root, "step_s", s.step_s);
  ranged(root, "sample_interval_s", s.sample_interval_s);
  if (s.step_s > 0 && s.sample_interval_s > 0) {
    const double n = s.sample_interval_s / s.step_s;
    check(root, "sample_interval_s", std::abs(n - std::round(n)) < 1e-9 && n >= 1,
          s.sample_interval_s, "must be a whole number of steps (step_s)");
  }
  if (in_range(row("duration_s"), s.duration_s)) {  // the work budget (api/limits.h)
    check_work(root, "step_s", s.step_s, "duration_s", s.duration_s, kWorkLimits.steps, "steps");
    check_work(root, "sample_interval_s", s.sample_interval_s, "duration_s", s.duration_s,
               kWorkLimits.samples, "samples");
  }
  root.finish();

  // The tensor must be a rigid body's: positive definite and obeying the triangle inequalities.
  if (errors.empty()) {
    const FreeFlightBody& b = s.body;
    Eigen::Matrix3d i;
    i << b.ixx, -b.ixy, -b.ixz, -b.ixy, b.iyy, -b.iyz, -b.ixz, -b.iyz, b.izz;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(i);
    const Eigen::Vector3d m = eig.eigenvalues();
    const double tol = 1e-12 * m.cwiseAbs().maxCoeff();
    if (!(m.minCoeff() > 0) || m(0) + m(1) < m(2) - tol)
      errors.push_back({"/body/inertia_slug_ft2",
                        "not a rigid body's inertia (principal moments must be positive and "
                        "each at most the sum of the other two)"});
  }
  if (!errors.empty()) throw ValidationError(source, errors);
  LoadedFreeFlight out;
  out.scenario = s;
  out.canonical = free_flight_to_json(s);
  out.hash = fnv1a_hex(out.canonical.dump());
  return out;
}

std::vector<std::string> nesc_scenario_names() {
  return {"nesc-01", "nesc-02", "nesc-03", "nesc-04", "nesc-05",
          "nesc-06", "nesc-07", "nesc-08", "nesc-09", "nesc-10"};
}

bool is_nesc_scenario(const std::string& name) {
  for (const auto& n : nesc_scenario_names())
    if (n == name) return true;
  return false;
}

json nesc_scenario(const std::string& name) {
  if (!is_nesc_scenario(name))
    throw ValidationError("scenario", {{"", "\"" + name + "\": not a NESC check case"}});
  return free_flight_to_json(nesc(std::stoi(name.substr(5))));
}

const std::vector<std::string>& free_flight_sample_keys() {
  static const std::vector<std::string> keys = {"t_s",
                                                "altitude_msl_ft",
                                                "lat_deg",
                                                "lon_deg",
                                                "v_north_fps",
                                                "v_east_fps",
                                                "v_down_fps",
                                                "yaw_deg",
                                                "pitch_deg",
                                                "roll_deg",
                                                "p_deg_s",
                                                "q_deg_s",
                                                "r_deg_s",
                                                "mach",
                                                "q_psf",
                                                "density_slug_ft3",
                                                "pressure_psf",
                                                "temperature_R",
                                                "speed_of_sound_fps",
                                                "gravity_fps2"};
  return keys;
}

namespace {
std::vector<double> sample_values(const FreeFlightSample& s) {
  return {s.t_s,
          s.altitude_msl_ft,
          s.lat_deg,
          s.lon_deg,
          s.v_north_fps,
          s.v_east_fps,
          s.v_down_fps,
          s.yaw_deg,
          s.pitch_deg,
          s.roll_deg,
          s.p_deg_s,
          s.q_deg_s,
          s.r_deg_s,
          s.mach,
          s.q_psf,
          s.density_slug_ft3,
          s.pressure_psf,
          s.temperature_R,
          s.speed_of_sound_fps,
          s.gravity_fps2};
}
}  // namespace

json free_flight_sample_to_json(const FreeFlightSample& s) {
  const auto& keys = free_flight_sample_keys();
  const std::vector<double> v = sample_values(s);
  json j = json::object();
  for (std::size_t i = 0; i < keys.size(); ++i) j[keys[i]] = v[i];
  return j;
}

json free_flight_result_to_json(const FreeFlightResult& r, const LoadedFreeFlight& sc) {
  const EarthModel& e = sc.scenario.earth;
  json events = json::array();
  for (const auto& ev : r.events)
    events.push_back({{"t_s", ev.t_s}, {"kind", ev.kind}, {"detail", ev.detail}});
  json samples = json::array();
  for (const auto& s : r.samples) samples.push_back(free_flight_sample_to_json(s));
  return json{{"status", r.status},
              {"termination_reason", r.termination_reason},
              {"end_t_s", r.end_t_s},
              {"code_version", code_version()},
              {"scenario_hash", sc.hash},
              {"scenario_name", sc.scenario.name},
              {"kind", "free_flight"},
              {"integrator", integrator_name(sc.scenario.integrator)},
              {"step_s", sc.scenario.step_s},
              {"constants",
               {{"mu_ft3_s2", e.mu_ft3_s2},
                {"earth_equatorial_radius_ft", e.equatorial_radius_ft},
                {"earth_flattening", e.flattening},
                {"earth_rotation_rad_s", e.rotation_rad_s},
                {"j2", e.j2},
                {"g0_fps2", kG0Fps2}}},
              {"events", events},
              {"samples", samples}};
}

std::string free_flight_samples_csv(const FreeFlightResult& r) {
  std::string out;
  CsvWriter csv(out);
  for (const auto& k : free_flight_sample_keys()) csv.text(k);
  csv.end_row();
  for (const auto& s : r.samples) {
    for (const double v : sample_values(s)) csv.number(v);
    csv.end_row();
  }
  return out;
}

std::string document_source(const std::string& path) {
  return path == "-" ? "<stdin>" : path;
}

json read_json_document(const std::string& path) {
  try {
    std::ostringstream text;
    if (path == "-") {
      text << std::cin.rdbuf();
    } else {
      std::ifstream in(path);
      if (!in) throw ValidationError(path, {{"", "cannot open the file for reading"}});
      text << in.rdbuf();
    }
    // The request bodies' nesting limit: reading a deeper document copies it recursively (the
    // defaults are merged into a copy), which overflows the stack at 100,000 levels.
    const int limit = kRequestLimits.depth;
    if (json_nesting_depth(text.str(), limit) > limit)
      throw ValidationError(
          document_source(path),
          {{"", "nested more than " + std::to_string(limit) + " levels deep: refused"}});
    return json::parse(text.str());
  } catch (const json::exception& e) {  // parse_error; out_of_range for 1e400 (docs/fuzzing.md)
    throw ValidationError(document_source(path),
                          {{"", std::string("malformed JSON: ") + e.what()}});
  }
}

}  // namespace lass::api
