#pragma once
// Subcommands of build/lass; each lives in its own cli/<name>_command.cpp.

#include <CLI/CLI.hpp>

namespace lass::cli {

// Exit status of a command whose input was invalid (a message on stderr names the field).
inline constexpr int kExitBadInput = 2;

void add_atmosphere_command(CLI::App& app, int& exit_code);
void add_vehicle_command(CLI::App& app, int& exit_code);
void add_run_command(CLI::App& app, int& exit_code);
void add_scenario_command(CLI::App& app, int& exit_code);
void add_sweep_command(CLI::App& app, int& exit_code);
void add_montecarlo_command(CLI::App& app, int& exit_code);
void add_parameters_command(CLI::App& app, int& exit_code);
void add_schema_command(CLI::App& app, int& exit_code);
void add_burnout_fit_command(CLI::App& app, int& exit_code);
void add_serve_command(CLI::App& app, int& exit_code);
void add_backup_command(CLI::App& app, int& exit_code);

}  // namespace lass::cli
