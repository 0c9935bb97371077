// build/lass — command-line entry point of LASS.
#include <exception>
#include <iostream>

#include "cli/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"LASS: Launch and Abort Simulation for Spacecraft (D2-118387-1A)"};
  app.require_subcommand(1);
  int exit_code = 0;
  lass::cli::add_atmosphere_command(app, exit_code);
  lass::cli::add_vehicle_command(app, exit_code);
  lass::cli::add_scenario_command(app, exit_code);
  lass::cli::add_run_command(app, exit_code);
  lass::cli::add_sweep_command(app, exit_code);
  lass::cli::add_montecarlo_command(app, exit_code);
  lass::cli::add_parameters_command(app, exit_code);
  lass::cli::add_schema_command(app, exit_code);
  lass::cli::add_burnout_fit_command(app, exit_code);
  lass::cli::add_serve_command(app, exit_code);
  lass::cli::add_backup_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : lass::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "lass: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}
