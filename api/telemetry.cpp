#include "api/telemetry.h"

#include "core/constants.h"

namespace lass::api {
namespace {

constexpr double kDeg = kRadToDeg;

TelemetryParameter num(const char* key, const char* name, const char* group, const char* unit,
                       const char* description, const char* symbol, const char* format,
                       double (*value)(const Sample&)) {
  return {key, name, group, unit, description, symbol, format, value, nullptr};
}

TelemetryParameter txt(const char* key, const char* name, const char* group,
                       const char* description, const char* symbol,
                       const char* (*text)(const Sample&)) {
  return {key, name, group, "", description, symbol, "%s", nullptr, text};
}

std::vector<TelemetryParameter> build() {
  using S = const Sample&;
  return {
      num("t_s", "Ground elapsed time", "pilot", "s", "Time from liftoff", "T", "%.1f",
          [](S s) { return s.t_s; }),
      txt("phase", "Flight phase", "pilot",
          "boost, staging, orbiter_coast, orbiter_burn, orbit_coast, abort_burn, abort_coast",
          "IES/ISEP", [](S s) { return to_string(s.phase); }),
      num("altitude_ft", "Altitude", "pilot", "ft", "Above the oblate earth (Fischer ellipsoid)",
          "EHV", "%.0f", [](S s) { return s.altitude_ft; }),
      num("altitude_rate_fps", "Altitude rate", "pilot", "ft/s", "Inertial radial velocity",
          "h-dot", "%.1f", [](S s) { return s.altitude_rate_fps; }),
      num("inertial_velocity_fps", "Inertial velocity", "pilot", "ft/s", "|V_P|", "EVP(4)", "%.1f",
          [](S s) { return s.inertial_velocity_fps; }),
      num("relative_velocity_fps", "Relative velocity", "pilot", "ft/s", "Airspeed, earth-relative",
          "VA(4)", "%.1f", [](S s) { return s.relative_velocity_fps; }),
      num("inertial_flight_path_deg", "Inertial flight-path angle", "pilot", "deg",
          "Of the inertial velocity above the horizon", "gamma", "%.3f",
          [](S s) { return s.inertial_flight_path_rad * kDeg; }),
      num("relative_flight_path_deg", "Relative flight-path angle", "pilot", "deg",
          "Of the air-relative velocity above the horizon", "gamma_R", "%.3f",
          [](S s) { return s.relative_flight_path_rad * kDeg; }),
      num("lat_deg", "Latitude", "pilot", "deg", "Geocentric latitude", "ELATC", "%.4f",
          [](S s) { return s.lat_rad * kDeg; }),
      num("lon_deg", "Longitude", "pilot", "deg", "Earth-fixed longitude, east positive", "ELONGC",
          "%.4f", [](S s) { return s.lon_rad * kDeg; }),
      num("mach", "Mach number", "pilot", "", "Airspeed over the speed of sound", "MACH", "%.2f",
          [](S s) { return s.mach; }),
      num("q_psf", "Dynamic pressure", "pilot", "lb/ft^2", "rho V^2 / 2", "QUE", "%.1f",
          [](S s) { return s.q_psf; }),
      num("alpha_deg", "Angle of attack", "pilot", "deg", "atan(V_AB3 / V_AB1)", "ALPHA", "%.2f",
          [](S s) { return s.alpha_rad * kDeg; }),
      num("beta_deg", "Sideslip angle", "pilot", "deg", "asin(V_AB2 / V_AB4)", "BETA", "%.2f",
          [](S s) { return s.beta_rad * kDeg; }),
      num("q_alpha_psf_deg", "Dynamic pressure times total angle of attack", "study", "lb/ft^2 deg",
          "q x angle(body X, V_A): the structural load winds raise", "q-alpha", "%.0f",
          [](S s) { return s.q_psf * s.total_alpha_rad * kDeg; }),
      num("accel_g", "Acceleration", "pilot", "g", "Non-gravitational acceleration (thrust + aero)",
          "A_B", "%.3f", [](S s) { return s.accel_g; }),
      num("thrust_accel_g", "Thrust acceleration", "study", "g", "Thrust over mass", "EATT", "%.3f",
          [](S s) { return s.thrust_accel_g; }),
      num("throttle", "Throttle", "study", "", "Fractional throttle setting", "EPT", "%.3f",
          [](S s) { return s.throttle; }),
      num("weight_lb", "Weight", "pilot", "lb", "Vehicle mass times g0", "AMT", "%.0f",
          [](S s) { return s.weight_lb; }),
      num("fuel_remaining_lb", "Fuel remaining", "pilot", "lb", "Usable propellant of the stage",
          "RWV", "%.0f", [](S s) { return s.fuel_remaining_lb; }),
      num("range_from_pad_nmi", "Range from pad", "pilot", "nmi", "Great circle, earth-fixed pad",
          "PRLP", "%.1f", [](S s) { return s.range_from_pad_nmi; }),
      num("range_to_site_nmi", "Range to landing site", "pilot", "nmi",
          "Great circle to the abort landing site", "PRLS", "%.1f",
          [](S s) { return s.range_to_site_nmi; }),
      num("compass_heading_deg", "Compass heading", "pilot", "deg",
          "Azimuth of the relative velocity from north", "PSI_CH", "%.2f",
          [](S s) { return s.compass_heading_rad * kDeg; }),
      num("range_heading_deg", "Range-heading angle", "pilot", "deg",
          "From the track to the landing-site direction, positive right", "PSI_RH", "%.2f",
          [](S s) { return s.range_heading_rad * kDeg; }),
      num("bank_deg", "Bank angle", "pilot", "deg", "About the relative velocity", "PHI_BA", "%.2f",
          [](S s) { return s.bank_rad * kDeg; }),
      num("pitch_lv_deg", "Pitch (local vertical)", "pilot", "deg", "Nose above the local horizon",
          "theta_LV", "%.2f", [](S s) { return s.pitch_lv_rad * kDeg; }),
      num("yaw_lv_deg", "Yaw (local vertical)", "pilot", "deg", "Nose azimuth from north", "psi_LV",
          "%.2f", [](S s) { return s.yaw_lv_rad * kDeg; }),
      num("roll_lv_deg", "Roll (local vertical)", "pilot", "deg", "Right wing down", "phi_LV",
          "%.2f", [](S s) { return s.roll_lv_rad * kDeg; }),
      num("pitch_deg", "Euler pitch", "study", "deg", "Platform Euler angle theta", "ETHETA",
          "%.2f", [](S s) { return s.theta_rad * kDeg; }),
      num("yaw_deg", "Euler yaw", "study", "deg", "Platform Euler angle psi", "EPSI", "%.2f",
          [](S s) { return s.psi_rad * kDeg; }),
      num("roll_deg", "Euler roll", "study", "deg", "Platform Euler angle phi", "EPHI", "%.2f",
          [](S s) { return s.phi_rad * kDeg; }),
      num("pitch_cmd_deg", "Desired pitch", "study", "deg", "Guidance command", "GTHED", "%.2f",
          [](S s) { return s.theta_cmd_rad * kDeg; }),
      num("yaw_cmd_deg", "Desired yaw", "study", "deg", "Guidance command", "GPSID", "%.2f",
          [](S s) { return s.psi_cmd_rad * kDeg; }),
      num("roll_cmd_deg", "Desired roll", "study", "deg", "Guidance command", "GPHID", "%.2f",
          [](S s) { return s.phi_cmd_rad * kDeg; }),
      num("pitch_error_deg", "Pitch attitude error", "study", "deg", "Body, desired minus actual",
          "ADPDES", "%.3f", [](S s) { return s.pitch_error_rad * kDeg; }),
      num("yaw_error_deg", "Yaw attitude error", "study", "deg", "Body, desired minus actual",
          "ADYDES", "%.3f", [](S s) { return s.yaw_error_rad * kDeg; }),
      num("roll_error_deg", "Roll attitude error", "study", "deg", "Body, desired minus actual",
          "ADRDES", "%.3f", [](S s) { return s.roll_error_rad * kDeg; }),
      num("p_deg_s", "Roll rate", "study", "deg/s", "Body rate about X", "EPB", "%.3f",
          [](S s) { return s.p_rad_s * kDeg; }),
      num("q_deg_s", "Pitch rate", "study", "deg/s", "Body rate about Y", "EQB", "%.3f",
          [](S s) { return s.q_rad_s * kDeg; }),
      num("r_deg_s", "Yaw rate", "study", "deg/s", "Body rate about Z", "ERB", "%.3f",
          [](S s) { return s.r_rad_s * kDeg; }),
      num("pitch_gimbal_deg", "Pitch gimbal, engine 1", "study", "deg", "Total pitch gimbal",
          "EBP(1)", "%.2f", [](S s) { return s.pitch_gimbal_rad * kDeg; }),
      num("yaw_gimbal_deg", "Yaw gimbal, engine 1", "study", "deg", "Yaw gimbal", "EBY(1)", "%.2f",
          [](S s) { return s.yaw_gimbal_rad * kDeg; }),
      num("pitch_gimbal_2_deg", "Pitch gimbal, engine 2", "study", "deg", "Total pitch gimbal",
          "EBP(2)", "%.2f", [](S s) { return s.pitch_gimbal_2_rad * kDeg; }),
      num("yaw_gimbal_2_deg", "Yaw gimbal, engine 2", "study", "deg", "Yaw gimbal", "EBY(2)",
          "%.2f", [](S s) { return s.yaw_gimbal_2_rad * kDeg; }),
      num("tgo_s", "Time to go", "study", "s", "Burn time to the guidance target", "TGO / TGOT",
          "%.1f", [](S s) { return s.tgo_s; }),
      txt("guidance_mode", "Guidance mode", "study",
          "pitch_profile, e_guidance_*, abort_open_loop, abort_closed_loop, post_burnout", "KGUID",
          [](S s) { return s.guidance_mode; }),
      num("tag_r_fps2", "Desired acceleration, radial", "study", "ft/s^2", "Guidance frame X (up)",
          "TAG(1)", "%.2f", [](S s) { return s.tag_r_fps2; }),
      num("tag_y_fps2", "Desired acceleration, cross", "study", "ft/s^2", "Guidance frame Y",
          "TAG(2)", "%.2f", [](S s) { return s.tag_y_fps2; }),
      num("tag_z_fps2", "Desired acceleration, downrange", "study", "ft/s^2", "Guidance frame Z",
          "TAG(3)", "%.2f", [](S s) { return s.tag_z_fps2; }),
      num("vg_fps", "Velocity to be gained", "study", "ft/s", "|V_G|", "TDVG(4)", "%.1f",
          [](S s) { return s.vg_fps; }),
      num("aero_fx_lbf", "Aero force X", "study", "lbf", "Body axes", "DFAB(1)", "%.0f",
          [](S s) { return s.aero_fx_lbf; }),
      num("aero_fy_lbf", "Aero force Y", "study", "lbf", "Body axes", "DFAB(2)", "%.0f",
          [](S s) { return s.aero_fy_lbf; }),
      num("aero_fz_lbf", "Aero force Z", "study", "lbf", "Body axes", "DFAB(3)", "%.0f",
          [](S s) { return s.aero_fz_lbf; }),
      num("aero_mx_ftlbf", "Aero moment X", "study", "ft*lbf", "About the CG", "DMAXB", "%.0f",
          [](S s) { return s.aero_mx_ftlbf; }),
      num("aero_my_ftlbf", "Aero moment Y", "study", "ft*lbf", "About the CG", "DMAYB", "%.0f",
          [](S s) { return s.aero_my_ftlbf; }),
      num("aero_mz_ftlbf", "Aero moment Z", "study", "ft*lbf", "About the CG", "DMAZB", "%.0f",
          [](S s) { return s.aero_mz_ftlbf; }),
      num("surface_my_ftlbf", "Aerosurface moment Y", "study", "ft*lbf",
          "Elevons and body flap trimming the static aero moment, about the CG", "DMSYB", "%.0f",
          [](S s) { return s.surface_my_ftlbf; }),
      num("trim_saturated", "Trim saturated", "study", "",
          "1: the static aero moment exceeds the aerosurfaces' authority on some axis", "ITRIMS",
          "%.0f", [](S s) { return s.trim_saturated ? 1.0 : 0.0; }),
      num("heating_rate_btu_ft2_s", "Heating rate", "study", "BTU/ft^2/s",
          "Stagnation point, 1 ft nose radius (5.5.2)", "QDOT", "%.2f",
          [](S s) { return s.heating_btu_ft2_s; }),
  };
}

}  // namespace

const std::vector<TelemetryParameter>& telemetry_dictionary() {
  static const std::vector<TelemetryParameter> dict = build();
  return dict;
}

nlohmann::json telemetry_dictionary_json() {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : telemetry_dictionary())
    out.push_back({{"key", p.key},
                   {"name", p.name},
                   {"group", p.group},
                   {"unit", p.unit},
                   {"description", p.description},
                   {"lass_symbol", p.lass_symbol},
                   {"format", p.format}});
  return out;
}

}  // namespace lass::api
