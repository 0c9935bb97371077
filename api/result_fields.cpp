// The field tables of the result documents: `lass run` of a launch (api/result_json.cpp) and of
// a free flight (api/free_flight_json.cpp), and `lass sweep` (api/sweep.cpp). The samples' rows
// come from the telemetry dictionary (api/telemetry.cpp) and the free-flight sample keys.
#include "api/document_fields.h"
#include "api/free_flight_json.h"
#include "api/telemetry.h"
#include "core/simulation_result.h"

namespace lass::api {

using nlohmann::json;
using T = FieldType;

namespace {

FieldSpec number(const std::string& path, const std::string& meaning) {
  return field(path, T::kNumber, meaning);
}

void add(std::vector<FieldSpec>& to, std::vector<FieldSpec> rows) {
  for (auto& r : rows) to.push_back(std::move(r));
}

// An orbit summary (insertion and target share these rows).
void orbit_rows(std::vector<FieldSpec>& f, const std::string& p) {
  add(f,
      {number(p + "/altitude_ft", "above the mean radius"),
       number(p + "/inertial_velocity_fps", ""), number(p + "/flight_path_deg", "inertial"),
       number(p + "/perigee_alt_ft", "above the mean radius"),
       number(p + "/apogee_alt_ft", "above the mean radius"), number(p + "/inclination_deg", "")});
}

const std::vector<nlohmann::json> kModes = {"launch_site", "downrange", "orbit"};

// An abort's settings (api/abort_json.h): the abort-block fields the flight used besides the
// request's, under `p`.
void settings_rows(std::vector<FieldSpec>& f, const std::string& p) {
  add(f, {field(p, T::kObject,
                "the abort-block fields flown besides the request's: merged into the scenario's "
                "abort block they fly the same abort as a fixed mode"),
          one_of(p + "/mode", kModes, ""), field(p + "/landing_site", T::kObject, "").opt(),
          field(p + "/landing_site/name", T::kString, ""),
          number(p + "/landing_site/lat_deg", "TLAT, geocentric"),
          number(p + "/landing_site/lon_deg", "TLONG"),
          field(p + "/burnout_fit", T::kObject, "").opt(), number(p + "/burnout_fit/a0", ""),
          number(p + "/burnout_fit/a1", ""), number(p + "/burnout_fit/a2", ""),
          number(p + "/intermediate_altitude_ft", "").opt(),
          field(p + "/terminal_energy", T::kObject, "").opt(),
          number(p + "/terminal_energy/velocity_fps", ""), number(p + "/roll_deg", "").opt(),
          number(p + "/open_loop_propellant_fraction", "").opt()});
}

const char* kCauses =
    "the physical cause of a miss or loss, \"\" for a success: dynamic_pressure_over_limit, "
    "heating_over_limit, normal_load_over_limit, q_alpha_over_limit, ground_impact, "
    "loss_of_control, time_limit, diverged, over_landing_weight, site_out_of_glide_range, "
    "terminal_altitude_outside_window, orbit_perigee_too_low (sweep rows also no_abort)";
const char* kMargin =
    "dimensionless: the smallest fractional margin of the criteria (> 0 inside every one, < 0 "
    "the worst shortfall, -1 without a terminal state or orbit; docs/aborts.md)";

// Every reason core's FUN can end a launch run with (core/simulation_result.h), in its order.
std::string termination_reasons() {
  std::string text;
  for (int r = static_cast<int>(TerminationReason::kCoastComplete);
       r < static_cast<int>(TerminationReason::kInitiaFailed); ++r)
    text += std::string(to_string(static_cast<TerminationReason>(r))) + ", ";
  return text + "or `initia: ` and INITIA's message";
}

std::vector<FieldSpec> launch_result() {
  std::vector<FieldSpec> f = {
      one_of("status", {"completed", "failed"}, ""),
      field("termination_reason", T::kString, termination_reasons()),
      number("end_t_s", "time of the last cycle"),
      field("code_version", T::kString, "build version (git describe)"),
      field("scenario_hash", T::kString, "FNV-1a-64 of the canonical scenario, 16 hex digits"),
      field("scenario_name", T::kString, ""),
      field("vehicle", T::kString, "the vehicle data set's name"),
      field("constants", T::kObject, "the earth model flown"),
      number("constants/mu_ft3_s2", ""),
      number("constants/earth_mean_radius_ft", ""),
      number("constants/earth_equatorial_radius_ft", ""),
      number("constants/earth_flattening", ""),
      number("constants/earth_rotation_rad_s", ""),
      number("constants/g0_fps2", ""),
      number("launch_azimuth_deg", "the azimuth flown"),
      field(
          "events", T::kObjects,
          "in time order: liftoff, thrust_limit_start, pitch_profile_cutoff, booster_cutoff, "
          "separation, orbiter_ignition, insertion or orbiter_depletion; q_alpha_over_limit (the "
          "structural limit, once); with an abort "
          "abort_commanded, closed_loop_start, abort_cutoff, limit_broken, propellant_dump_start, "
          "propellant_dump_end, terminal_energy_outside_glide, terminal_energy_state; end (its "
          "detail: the termination reason)"),
      number("events/t_s", ""),
      field("events/kind", T::kString, ""),
      field("events/detail", T::kString, ""),
      field("target", T::kObject, "INITIA's target"),
      number("target/r_d_ft", ""),
      number("target/rdot_d_fps", ""),
      number("target/zdot_d_fps", ""),
  };
  orbit_rows(f, "target");
  add(f,
      {
          field("peaks", T::kObject, "extremes of the flight"),
          number("peaks/max_q_psf", ""),
          number("peaks/max_q_t_s", "time of max_q_psf"),
          number("peaks/max_accel_g", ""),
          number("peaks/max_accel_mated_g", ""),
          number("peaks/max_accel_orbiter_g", ""),
          number("peaks/max_alpha_deg", "while q > 1 psf"),
          number("peaks/max_heating_rate_btu_ft2_s", "stagnation point, 1 ft nose radius"),
          number("peaks/max_attitude_error_after_eguidance_deg",
                 "settled: from 15 s after each commanded step"),
          number("peaks/max_attitude_error_transient_deg", ""),
          number("peaks/max_q_alpha_psf_deg",
                 "q times the total angle of attack while the engines burn"),
          number("peaks/max_q_alpha_t_s", "time of max_q_alpha_psf_deg"),
          field("structural_breach", T::kObject,
                "the first time the flying configuration's structural q-alpha limit "
                "(max_q_alpha_psf_deg of the vehicle's configuration) was exceeded under thrust "
                "before any abort: the vehicle is lost there; null if never")
              .null_ok(),
          field("structural_breach/limit", T::kString, "max_q_alpha_psf_deg"),
          number("structural_breach/value", "psf deg"),
          number("structural_breach/limit_value", "psf deg"),
          number("structural_breach/t_s", "when"),
          field("structural_breach/reason", T::kString, "for a reader"),
          field("insertion", T::kObject, "the insertion state; null without insertion").null_ok(),
      });
  orbit_rows(f, "insertion");
  add(f,
      {
          number("insertion/radius_ft", ""),
          number("insertion/semi_major_axis_ft", ""),
          number("insertion/eccentricity", ""),
          number("insertion/t_s", ""),
          field("insertion/r_eci_ft", T::kNumbers,
                "earth-inertial frame of 5.2.3, Z north, X through Greenwich at liftoff")
              .items(3, 3),
          field("insertion/v_eci_fps", T::kNumbers, "").items(3, 3),
          number("insertion/propellant_remaining_lb", ""),
          number("insertion/velocity_error_fps", ""),
          field("abort", T::kObject, "the abort's summary; null without an abort").null_ok(),
          number("abort/commanded_t_s", ""),
          number("abort/cutoff_t_s", "null: the burn never ended").null_ok(),
          one_of("abort/cutoff_reason", {"tgo", "fuel"}, "").null_ok(),
          field("abort/terminal", T::kObject, "the terminal energy state; null if not reached")
              .null_ok(),
          number("abort/terminal/t_s", ""),
          number("abort/terminal/altitude_ft", ""),
          number("abort/terminal/relative_velocity_fps", ""),
          number("abort/terminal/lat_deg", ""),
          number("abort/terminal/lon_deg", ""),
          number("abort/terminal/range_to_site_nmi", ""),
          number("abort/terminal/alpha_deg", "in the glide window of orbiter.limits"),
          number("abort/terminal/relative_flight_path_deg",
                 "gamma_R, in the glide window of orbiter.limits"),
          number("abort/terminal/weight_lb", "after the propellant dump"),
          number("abort/max_q_psf", "from the abort command to the end"),
          number("abort/max_accel_g", "from the abort command to the end"),
          number("abort/max_normal_load_g",
                 "aerodynamic, -F_z / (m g0), from the abort command to the end"),
          number("abort/max_alpha_deg", "while q > 1 psf, from the abort command to the end"),
          number("abort/max_heating_rate_btu_ft2_s",
                 "1 ft reference stagnation heating, from the abort command to the end"),
          number("abort/max_q_alpha_psf_deg",
                 "q times the total angle of attack while the abort engines burn"),
          field("abort/limit_broken", T::kObject,
                "the first orbiter limit broken after the abort command; null if none")
              .null_ok(),
          field("abort/limit_broken/limit", T::kString,
                "its field name in orbiter.limits: max_q_psf, max_heating_rate_btu_ft2_s, "
                "max_normal_load_g or max_q_alpha_psf_deg"),
          number("abort/limit_broken/value", "the value that broke it, in the limit's unit"),
          number("abort/limit_broken/limit_value", "the limit, in its unit"),
          number("abort/limit_broken/t_s", "when it was first broken"),
          one_of("abort/outcome", {"success", "miss", "loss"}, ""),
          field("abort/outcome_reason", T::kString, ""),
          field("abort/cause", T::kString, kCauses),
          number("abort/margin", kMargin),
          one_of("abort/mode", {"launch_site", "downrange", "orbit", "auto"}, "as requested"),
          one_of("abort/mode_flown", kModes, "for mode auto the determinator's pick"),
          one_of("abort/failure", {"booster_shutdown", "orbiter_engine_out"}, ""),
          field("abort/site_name", T::kString, "flown to; null for an abort to orbit").null_ok(),
          field("abort/orbit", T::kObject,
                "abort to orbit: the orbit at the end of the burn; null otherwise")
              .null_ok(),
          number("abort/orbit/perigee_alt_nmi", "above SRMEAN"),
          number("abort/orbit/apogee_alt_nmi", "above SRMEAN"),
          number("abort/orbit/inclination_deg", ""),
          field("abort/candidates", T::kObjects,
                "mode auto: every candidate flown in fast time at the abort time, in order; "
                "[] otherwise"),
          one_of("abort/candidates/mode", kModes, ""),
          field("abort/candidates/site_name", T::kString, "null for the abort to orbit").null_ok(),
          one_of("abort/candidates/outcome", {"success", "miss", "loss"}, ""),
          field("abort/candidates/outcome_reason", T::kString, ""),
          number("abort/candidates/range_to_site_nmi", "null: no terminal state").null_ok(),
          number("abort/candidates/terminal_altitude_ft", "null: no terminal state").null_ok(),
          number("abort/candidates/margin", kMargin),
          field("abort/candidates/margins", T::kNumbers,
                "dimensionless: every criterion's margin, smallest first (the first is margin); "
                "margins within 1e-9 tie and the next decides the pick"),
      });
  settings_rows(f, "abort/settings");
  settings_rows(f, "abort/candidates/settings");
  add(f, {
             field("samples", T::kObjects,
                   "every sample_interval_s; the keys of `lass parameters` (absent over HTTP: "
                   "GET /api/runs/{id}/samples)")
                 .opt(),
         });
  for (const auto& p : telemetry_dictionary())
    f.push_back(field(std::string("samples/") + p.key, p.text ? T::kString : T::kNumber,
                      p.name + (p.unit.empty() ? "" : ", " + p.unit)));
  return f;
}

std::vector<FieldSpec> free_flight_result() {
  std::vector<FieldSpec> f = {
      one_of("status", {"completed", "failed"}, ""),
      one_of("termination_reason", {"duration", "ground_impact", "non_finite_state"}, ""),
      number("end_t_s", ""),
      field("code_version", T::kString, "build version (git describe)"),
      field("scenario_hash", T::kString, "FNV-1a-64 of the canonical scenario, 16 hex digits"),
      field("scenario_name", T::kString, ""),
      one_of("kind", {"free_flight"}, ""),
      one_of("integrator", {"rk4", "rk4_euler", "lass"}, ""),
      number("step_s", ""),
      field("constants", T::kObject, "the planet flown"),
      number("constants/mu_ft3_s2", ""),
      number("constants/earth_equatorial_radius_ft", ""),
      number("constants/earth_flattening", ""),
      number("constants/earth_rotation_rad_s", ""),
      number("constants/j2", ""),
      number("constants/g0_fps2", ""),
      field("events", T::kObjects, "in time order"),
      number("events/t_s", ""),
      field("events/kind", T::kString, ""),
      field("events/detail", T::kString, ""),
      field("samples", T::kObjects, "every sample_interval_s"),
  };
  for (const auto& k : free_flight_sample_keys()) f.push_back(number("samples/" + k, ""));
  return f;
}

std::vector<FieldSpec> sweep_result() {
  std::vector<FieldSpec> f = {
      field("rows", T::kObjects, "one per abort time, in time order"),
      number("rows/abort_time_s", ""),
      one_of("rows/outcome", {"success", "miss", "loss"}, ""),
      field("rows/outcome_reason", T::kString, ""),
      number("rows/range_to_site_nmi", "null: the terminal state was not reached").null_ok(),
      number("rows/terminal_altitude_ft", "null: the terminal state was not reached").null_ok(),
      number("rows/max_accel_g", ""),
      number("rows/max_q_psf", ""),
      number("rows/max_alpha_deg", ""),
      one_of("rows/mode_flown", kModes, "for mode auto the determinator's pick"),
      field("rows/site_name", T::kString, "null for an abort to orbit").null_ok(),
      field("rows/cause", T::kString, kCauses),
      number("rows/margin", kMargin),
      field("rows/available", T::kObject,
            "mode auto: whether any candidate of each mode succeeded (false otherwise)"),
      field("rows/available/launch_site", T::kBoolean, ""),
      field("rows/available/downrange", T::kBoolean, ""),
      field("rows/available/orbit", T::kBoolean, ""),
      field("summary", T::kObject,
            "counts over the rows; a cancelled or interrupted sweep keeps the rows flown so far "
            "(the first cases of the range) and adds complete = false and cases_total"),
      field("summary/cases", T::kInteger, "rows in this result").at_least(0),
      field("summary/success", T::kInteger, "").at_least(0),
      field("summary/miss", T::kInteger, "").at_least(0),
      field("summary/loss", T::kInteger, "").at_least(0),
      field("summary/success_intervals", T::kNumberPairs,
            "abort-time intervals of consecutive successes"),
      number("summary/intact_fraction", "successes over rows"),
      field("summary/boundaries", T::kObjects,
            "mode auto, in time order: negative_return (the last abort time a return succeeds), "
            "first_downrange / last_downrange (a downrange abort does), press_to_orbit (an abort "
            "to orbit succeeds from here to the end of the range)"),
      field("summary/boundaries/name", T::kString, ""),
      number("summary/boundaries/t_s", "abort time"),
      field("summary/gaps", T::kObjects, "runs of abort times without an intact abort"),
      number("summary/gaps/from_s", ""),
      number("summary/gaps/to_s", ""),
      field("summary/gaps/reason", T::kString, "the most common cause over the run (rows/cause)"),
      number("summary/gaps/margin", "the best margin over the run"),
      one_of("summary/complete", {false}, "present only on a partial result").opt(),
      field("summary/cases_total", T::kInteger, "cases of the range; only on a partial result")
          .at_least(0)
          .opt(),
  };
  settings_rows(f, "rows/settings");
  return f;
}

}  // namespace

const std::vector<FieldSpec>& launch_result_fields() {
  static const std::vector<FieldSpec> f = launch_result();
  return f;
}
const std::vector<FieldSpec>& free_flight_result_fields() {
  static const std::vector<FieldSpec> f = free_flight_result();
  return f;
}
const std::vector<FieldSpec>& sweep_result_fields() {
  static const std::vector<FieldSpec> f = sweep_result();
  return f;
}

}  // namespace lass::api
