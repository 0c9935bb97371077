// lass run FILE|- [--csv FILE] — one launch or free-flight run; the result JSON on standard output.
#include <fstream>
#include <iostream>
#include <memory>

#include "api/errors.h"
#include "api/free_flight_json.h"
#include "api/result_json.h"
#include "api/scenario_json.h"
#include "cli/commands.h"
#include "cli/free_flight_run.h"
#include "core/sequencer.h"

namespace lass::cli {

void add_run_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("run", "Run a scenario (file, or - for standard input)");
  auto file = std::make_shared<std::string>();
  auto csv = std::make_shared<std::string>();
  cmd->add_option("file", *file, "Scenario JSON file, or - for standard input")->required();
  cmd->add_option("--csv", *csv, "Also write the time history as CSV to this file");
  cmd->callback([file, csv, &exit_code] {
    try {
      // Dispatch on the document's kind: free_flight, or a launch (the default).
      const nlohmann::json doc = api::read_json_document(*file);
      if (api::is_free_flight(doc)) {
        exit_code = run_free_flight(doc, api::document_source(*file), *csv);
        return;
      }
      const api::LoadedScenario sc = api::scenario_from_json(doc, api::document_source(*file));
      const SimulationResult r = simulate(sc.vehicle, sc.scenario);
      if (!csv->empty()) {
        std::ofstream out(*csv);
        if (!out) {
          std::cerr << "lass run: --csv " << *csv << ": cannot open for writing\n";
          exit_code = kExitBadInput;
          return;
        }
        out << api::samples_csv(r);
      }
      std::cout << api::result_to_json(r, sc).dump(1) << "\n";
    } catch (const api::ValidationError& e) {
      std::cerr << api::describe(e);
      exit_code = kExitBadInput;
    }
  });
}

void add_scenario_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("scenario", "Print a built-in scenario with every default");
  auto name = std::make_shared<std::string>();
  auto list = std::make_shared<bool>(false);
  auto* name_option =
      cmd->add_option("name", *name, "A built-in scenario's name (--list names them)");
  cmd->add_flag("--list", *list, "Print the built-in scenarios' names, one a line")
      ->excludes(name_option);
  cmd->callback([name, list, &exit_code] {
    if (*list) {
      for (const auto& n : api::builtin_scenario_names()) std::cout << n << "\n";
      return;
    }
    if (name->empty()) {
      std::cerr << "lass scenario: a scenario's name is required (lass scenario --list)\n";
      exit_code = kExitBadInput;
      return;
    }
    try {
      std::cout << api::builtin_scenario(*name).dump(2) << "\n";
    } catch (const api::ValidationError& e) {
      std::cerr << api::describe(e);
      exit_code = kExitBadInput;
    }
  });
}

}  // namespace lass::cli
