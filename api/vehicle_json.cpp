#include "api/vehicle_json.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "api/errors.h"
#include "api/install_paths.h"
#include "api/json_reader.h"
#include "core/aero.h"
#include "core/constants.h"
#include "core/gimbal.h"

namespace lass::api {
namespace {

using nlohmann::json;

// A coefficient: a number (constant) or a table [alpha row][Mach column] on `axes`, the
// configuration's alpha rows and Mach columns shared by every coefficient (core's AERO then
// interpolates them all at one located point).
Table2D coefficient(JsonReader& aero, const std::string& key, const Table2D& axes) {
  const std::vector<double>& alpha = axes.rows();
  const std::vector<double>& mach = axes.cols();
  const json& v = aero.raw(key);
  if (v.is_null()) return Table2D::constant(0.0);
  if (is_finite_number(v)) return Table2D::constant(v.get<double>());
  if (!v.is_array() || v.size() != alpha.size()) {
    aero.fail(key, short_value(v) + ": must be a number or an array of " +
                       std::to_string(alpha.size()) + " rows (one per alpha_deg)");
    return Table2D::constant(0.0);
  }
  std::vector<double> values;
  bool ok = true;
  for (std::size_t i = 0; i < v.size() && ok; ++i) {
    if (!v[i].is_array() || v[i].size() != mach.size()) {
      aero.fail(key + "/" + std::to_string(i), short_value(v[i]) + ": row must have " +
                                                   std::to_string(mach.size()) +
                                                   " numbers (one per mach)");
      ok = false;
      break;
    }
    for (std::size_t j = 0; j < v[i].size(); ++j) {
      if (!is_finite_number(v[i][j])) {
        aero.fail(key + "/" + std::to_string(i) + "/" + std::to_string(j),
                  short_value(v[i][j]) + ": must be a finite number");
        ok = false;
        break;
      }
      values.push_back(v[i][j].get<double>());
    }
  }
  if (!ok) return Table2D::constant(0.0);
  return axes.with_values(std::move(values));
}

bool strictly_increasing(const std::vector<double>& v) {
  if (v.empty()) return false;
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1])) return false;
  return true;
}

// A quantity over Mach: a number (constant) or an array of one value per `mach` break point,
// each checked by `rule_ok` (described by `rule`). Held at the end points.
Table1D over_mach(JsonReader& r, const std::string& key, const std::vector<double>& mach,
                  bool (*rule_ok)(double), const char* rule) {
  const json& v = r.raw(key);  // records a missing key
  std::vector<double> y;
  if (!r.has(key)) return {};
  if (is_finite_number(v)) {
    y.assign(mach.size(), v.get<double>());
  } else if (v.is_array() && v.size() == mach.size()) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!is_finite_number(v[i])) {
        r.fail(key + "/" + std::to_string(i), short_value(v[i]) + ": must be a finite number");
        return {};
      }
      y.push_back(v[i].get<double>());
    }
  } else {
    r.fail(key, short_value(v) + ": must be a number or an array of " +
                    std::to_string(mach.size()) + " numbers (one per mach)");
    return {};
  }
  for (std::size_t i = 0; i < y.size(); ++i)
    if (!rule_ok(y[i])) {
      r.fail(key, short_value(y[i]) + ": " + rule);
      return {};
    }
  return Table1D(mach, y, Extrapolation::kHold);
}

bool is_positive(double x) {
  return x > 0;
}
bool is_non_negative(double x) {
  return x >= 0;
}

