// lass montecarlo FILE [--cases N] [--seed S] [--jobs N] [--abort-times T0:T1:DT] [--case K
// [--at T]] [--csv FILE] [--mpi] — a Monte Carlo study (api/montecarlo.h, docs/montecarlo.md).
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "api/errors.h"
#include "api/free_flight_json.h"
#include "api/montecarlo.h"
#include "cli/commands.h"
#include "cli/mpi_shards.h"

namespace lass::cli {

void add_montecarlo_command(CLI::App& app, int& exit_code) {
  struct Options {
    std::string file, csv, abort_times;
    std::optional<std::size_t> cases, case_index;
    std::optional<std::uint64_t> seed;
    std::optional<double> at;
    std::optional<unsigned> jobs;
    bool mpi = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "montecarlo", "Fly a scenario's dispersions block: P(success) with 90 % confidence bounds");
  cmd->add_option("file", o->file, "Scenario JSON with a dispersions block, or - for stdin")
      ->required();
  cmd->add_option("--cases", o->cases, "Number of cases (default: the block's)");
  cmd->add_option("--seed", o->seed, "Seed (default: the block's)");
  cmd->add_option("--jobs", o->jobs,
                  "Threads per process (default: all hardware threads; 1 per rank with --mpi)");
  cmd->add_option("--abort-times", o->abort_times,
                  "T0:T1:DT: fork every case's launch at these abort times (its abort block)");
  cmd->add_option("--case", o->case_index, "Print case K as a scenario `lass run` flies instead");
  cmd->add_option("--at", o->at, "With --case: the abort time of that case's row");
  cmd->add_option("--csv", o->csv, "Also write the rows as CSV to this file");
  cmd->add_flag("--mpi", o->mpi, "Shard the cases over the MPI ranks (mpirun -np N lass ...)");
  cmd->callback([o, &exit_code] {
    try {
      const nlohmann::json doc = api::read_json_document(o->file);
      api::StudyOverrides ov;
      ov.cases = o->cases;
      ov.seed = o->seed;
      ov.abort_times = o->abort_times;
      const api::MonteCarloStudy study =
          api::study_from_json(doc, api::document_source(o->file), ov);
      if (o->case_index) {
        if (*o->case_index >= study.base.dispersions.cases)
          throw api::ValidationError(
              "montecarlo", {{"--case", std::to_string(*o->case_index) + ": the study has " +
                                            std::to_string(study.base.dispersions.cases) +
                                            " cases (0 to cases - 1)"}});
        std::cout << api::case_scenario(study, *o->case_index, o->at).dump(2) << "\n";
        return;
      }
      std::optional<api::MonteCarloResult> result;
      std::vector<std::string> row_texts;  // formatted by the ranks that flew them
      if (o->mpi) {
        auto merged = run_montecarlo_mpi(study, o->jobs.value_or(1));
        if (!merged) return;  // not rank 0: rank 0 prints
        result = std::move(merged->result);
        row_texts = std::move(merged->row_texts);
      } else {
        result = api::run_montecarlo(study, o->jobs.value_or(0));
      }
      if (!o->csv.empty()) {
        std::ofstream out(o->csv);
        if (!out) {
          std::cerr << "lass montecarlo: --csv " << o->csv << ": cannot open for writing\n";
          exit_code = kExitBadInput;
          return;
        }
        out << api::montecarlo_csv(study, *result);
      }
      std::cout << api::montecarlo_document_text(study, *result, o->mpi ? &row_texts : nullptr)
                << "\n";
    } catch (const api::ValidationError& e) {
      std::cerr << api::describe(e);
      exit_code = kExitBadInput;
    } catch (const MpiUnavailable& e) {
      std::cerr << "lass montecarlo: --mpi: " << e.what() << "\n";
      exit_code = kExitBadInput;
    } catch (const MpiSettingError& e) {
      std::cerr << "lass montecarlo: --mpi: " << e.what() << "\n";
      exit_code = kExitBadInput;
    }
  });
}

}  // namespace lass::cli
