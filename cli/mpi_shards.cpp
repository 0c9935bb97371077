#include "cli/mpi_shards.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#ifdef LASS_HAVE_MPI
#include <mpi.h>
#endif

namespace lass::cli {

#ifdef LASS_HAVE_MPI

std::optional<api::MonteCarloResult> run_montecarlo_mpi(const api::MonteCarloStudy& study,
                                                        unsigned jobs_per_rank) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) MPI_Init(nullptr, nullptr);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const api::MonteCarloResult mine = api::run_montecarlo(
      study, jobs_per_rank, {}, static_cast<std::size_t>(size), static_cast<std::size_t>(rank));
  nlohmann::json share = {{"cases_done", mine.cases_done}, {"complete", mine.complete}};
  share["rows"] = nlohmann::json::array();
  for (const auto& row : mine.rows)
    share["rows"].push_back(api::montecarlo_row_to_json(study, row));
  const std::string text = share.dump();

  const int length = static_cast<int>(text.size());
  std::vector<int> lengths(rank == 0 ? size : 0), offsets(rank == 0 ? size : 0);
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string all;
  if (rank == 0) {
    int total = 0;
    for (int r = 0; r < size; ++r) {
      offsets[static_cast<std::size_t>(r)] = total;
      total += lengths[static_cast<std::size_t>(r)];
    }
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR,
              0, MPI_COMM_WORLD);
  MPI_Finalize();
  if (rank != 0) return std::nullopt;

  api::MonteCarloResult out;
  out.cases_done = 0;
  for (int r = 0; r < size; ++r) {
    const auto at = static_cast<std::size_t>(offsets[static_cast<std::size_t>(r)]);
    const auto n = static_cast<std::size_t>(lengths[static_cast<std::size_t>(r)]);
    const nlohmann::json part = nlohmann::json::parse(all.substr(at, n));
    out.cases_done += part.at("cases_done").get<std::size_t>();
    out.complete = out.complete && part.at("complete").get<bool>();
    for (const auto& row : part.at("rows"))
      out.rows.push_back(api::montecarlo_row_from_json(study, row));
  }
  // Case order, then abort-time order (each rank's rows are already in that order).
  std::stable_sort(out.rows.begin(), out.rows.end(),
                   [](const api::MonteCarloRow& a, const api::MonteCarloRow& b) {
                     return a.case_index < b.case_index;
                   });
  return out;
}

#else

std::optional<api::MonteCarloResult> run_montecarlo_mpi(const api::MonteCarloStudy&, unsigned) {
  throw MpiUnavailable("this lass was built without MPI (install libopenmpi-dev: scripts/setup)");
}

#endif

}  // namespace lass::cli
