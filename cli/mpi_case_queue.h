#pragma once
// The work queue of `lass montecarlo --mpi` (cli/mpi_shards.h): rank 0 holds the next case to
// fly, and every rank takes cases from it as it goes, so a rank on a slower core (or a busier
// node) simply flies fewer. Rank 0 flies cases one at a time from the counter while a thread of
// its own answers the other ranks' requests, each for a chunk of cases; a rank asks for its next
// chunk as soon as it starts one, so it never waits for the answer while there is work. Which
// rank flies a case changes nothing in the document: a case's rows depend on its index alone.
#ifdef LASS_HAVE_MPI

#include <mpi.h>

#include <atomic>
#include <cstddef>
#include <deque>
#include <optional>
#include <thread>

namespace lass::cli {

class MpiCaseQueue {
 public:
  // Collective over `world`. Needs MPI_THREAD_SERIALIZED (rank 0's answering thread).
  MpiCaseQueue(MPI_Comm world, std::size_t cases);
  // Collective: every rank's last request answered, rank 0's thread joined.
  ~MpiCaseQueue();
  MpiCaseQueue(const MpiCaseQueue&) = delete;
  MpiCaseQueue& operator=(const MpiCaseQueue&) = delete;

  // The next case for this rank, nullopt when the study has none left. From one thread at a time
  // (api::MonteCarloControl::next_case's lock).
  std::optional<std::size_t> next();

  // Cases per request: about 256 requests per rank over a study, at least 1.
  static std::size_t chunk_for(std::size_t cases, int ranks);

 private:
  void answer_requests();  // rank 0's thread
  void ask();              // post the request for the next chunk

  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
  std::size_t cases_ = 0, chunk_ = 1;
  std::atomic<std::size_t> counter_{0};  // rank 0: the next case not handed out
  std::thread answering_;
  // Other ranks: the chunk in hand, and the request in flight for the next one.
  std::deque<std::size_t> in_hand_;
  bool asked_ = false, last_ = false;
  unsigned long long answer_[2] = {0, 0};  // [first, end) of the chunk answered
  MPI_Request ask_request_ = MPI_REQUEST_NULL, answer_request_ = MPI_REQUEST_NULL;
  int ask_token_ = 0;
};

}  // namespace lass::cli

#endif
