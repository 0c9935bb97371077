// lass burnout-fit [SCENARIO] — re-derives TARGET's Figure 22 coefficients (5.9.2) for the
// scenario's vehicle by flying unpowered coasts from the intermediate target to its terminal
// energy state; prints them as the scenario's abort.burnout_fit block.
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "api/errors.h"
#include "api/scenario_json.h"
#include "cli/commands.h"
#include "core/burnout_coast.h"

namespace lass::cli {

namespace {

struct Options {
  std::string file;
  double from_fps = 8000, to_fps = 22000;
  int samples = 29;
  std::string alpha_law = "pbc";
  double alpha_deg = 50;
  double weight_lb = 0;
};

[[noreturn]] void refuse(const std::string& option, const std::string& value,
                         const std::string& rule) {
  throw api::ValidationError("lass burnout-fit", {{option, value + ": " + rule}});
}
void check(bool ok, const std::string& option, double value, const std::string& rule) {
  if (!ok) refuse(option, nlohmann::json(value).dump(), rule);
}

nlohmann::json run(const Options& o) {
  api::LoadedScenario sc =
      o.file.empty() ? api::scenario_from_json(api::builtin_scenario("abort-downrange"), "builtin")
                     : api::load_scenario(o.file);
  const AbortConfig& ab = sc.scenario.abort;
  BurnoutCoastConfig c = burnout_coast_config(sc.vehicle);
  c.earth = sc.scenario.earth;
  c.burnout_altitude_ft = ab.intermediate_altitude_ft;
  c.pbc.terminal_velocity_fps = ab.terminal_velocity_fps;
  c.pbc.terminal_altitude_ft = ab.terminal_altitude_ft;
  if (o.alpha_law != "pbc" && o.alpha_law != "constant")
    refuse("--alpha-law", o.alpha_law, "one of pbc, constant");
  c.pbc_alpha_law = o.alpha_law == "pbc";
  check(o.alpha_deg > 0 && o.alpha_deg <= 90, "--alpha-deg", o.alpha_deg, "in (0, 90]");
  c.alpha_e_rad = o.alpha_deg * kDegToRad;
  if (o.weight_lb != 0) {
    check(o.weight_lb > 0, "--weight-lb", o.weight_lb, "> 0");
    c.mass_slug = o.weight_lb / kG0Fps2;
  }
  c.pbc.alpha_high_rad = c.alpha_e_rad;
  const double unit = burnout_velocity_unit_fps(c.earth, c.burnout_altitude_ft);
  check(o.from_fps > 0, "--from-fps", o.from_fps, "> 0");
  check(o.to_fps > o.from_fps, "--to-fps", o.to_fps, "> --from-fps");
  check(o.to_fps < unit, "--to-fps", o.to_fps,
        "below the circular speed at the intermediate altitude (" + std::to_string(unit) +
            " ft/s): faster coasts do not come down");
  check(o.samples >= 3 && o.samples <= 1000, "--samples", o.samples, "in [3, 1000]");

  const BurnoutFitDerivation d =
      derive_burnout_fit(sc.vehicle.orbiter.aero, c, o.from_fps, o.to_fps, o.samples);
  nlohmann::json coasts = nlohmann::json::array();
  for (size_t i = 0; i < d.coasts.size(); ++i) {
    const BurnoutCoast& k = d.coasts[i];
    const double v = d.speeds_fps[i];
    coasts.push_back({{"burnout_velocity_fps", v},
                      {"velocity_over_unit", v / unit},
                      {"reached", k.reached},
                      {"theta_c_rad", k.theta_rad},
                      {"range_nmi", k.theta_rad * c.earth.mean_radius_ft / kFtPerNmi},
                      {"coast_time_s", k.time_s},
                      {"max_normal_load_g", k.max_normal_load_g},
                      {"fit_velocity_over_unit", d.fit.ok ? d.fit.fit(k.theta_rad) : NAN}});
  }
  nlohmann::json out = {
      {"vehicle", sc.vehicle.name},
      {"alpha_law", o.alpha_law},
      {"alpha_e_deg", o.alpha_deg},
      {"intermediate_altitude_ft", c.burnout_altitude_ft},
      {"terminal_energy",
       {{"velocity_fps", ab.terminal_velocity_fps}, {"altitude_ft", ab.terminal_altitude_ft}}},
      {"velocity_unit_fps", unit},
      {"ok", d.fit.ok},
      {"samples_used", d.fit.samples_used},
      {"rms_residual", d.fit.rms_residual},
      {"coasts", coasts}};
  if (d.fit.ok) {
    out["burnout_fit"] = {{"a0", d.fit.fit.a0}, {"a1", d.fit.fit.a1}, {"a2", d.fit.fit.a2}};
    out["peak_theta_c_rad"] = d.fit.fit.peak_theta_rad();
  }
  return out;
}

}  // namespace

void add_burnout_fit_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "burnout-fit", "Re-derive the Figure 22 burnout fit by flying the vehicle's coasts");
  cmd->add_option("scenario", o->file,
                  "Scenario JSON whose vehicle, intermediate altitude and terminal energy state "
                  "are used, or - for standard input (default: abort-downrange)");
  cmd->add_option("--from-fps", o->from_fps, "Lowest burnout speed, ft/s (default 8000)");
  cmd->add_option("--to-fps", o->to_fps, "Highest burnout speed, ft/s (default 22000)");
  cmd->add_option("--samples", o->samples, "Coasts flown, evenly spaced (default 29)");
  cmd->add_option("--alpha-law", o->alpha_law,
                  "pbc: PBC's angle-of-attack law (alpha_E above 220,000 ft); constant: alpha_E "
                  "throughout, the seed's curves (default pbc)");
  cmd->add_option("--alpha-deg", o->alpha_deg, "alpha_E, deg (default 50)");
  cmd->add_option("--weight-lb", o->weight_lb,
                  "Orbiter weight at burnout, lb (default: dry, the propellant depleted as the "
                  "seed's targeting intends)");
  cmd->callback([o, &exit_code] {
    try {
      const nlohmann::json out = run(*o);
      std::cout << out.dump(1) << "\n";
      if (!out["ok"].get<bool>()) exit_code = 1;
    } catch (const api::ValidationError& e) {
      std::cerr << api::describe(e);
      exit_code = kExitBadInput;
    }
  });
}

}  // namespace lass::cli