// The envelope rules' large-alpha model (core/vehicle.h LargeAlpha).
LargeAlpha read_large_alpha(JsonReader r, const std::vector<double>& mach, AlphaRule rule,
                            const std::vector<double>& alpha) {
  LargeAlpha l;
  const auto blend = r.increasing("blend_deg", 2);
  if (blend.size() == 2 && blend[1] > blend[0]) {
    l.blend_start_deg = blend[0];
    l.blend_end_deg = blend[1];
    if (!(blend[0] > 0) || blend[1] > 90)
      r.fail("blend_deg", short_value(json(blend)) + ": must satisfy 0 < start < end <= 90");
    if (rule == AlphaRule::kSpacecraftEnvelope && !alpha.empty() && blend[0] > alpha.back())
      r.fail("blend_deg/0", short_value(blend[0]) +
                                ": the blend must start inside the tables (alpha_deg ends at " +
                                short_value(alpha.back()) + ")");
  } else if (blend.size() != 2 && r.has("blend_deg")) {
    r.fail("blend_deg", "must hold exactly 2 numbers [start, end]");
  }
  l.normal_force_90 = over_mach(r, "normal_force_90deg", mach, is_positive, "must be positive");
  l.axial_force_tail_first =
      over_mach(r, "axial_force_tail_first", mach, is_positive, "must be positive");
  l.center_of_pressure_x_ft = r.number("center_of_pressure_x_ft");
  r.finish();
  return l;
}

AeroTables read_aero(JsonReader r) {
  AeroTables a;
  const std::string rule = r.one_of(
      "alpha_rule", {"linear", "seed_spacecraft", "linear_envelope", "spacecraft_envelope"});
  a.alpha_rule = rule == "seed_spacecraft"       ? AlphaRule::kSeedSpacecraft
                 : rule == "linear_envelope"     ? AlphaRule::kLinearEnvelope
                 : rule == "spacecraft_envelope" ? AlphaRule::kSpacecraftEnvelope
                                                 : AlphaRule::kLinear;
  JsonReader ref = r.object("reference");
  a.reference.area_ft2 = ref.positive("area_ft2");
  a.reference.chord_ft = ref.positive("chord_ft");
  a.reference.span_ft = ref.positive("span_ft");
  const auto mref = ref.numbers("moment_ref_ft", 3);
  if (mref.size() == 3)
    a.reference.moment_ref_ft = {mref[0], mref[1], mref[2]};
  else if (ref.is_object() && ref.has("moment_ref_ft"))
    ref.fail("moment_ref_ft", "must hold exactly 3 numbers [x, y, z]");
  ref.finish();
  const auto mach = r.increasing("mach");
  const auto alpha = r.increasing("alpha_deg");
  if (!strictly_increasing(mach) || !strictly_increasing(alpha)) return a;  // already reported
  if (a.alpha_rule == AlphaRule::kSeedSpacecraft && (alpha.front() > 0 || alpha.back() < 60))
    r.fail("alpha_deg", "the seed_spacecraft rule (COEFO) needs tables covering 0 to 60 deg");
  if (a.alpha_rule == AlphaRule::kSpacecraftEnvelope && alpha.front() > 0)
    r.fail("alpha_deg/0", short_value(alpha.front()) +
                              ": the spacecraft_envelope rule needs tables starting at 0 deg");
  const bool linear =
      a.alpha_rule == AlphaRule::kLinear || a.alpha_rule == AlphaRule::kLinearEnvelope;
  const Extrapolation ex = linear ? Extrapolation::kLinear : Extrapolation::kHold;
  const Table2D axes(alpha, mach, std::vector<double>(alpha.size() * mach.size(), 0.0), ex,
                     Extrapolation::kHold);
  a.cx = coefficient(r, "cx", axes);
  a.cz = coefficient(r, "cz", axes);
  a.cm = coefficient(r, "cm", axes);
  a.cy_beta = coefficient(r, "cy_per_deg_beta", axes);
  a.cl_beta = coefficient(r, "cl_per_deg_beta", axes);
  a.cn_beta = coefficient(r, "cn_per_deg_beta", axes);
  a.clp = coefficient(r, "clp_per_rad", axes);
  a.clr = coefficient(r, "clr_per_rad", axes);
  a.cnp = coefficient(r, "cnp_per_rad", axes);
  a.cnr = coefficient(r, "cnr_per_rad", axes);
  a.cmq = coefficient(r, "cmq_per_rad", axes);
  // Optional multipliers (1: the tables as written), what a Monte Carlo study disperses.
  auto scale = [&](const std::string& key) {
    if (!r.has(key)) return 1.0;
    const double v = r.number(key);
    if (!(v > 0 && v <= 10)) r.fail(key, short_value(v) + ": must be in (0, 10]");
    return v;
  };
  a.axial_force_scale = scale("axial_force_scale");
  a.normal_force_scale = scale("normal_force_scale");
  if (is_envelope_rule(a.alpha_rule)) {
    a.large_alpha = read_large_alpha(r.object("large_alpha"), mach, a.alpha_rule, alpha);
  } else if (r.has("large_alpha")) {
    r.fail("large_alpha", "only with alpha_rule linear_envelope or spacecraft_envelope");
    r.raw("large_alpha");
  }
  r.finish();
  a.bind_lookup_set();
  return a;
}

