#include "cli/mpi_case_queue.h"

#ifdef LASS_HAVE_MPI

#include <algorithm>
#include <chrono>

namespace lass::cli {

namespace {

constexpr int kAskTag = 1, kAnswerTag = 2;
// How long rank 0's answering thread sleeps when no request waits. A rank asks for its next chunk
// as it starts one (a few ms of flying at the least), so the wait is hidden; at 100 us the
// wake-ups alone took ~10 % of rank 0's core (0.3 s of system time in a 3 s study).
constexpr auto kIdle = std::chrono::milliseconds(1);

}  // namespace

std::size_t MpiCaseQueue::chunk_for(std::size_t cases, int ranks) {
  return std::max<std::size_t>(1, cases / (256 * static_cast<std::size_t>(std::max(ranks, 1))));
}

MpiCaseQueue::MpiCaseQueue(MPI_Comm world, std::size_t cases) : cases_(cases) {
  MPI_Comm_dup(world, &comm_);  // the queue's messages apart from the caller's
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  chunk_ = chunk_for(cases, size_);
  if (rank_ == 0 && size_ > 1) answering_ = std::thread([this] { answer_requests(); });
}

MpiCaseQueue::~MpiCaseQueue() {
  if (rank_ == 0) {
    if (answering_.joinable()) answering_.join();
  } else if (asked_) {  // left before the queue ran dry (an error): take the answer
    MPI_Wait(&ask_request_, MPI_STATUS_IGNORE);
    MPI_Wait(&answer_request_, MPI_STATUS_IGNORE);
  }
  MPI_Comm_free(&comm_);
}

// Answers requests until every other rank has been told there is nothing left.
void MpiCaseQueue::answer_requests() {
  int told_done = 0;
  while (told_done < size_ - 1) {
    int token = 0;
    MPI_Request request;
    MPI_Irecv(&token, 1, MPI_INT, MPI_ANY_SOURCE, kAskTag, comm_, &request);
    MPI_Status status;
    for (int arrived = 0;;) {
      MPI_Test(&request, &arrived, &status);
      if (arrived) break;
      std::this_thread::sleep_for(kIdle);
    }
    const std::size_t first = std::min(counter_.fetch_add(chunk_), cases_);
    const unsigned long long chunk[2] = {first, std::min(first + chunk_, cases_)};
    if (chunk[0] == chunk[1]) ++told_done;
    MPI_Send(chunk, 2, MPI_UNSIGNED_LONG_LONG, status.MPI_SOURCE, kAnswerTag, comm_);
  }
}

void MpiCaseQueue::ask() {
  MPI_Irecv(answer_, 2, MPI_UNSIGNED_LONG_LONG, 0, kAnswerTag, comm_, &answer_request_);
  MPI_Isend(&ask_token_, 1, MPI_INT, 0, kAskTag, comm_, &ask_request_);
  asked_ = true;
}

std::optional<std::size_t> MpiCaseQueue::next() {
  if (rank_ == 0) {
    const std::size_t k = counter_.fetch_add(1);
    if (k >= cases_) return std::nullopt;
    return k;
  }
  if (in_hand_.empty() && !last_) {
    if (!asked_) ask();
    MPI_Wait(&ask_request_, MPI_STATUS_IGNORE);
    MPI_Wait(&answer_request_, MPI_STATUS_IGNORE);
    asked_ = false;
    for (auto k = answer_[0]; k < answer_[1]; ++k) in_hand_.push_back(static_cast<std::size_t>(k));
    if (in_hand_.empty())
      last_ = true;  // rank 0 has told this rank it is done: ask no more
    else
      ask();  // the next chunk is on its way while this one is flown
  }
  if (in_hand_.empty()) return std::nullopt;
  const std::size_t k = in_hand_.front();
  in_hand_.pop_front();
  return k;
}

}  // namespace lass::cli

#endif
