// lass backup — a consistent copy of a run archive while `lass serve` writes to it (SQLite's
// online backup API, storage/backup.h; restore in docs/operations.md).
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/commands.h"
#include "storage/backup.h"

namespace lass::cli {

void add_backup_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "backup", "Copy a run archive consistently, also while a server writes to it");
  struct Args {
    std::string src, dst;
    bool force = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--db", args->src, "The archive to copy (the server's --db)")->required();
  cmd->add_option("--to", args->dst, "The copy; written beside it first, then renamed")->required();
  cmd->add_flag("--force", args->force, "Replace --to when it exists (never done without)");
  cmd->callback([args, &exit_code] {
    try {
      storage::BackupOptions options;
      options.force = args->force;
      const auto s = storage::backup_archive(args->src, args->dst, options);
      std::cout
          << nlohmann::json{{"source", args->src},        {"destination", args->dst},
                            {"pages", s.pages},           {"page_size_bytes", s.page_size_bytes},
                            {"size_bytes", s.size_bytes}, {"runs", s.runs},
                            {"steps", s.steps},           {"integrity_ok", s.integrity == "ok"},
                            {"elapsed_s", s.elapsed_s}}
                 .dump()
          << "\n";
    } catch (const storage::BackupRefused& e) {
      std::cerr << "lass backup: " << e.what() << "\n";
      exit_code = kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "lass backup: failed: " << e.what() << "\n";
      exit_code = 1;
    }
  });
}

}  // namespace lass::cli