EngineSet read_engines(JsonReader r) {
  EngineSet e;
  e.thrust_vac_lbf = r.positive("thrust_vac_lbf");
  e.isp_vac_s = r.positive("isp_vac_s");
  e.exit_area_ft2 = r.non_negative("exit_area_ft2");
  e.gimbal_limit_rad = r.in_range("gimbal_limit_deg", 0.0, 45.0) * kDegToRad;
  e.min_throttle = r.in_range("min_throttle", 0.0, 1.0);
  for (auto& p : r.array_of("positions_ft")) {
    const json& n = p.node();
    if (!n.is_array() || n.size() != 3 || !is_finite_number(n[0]) || !is_finite_number(n[1]) ||
        !is_finite_number(n[2])) {
      p.fail("", short_value(n) + ": an engine position must be [x_ft, y_ft, z_ft]");
      continue;
    }
    e.positions_ft.emplace_back(n[0].get<double>(), n[1].get<double>(), n[2].get<double>());
  }
  if (r.has("positions_ft") && e.positions_ft.empty())
    r.fail("positions_ft", "[]: needs at least one engine");
  if (e.count() > kMaxEngines)
    r.fail("positions_ft", std::to_string(e.count()) + " engines: at most " +
                               std::to_string(kMaxEngines) + " (the autopilots' gimbal model)");
  if (e.exit_area_ft2 * kSeaLevelPressurePsf >= e.thrust_vac_lbf && e.thrust_vac_lbf > 0)
    r.fail("exit_area_ft2", short_value(e.exit_area_ft2) +
                                ": exit area times sea-level pressure must be below the vacuum "
                                "thrust (sea-level thrust would not be positive)");
  // Optional: each engine's thrust as a fraction of thrust_vac_lbf (absent: all 1).
  if (r.has("thrust_factors")) {
    e.thrust_factor = r.numbers("thrust_factors");
    if (!e.thrust_factor.empty() && static_cast<int>(e.thrust_factor.size()) != e.count())
      r.fail("thrust_factors", std::to_string(e.thrust_factor.size()) +
                                   " values: one per engine (" + std::to_string(e.count()) + ")");
    for (std::size_t i = 0; i < e.thrust_factor.size(); ++i)
      if (!(e.thrust_factor[i] > 0.5 && e.thrust_factor[i] <= 1.5))
        r.fail("thrust_factors/" + std::to_string(i),
               short_value(e.thrust_factor[i]) + ": must be in (0.5, 1.5]");
  }
  r.finish();
  return e;
}

