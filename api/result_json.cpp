#include "api/result_json.h"

#include <cstdio>

#include "api/abort_json.h"
#include "api/csv_writer.h"
#include "api/result_strings.h"
#include "api/telemetry.h"
#include "core/abort_outcome.h"
#include "core/constants.h"

namespace lass::api {
namespace {

using nlohmann::json;

json orbit_json(const OrbitSummary& o) {
  return json{{"altitude_ft", o.altitude_ft},
              {"radius_ft", o.radius_ft},
              {"inertial_velocity_fps", o.velocity_fps},
              {"flight_path_deg", o.flight_path_rad * kRadToDeg},
              {"perigee_alt_ft", o.perigee_alt_ft},
              {"apogee_alt_ft", o.apogee_alt_ft},
              {"inclination_deg", o.inclination_rad * kRadToDeg},
              {"semi_major_axis_ft", o.semi_major_axis_ft},
              {"eccentricity", o.eccentricity}};
}

json vec(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

}  // namespace

std::string code_version() {
  return LASS_CODE_VERSION;
}

const std::vector<std::string>& sample_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const auto& p : telemetry_dictionary()) k.push_back(p.key);
    return k;
  }();
  return keys;
}

json sample_to_json(const Sample& s) {
  json j = json::object();
  for (const auto& p : telemetry_dictionary()) {
    if (p.text)
      j[p.key] = p.text(s);
    else
      j[p.key] = p.value(s);
  }
  return j;
}

