#pragma once
// `lass montecarlo --mpi`: the study's cases shared over the MPI ranks (Open MPI; mpirun, srun)
// through a work queue on rank 0 (cli/mpi_case_queue.h): a rank takes its next cases when it is
// ready for them, so ranks on cores of different speed (a shared host, mixed nodes) all finish
// together; static shares would leave the study waiting for the slowest rank. Each rank then
// formats its own rows' text for the printed document (the largest serial part otherwise) and
// sends it with the rows' figures (as JSON, whose numbers read back as the same doubles; without
// the drawn inputs, which rank 0 redraws from the case index); rank 0 merges them in case order,
// so it prints the single-process document byte for byte.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "api/montecarlo.h"

namespace lass::cli {

struct MpiUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A setting of the MPI run that cannot be used (LASS_MPI_MESSAGE_BYTES), refused before MPI
// starts.
struct MpiSettingError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Every rank's rows in case order, with each row's text for api::montecarlo_document_text.
struct MergedStudy {
  api::MonteCarloResult result;
  std::vector<std::string> row_texts;
};

// Rank 0: every rank's rows, merged; the other ranks: nullopt. Initialises and finalises MPI.
// Throws MpiUnavailable when this build has no MPI, MpiSettingError for a bad
// LASS_MPI_MESSAGE_BYTES (the largest piece a rank's text is sent in; default 1 GiB).
std::optional<MergedStudy> run_montecarlo_mpi(const api::MonteCarloStudy& study,
                                              unsigned jobs_per_rank);

}  // namespace lass::cli