MassProperties read_mass(JsonReader r) {
  const auto m = r.increasing("mass_slug", 2);
  auto same_size = [&](const std::string& key) {
    auto v = r.numbers(key, 1);
    if (!v.empty() && v.size() != m.size())
      r.fail(key, std::to_string(v.size()) + " values: must match the " + std::to_string(m.size()) +
                      " mass_slug break points");
    return v;
  };
  const auto x = same_size("xcg_ft"), y = same_size("ycg_ft"), z = same_size("zcg_ft");
  auto inertia = [&](const std::string& key, bool positive) {
    auto v = same_size(key);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (positive && !(v[i] > 0))
        r.fail(key + "/" + std::to_string(i), short_value(v[i]) + ": must be positive");
      v[i] *= 1e6;  // tabulated in millions of slug*ft^2 (5.6)
    }
    return v;
  };
  const auto ixx = inertia("ixx_1e6_slug_ft2", true), iyy = inertia("iyy_1e6_slug_ft2", true),
             izz = inertia("izz_1e6_slug_ft2", true), ixz = inertia("ixz_1e6_slug_ft2", false);
  // Optional: a shift of every CG, [x, y, z] ft (absent: none), each within 10 ft.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  if (r.has("cg_offset_ft")) {
    const auto o = r.numbers("cg_offset_ft", 3);
    if (o.size() != 3)
      r.fail("cg_offset_ft", "must hold exactly 3 numbers [x, y, z]");
    else
      for (int i = 0; i < 3; ++i) {
        if (!(std::abs(o[static_cast<std::size_t>(i)]) <= 10))
          r.fail("cg_offset_ft/" + std::to_string(i),
                 short_value(o[static_cast<std::size_t>(i)]) + ": must be within 10 ft");
        offset[i] = o[static_cast<std::size_t>(i)];
      }
  }
  if (!m.empty() && !(m.front() > 0))
    r.fail("mass_slug/0", short_value(m.front()) + ": must be positive");
  r.finish();
  const bool sizes_ok = strictly_increasing(m) && x.size() == m.size() && y.size() == m.size() &&
                        z.size() == m.size() && ixx.size() == m.size() && iyy.size() == m.size() &&
                        izz.size() == m.size() && ixz.size() == m.size();
  if (!sizes_ok) return {};
  MassProperties mp(m, x, y, z, ixx, iyy, izz, ixz);
  mp.cg_offset_ft = offset;
  return mp;
}

Aerosurfaces read_surfaces(JsonReader r) {
  Aerosurfaces s;
  const auto mach = r.increasing("mach");
  if (!strictly_increasing(mach)) return s;  // already reported
  const char* rule = "must be >= 0 (a magnitude)";
  Table1D up = over_mach(r, "pitch_up_dcm", mach, is_non_negative, rule);
  Table1D down = over_mach(r, "pitch_down_dcm", mach, is_non_negative, rule);
  Table1D roll = over_mach(r, "roll_dcl", mach, is_non_negative, rule);
  Table1D yaw = over_mach(r, "yaw_dcn", mach, is_non_negative, rule);
  r.finish();
  if (up.empty() || down.empty() || roll.empty() || yaw.empty()) return s;
  // One copy of the Mach axis for the four (authority_at locates a Mach once for them all).
  s.pitch_up_dcm = std::move(up);
  s.pitch_down_dcm = s.pitch_up_dcm.with_values(down.y());
  s.roll_dcl = s.pitch_up_dcm.with_values(roll.y());
  s.yaw_dcn = s.pitch_up_dcm.with_values(yaw.y());
  return s;
}

Configuration read_configuration(JsonReader r, const std::string& name) {
  Configuration c;
  c.name = name;
  c.acceleration_limit_g = r.positive("acceleration_limit_g");
  c.max_angular_accel_rad_s2 = r.positive("max_angular_accel_deg_s2") * kDegToRad;
  // Optional (absent: no structural q-alpha limit; a user file of before).
  if (r.has("max_q_alpha_psf_deg")) c.max_q_alpha_psf_deg = r.positive("max_q_alpha_psf_deg");
  c.engines = read_engines(r.object("engines"));
  c.mass = read_mass(r.object("mass_properties"));
  c.aero = read_aero(r.object("aero"));
  // Optional: absent means no aerosurfaces (the mated stack; a user file of before).
  if (r.has("aerosurfaces")) c.surfaces = read_surfaces(r.object("aerosurfaces"));
  r.finish();
  return c;
}