json result_to_json(const SimulationResult& r, const LoadedScenario& scenario, bool with_samples) {
  const EarthModel& e = scenario.scenario.earth;
  json events = json::array();
  for (const auto& ev : r.events)
    events.push_back({{"t_s", ev.t_s}, {"kind", ev.kind}, {"detail", ev.detail}});
  const LaunchTargets& tg = r.targets;
  json doc{
      {"status", to_string(r.status)},
      {"termination_reason", termination_reason_string(r)},
      {"end_t_s", r.end_t_s},
      {"code_version", code_version()},
      {"scenario_hash", scenario.hash},
      {"scenario_name", scenario.scenario.name},
      {"vehicle", scenario.vehicle.name},
      {"constants",
       {{"mu_ft3_s2", e.mu_ft3_s2},
        {"earth_mean_radius_ft", e.mean_radius_ft},
        {"earth_equatorial_radius_ft", e.equatorial_radius_ft},
        {"earth_flattening", e.flattening},
        {"earth_rotation_rad_s", e.rotation_rad_s},
        {"g0_fps2", kG0Fps2}}},
      {"launch_azimuth_deg", r.launch_azimuth_rad * kRadToDeg},
      {"events", events},
      {"target",
       {{"r_d_ft", tg.r_d_ft},
        {"altitude_ft", tg.r_d_ft - e.mean_radius_ft},
        {"rdot_d_fps", tg.rdot_d_fps},
        {"zdot_d_fps", tg.zdot_d_fps},
        {"inertial_velocity_fps", tg.target_velocity_fps},
        {"flight_path_deg", std::atan2(tg.rdot_d_fps, tg.zdot_d_fps) * kRadToDeg},
        {"perigee_alt_ft", tg.perigee_radius_ft - e.mean_radius_ft},
        {"apogee_alt_ft", tg.apogee_radius_ft - e.mean_radius_ft},
        {"inclination_deg", r.target_inclination_rad * kRadToDeg}}},
      {"peaks",
       {{"max_q_psf", r.peaks.max_q_psf},
        {"max_q_t_s", r.peaks.max_q_t_s},
        {"max_accel_g", r.peaks.max_accel_g},
        {"max_accel_mated_g", r.peaks.max_accel_mated_g},
        {"max_accel_orbiter_g", r.peaks.max_accel_orbiter_g},
        {"max_alpha_deg", r.peaks.max_alpha_rad * kRadToDeg},
        {"max_heating_rate_btu_ft2_s", r.peaks.max_heating_btu_ft2_s},
        {"max_attitude_error_after_eguidance_deg",
         r.peaks.max_attitude_error_after_eguidance_rad * kRadToDeg},
        {"max_attitude_error_transient_deg", r.peaks.max_attitude_error_transient_rad * kRadToDeg},
        {"max_q_alpha_psf_deg", r.peaks.max_q_alpha_psf_deg},
        {"max_q_alpha_t_s", r.peaks.max_q_alpha_t_s}}}};
  doc["structural_breach"] = nullptr;
  if (r.structural_breach)
    doc["structural_breach"] = {{"limit", r.structural_breach->limit},
                                {"value", r.structural_breach->value},
                                {"limit_value", r.structural_breach->limit_value},
                                {"t_s", r.structural_breach->t_s},
                                {"reason", limit_breach_text(*r.structural_breach)}};
  if (r.insertion) {
    const InsertionSummary& in = *r.insertion;
    json ins = orbit_json(in.orbit);
    ins["t_s"] = in.t_s;
    ins["r_eci_ft"] = vec(in.r_eci_ft);
    ins["v_eci_fps"] = vec(in.v_eci_fps);
    ins["propellant_remaining_lb"] = in.propellant_remaining_lb;
    ins["velocity_error_fps"] = in.velocity_error_fps;
    doc["insertion"] = ins;
  } else {
    doc["insertion"] = nullptr;
  }
  if (r.abort) {
    const AbortSummary& a = *r.abort;
    json terminal = nullptr;
    if (a.terminal_reached)
      terminal = {{"t_s", a.terminal_t_s},
                  {"altitude_ft", a.terminal_altitude_ft},
                  {"relative_velocity_fps", a.terminal_relative_velocity_fps},
                  {"lat_deg", a.terminal_lat_rad * kRadToDeg},
                  {"lon_deg", a.terminal_lon_rad * kRadToDeg},
                  {"range_to_site_nmi", a.terminal_range_to_site_nmi},
                  {"alpha_deg", a.terminal_alpha_rad * kRadToDeg},
                  {"relative_flight_path_deg", a.terminal_relative_flight_path_rad * kRadToDeg},
                  {"weight_lb", a.terminal_weight_lb}};
    json limit = nullptr;
    if (a.limit_broken)
      limit = {{"limit", a.limit_broken->limit},
               {"value", a.limit_broken->value},
               {"limit_value", a.limit_broken->limit_value},
               {"t_s", a.limit_broken->t_s}};
    doc["abort"] = {
        {"commanded_t_s", a.commanded_t_s},
        {"cutoff_t_s", a.cutoff_t_s ? json(*a.cutoff_t_s) : json(nullptr)},
        {"cutoff_reason",
         to_string(a.cutoff_reason) ? json(*to_string(a.cutoff_reason)) : json(nullptr)},
        {"terminal", terminal},
        {"max_q_psf", a.max_q_psf},
        {"max_accel_g", a.max_accel_g},
        {"max_normal_load_g", a.max_normal_load_g},
        {"max_alpha_deg", a.max_alpha_rad * kRadToDeg},
        {"max_heating_rate_btu_ft2_s", a.max_heating_btu_ft2_s},
        {"max_q_alpha_psf_deg", a.max_q_alpha_psf_deg},
        {"limit_broken", limit},
        {"outcome", to_string(a.outcome)},
        {"outcome_reason", a.outcome_reason},
        {"cause", a.cause},
        {"margin", a.margin},
        {"mode", a.decision ? "auto" : to_string(a.mode_flown)},
        {"mode_flown", to_string(a.mode_flown)},
        {"failure", to_string(a.failure)},
        {"site_name", a.site_name.empty() ? json(nullptr) : json(a.site_name)},
        {"settings", abort_settings(a)},
        {"candidates", candidates_json(a)},
        {"orbit", a.orbit ? json{{"perigee_alt_nmi", a.orbit->perigee_alt_ft / kFtPerNmi},
                                 {"apogee_alt_nmi", a.orbit->apogee_alt_ft / kFtPerNmi},
                                 {"inclination_deg", a.orbit->inclination_rad * kRadToDeg}}
                          : json(nullptr)}};
  } else {
    doc["abort"] = nullptr;
  }
  if (with_samples) {
    json samples = json::array();
    for (const auto& s : r.samples) samples.push_back(sample_to_json(s));
    doc["samples"] = samples;
  }
  return doc;
}

std::string samples_csv(const SimulationResult& r) {
  const auto& dict = telemetry_dictionary();
  std::string out;
  CsvWriter csv(out);
  for (const auto& p : dict) csv.text(p.key);
  csv.end_row();
  for (const auto& s : r.samples) {
    for (const auto& p : dict) p.text ? csv.text(p.text(s)) : csv.number(p.value(s));
    csv.end_row();
  }
  return out;
}

}  // namespace lass::api