// The mass table must cover the masses the configuration flies at (FAT is not asked to guess).
void check_mass_range(JsonReader& r, const Configuration& c, const std::string& key, double lo_lb,
                      double hi_lb) {
  if (c.mass.empty()) return;
  const double lo = lo_lb / kG0Fps2, hi = hi_lb / kG0Fps2;
  if (c.mass.min_mass_slug() > lo * (1 + 1e-9) || c.mass.max_mass_slug() < hi * (1 - 1e-9)) {
    std::ostringstream msg;
    msg << "[" << c.mass.min_mass_slug() << ", " << c.mass.max_mass_slug()
        << "] slug: break points must cover the configuration's flight masses [" << lo << ", " << hi
        << "] slug";
    r.fail(key + "/mass_properties/mass_slug", msg.str());
  }
}

// stages/orbiter/limits: required (a vehicle without them could not judge an abort; no default
// would fit another vehicle's weight and heating).
OrbiterLimits read_limits(JsonReader r, double dry_weight_lb) {
  OrbiterLimits l;
  l.max_q_psf = r.positive("max_q_psf");
  l.max_heating_rate_btu_ft2_s = r.positive("max_heating_rate_btu_ft2_s");
  l.max_normal_load_g = r.positive("max_normal_load_g");
  l.max_q_alpha_psf_deg = r.positive("max_q_alpha_psf_deg");
  l.max_landing_weight_lb = r.positive("max_landing_weight_lb");
  l.min_glide_alpha_deg = r.in_range("min_glide_alpha_deg", 0.0, 90.0);
  l.max_glide_alpha_deg = r.in_range("max_glide_alpha_deg", 0.0, 90.0);
  l.min_glide_flight_path_deg = r.in_range("min_glide_flight_path_deg", -90.0, 90.0);
  l.max_glide_flight_path_deg = r.in_range("max_glide_flight_path_deg", -90.0, 90.0);
  l.dump_rate_lb_s = r.non_negative("dump_rate_lb_s");
  if (l.min_glide_alpha_deg >= l.max_glide_alpha_deg && r.has("max_glide_alpha_deg"))
    r.fail("max_glide_alpha_deg", short_value(l.max_glide_alpha_deg) +
                                      ": must be above min_glide_alpha_deg " +
                                      short_value(l.min_glide_alpha_deg));
  if (l.min_glide_flight_path_deg >= l.max_glide_flight_path_deg &&
      r.has("max_glide_flight_path_deg"))
    r.fail("max_glide_flight_path_deg", short_value(l.max_glide_flight_path_deg) +
                                            ": must be above min_glide_flight_path_deg " +
                                            short_value(l.min_glide_flight_path_deg));
  if (dry_weight_lb > 0 && l.max_landing_weight_lb > 0 && l.max_landing_weight_lb < dry_weight_lb)
    r.fail("max_landing_weight_lb", short_value(l.max_landing_weight_lb) +
                                        ": below the orbiter dry weight " +
                                        short_value(dry_weight_lb) + " lb (no abort could land)");
  r.finish();
  return l;
}

json limits_summary(const OrbiterLimits& l) {
  return json{{"max_q_psf", l.max_q_psf},
              {"max_heating_rate_btu_ft2_s", l.max_heating_rate_btu_ft2_s},
              {"max_normal_load_g", l.max_normal_load_g},
              {"max_q_alpha_psf_deg", l.max_q_alpha_psf_deg},
              {"max_landing_weight_lb", l.max_landing_weight_lb},
              {"min_glide_alpha_deg", l.min_glide_alpha_deg},
              {"max_glide_alpha_deg", l.max_glide_alpha_deg},
              {"min_glide_flight_path_deg", l.min_glide_flight_path_deg},
              {"max_glide_flight_path_deg", l.max_glide_flight_path_deg},
              {"dump_rate_lb_s", l.dump_rate_lb_s}};
}

const char* rule_name(AlphaRule r) {
  switch (r) {
    case AlphaRule::kLinear:
      return "linear";
    case AlphaRule::kSeedSpacecraft:
      return "seed_spacecraft";
    case AlphaRule::kLinearEnvelope:
      return "linear_envelope";
    case AlphaRule::kSpacecraftEnvelope:
      return "spacecraft_envelope";
  }
  return "linear";
}

// The neutral point at small alpha (0 to 5 deg) and Mach: where dCm/dalpha about the CG
// vanishes, x_ref - c (dCm/da) / (dCZ/da) with Cm about the reference (AERO's moment transfer).
double neutral_point_ft(const AeroTables& t, double mach) {
  const Eigen::Vector3d none = Eigen::Vector3d::Zero();
  const AeroCoefficients c0 = aero_coefficients(t, 0, 0, mach, none, 0);
  const AeroCoefficients c5 = aero_coefficients(t, 5, 0, mach, none, 0);
  const double dcz = c5.cz - c0.cz, dcm = c5.cm - c0.cm;
  return t.reference.moment_ref_ft.x() - t.reference.chord_ft * dcm / dcz;
}

json aero_summary(const Configuration& c, double dry_mass_slug) {
  const AeroTables& t = c.aero;
  const std::vector<double>& m = t.cz.cols().empty() ? std::vector<double>{0.0} : t.cz.cols();
  const double np_low = neutral_point_ft(t, m.front()), np_high = neutral_point_ft(t, m.back());
  const double cg = c.mass.empty() ? 0.0 : c.mass.at(dry_mass_slug).cg_ft.x();
  json j{{"alpha_rule", rule_name(t.alpha_rule)},
         {"moment_ref_x_ft", t.reference.moment_ref_ft.x()},
         {"neutral_point_ft", np_low},
         {"neutral_point_hypersonic_ft", np_high},
         {"empty_cg_x_ft", cg},
         {"empty_static_margin_ft", cg - std::max(np_low, np_high)}};
  if (is_envelope_rule(t.alpha_rule))
    j["large_alpha"] = {{"blend_deg", {t.large_alpha.blend_start_deg, t.large_alpha.blend_end_deg}},
                        {"center_of_pressure_x_ft", t.large_alpha.center_of_pressure_x_ft}};
  return j;
}

json surfaces_summary(const Aerosurfaces& s) {
  if (s.empty()) return nullptr;
  return {{"mach", s.pitch_up_dcm.x()},
          {"pitch_up_dcm", s.pitch_up_dcm.y()},
          {"pitch_down_dcm", s.pitch_down_dcm.y()},
          {"roll_dcl", s.roll_dcl.y()},
          {"yaw_dcn", s.yaw_dcn.y()}};
}

}  // namespace

std::string builtin_vehicle_path() {
  return data_dir() + "/vehicles/lass-161c.json";
}

Vehicle vehicle_from_json(const json& doc, const std::string& source) {
  std::vector<FieldError> errors;
  Vehicle v;
  JsonReader root(doc, "", errors);
  if (!doc.is_object()) {
    errors.push_back({"", short_value(doc) + ": a vehicle file must be a JSON object"});
    throw ValidationError(source, errors);
  }
  root.one_of("schema", {"lass-vehicle/1"});
  v.name = root.string("name");
  v.description = root.string_or("description", "");
  const std::size_t errors_before_stages = errors.size();
  JsonReader stages = root.object("stages");
  JsonReader booster = stages.object("booster");
  v.booster_dry_weight_lb = booster.positive("dry_weight_lb");
  v.booster_propellant_weight_lb = booster.positive("propellant_weight_lb");
  booster.finish();
  JsonReader orbiter = stages.object("orbiter");
  v.orbiter_dry_weight_lb = orbiter.positive("dry_weight_lb");
  v.orbiter_propellant_weight_lb = orbiter.positive("propellant_weight_lb");
  v.orbiter_limits = read_limits(orbiter.object("limits"), v.orbiter_dry_weight_lb);
  orbiter.finish();
  stages.finish();
  const bool stages_valid = errors.size() == errors_before_stages;
  JsonReader configs = root.object("configurations");
  v.mated = read_configuration(configs.object("mated"), "mated");
  v.orbiter = read_configuration(configs.object("orbiter"), "orbiter");
  if (stages_valid) {  // coverage needs valid stage weights
    check_mass_range(configs, v.mated, "mated", v.booster_burnout_weight_lb(), v.gross_weight_lb());
    check_mass_range(configs, v.orbiter, "orbiter", v.orbiter_dry_weight_lb,
                     v.orbiter_gross_weight_lb());
  }
  configs.finish();
  root.finish();
  if (!errors.empty()) throw ValidationError(source, errors);
  return v;
}

json load_vehicle_document(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ValidationError(path, {{"", "cannot open the file for reading"}});
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {  // parse_error; out_of_range for 1e400 (docs/fuzzing.md)
    throw ValidationError(path, {{"", std::string("malformed JSON: ") + e.what()}});
  }
  return doc;
}

const json& builtin_vehicle_document() {
  static const json doc = load_vehicle_document(builtin_vehicle_path());
  return doc;
}

Vehicle load_vehicle(const std::string& path) {
  return vehicle_from_json(load_vehicle_document(path), path);
}

Vehicle load_builtin_vehicle() {
  return load_vehicle(builtin_vehicle_path());
}

// Each stage's own quantities under its name; what the stack does as one body (its lift-off and
// booster burn-out weights, lift-off T/W, the 2.5 g limit) under "mated", so no stack weight is
// read as the booster's.
json vehicle_summary(const Vehicle& v) {
  auto engines = [](const EngineSet& e) {
    const double sl = e.thrust_sea_level_lbf();
    return json{{"engine_count", e.count()},
                {"thrust_sea_level_lbf_per_engine", sl},
                {"thrust_vacuum_lbf_per_engine", e.thrust_vac_lbf},
                {"isp_vacuum_s", e.isp_vac_s},
                {"isp_sea_level_s", e.isp_vac_s * sl / e.thrust_vac_lbf},
                {"exit_area_ft2_per_engine", e.exit_area_ft2},
                {"mass_flow_slug_s_per_engine", e.mass_flow_slug_s()}};
  };
  json booster = engines(v.mated.engines);
  booster["dry_weight_lb"] = v.booster_dry_weight_lb;
  booster["propellant_weight_lb"] = v.booster_propellant_weight_lb;
  json orbiter = engines(v.orbiter.engines);
  orbiter["dry_weight_lb"] = v.orbiter_dry_weight_lb;
  orbiter["propellant_weight_lb"] = v.orbiter_propellant_weight_lb;
  orbiter["gross_weight_lb"] = v.orbiter_gross_weight_lb();
  orbiter["ignition_vacuum_thrust_to_weight"] =
      v.orbiter.engines.count() * v.orbiter.engines.thrust_vac_lbf / v.orbiter_gross_weight_lb();
  orbiter["acceleration_limit_g"] = v.orbiter.acceleration_limit_g;
  orbiter["limits"] = limits_summary(v.orbiter_limits);
  orbiter["aero"] = aero_summary(v.orbiter, v.orbiter_dry_weight_lb / kG0Fps2);
  orbiter["aerosurfaces"] = surfaces_summary(v.orbiter.surfaces);
  const double liftoff_thrust = v.mated.engines.count() * v.mated.engines.thrust_sea_level_lbf();
  return json{{"name", v.name},
              {"description", v.description},
              {"booster", booster},
              {"orbiter", orbiter},
              {"mated",
               {{"liftoff_weight_lb", v.gross_weight_lb()},
                {"booster_burnout_weight_lb", v.booster_burnout_weight_lb()},
                {"liftoff_thrust_sea_level_lbf", liftoff_thrust},
                {"liftoff_thrust_to_weight", liftoff_thrust / v.gross_weight_lb()},
                {"acceleration_limit_g", v.mated.acceleration_limit_g},
                {"aero", aero_summary(v.mated, v.booster_burnout_weight_lb() / kG0Fps2)}}}};
}

}  // namespace lass::api
