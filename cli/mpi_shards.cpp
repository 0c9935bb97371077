#include "cli/mpi_shards.h"

#include "cli/mpi_case_queue.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#ifdef LASS_HAVE_MPI
#include <mpi.h>
#endif

namespace lass::cli {

#ifdef LASS_HAVE_MPI

namespace {

// Rank 0: every rank's `text` concatenated, with each rank's length and offset.
struct Gathered {
  std::string all;
  std::vector<std::uint64_t> lengths, offsets;
  std::string_view part(int r) const {
    const auto i = static_cast<std::size_t>(r);
    return std::string_view(all).substr(offsets[i], lengths[i]);
  }
};

// MPI counts are ints: one message carries at most 2^31 - 1 bytes, and a cluster study's printed
// rows pass that (2,000 cases x 83 abort times print ~0.5 GB; four times that is past 2 GiB). So
// each rank's text travels in pieces of at most this many bytes (1 GiB; LASS_MPI_MESSAGE_BYTES
// sets it, for an interconnect that prefers smaller messages, and for the test of the pieces).
std::uint64_t message_bytes() {
  constexpr std::uint64_t kDefault = std::uint64_t{1} << 30;
  constexpr std::uint64_t kMpiCountMax = 2147483647;
  const char* text = std::getenv("LASS_MPI_MESSAGE_BYTES");
  if (text == nullptr || *text == '\0') return kDefault;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (*end != '\0' || v == 0 || v > kMpiCountMax)
    throw MpiSettingError("LASS_MPI_MESSAGE_BYTES: '" + std::string(text) +
                          "' is not a byte count from 1 to 2147483647");
  return v;
}

Gathered gather_text(const std::string& text, int rank, int size, std::uint64_t piece_bytes) {
  constexpr int kPieceTag = 71;
  Gathered g;
  const std::uint64_t length = text.size();
  g.lengths.resize(rank == 0 ? static_cast<std::size_t>(size) : 0);
  g.offsets.resize(g.lengths.size());
  MPI_Gather(&length, 1, MPI_UINT64_T, g.lengths.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  auto piece = [piece_bytes](std::uint64_t left) {
    return static_cast<int>(std::min(left, piece_bytes));
  };
  if (rank != 0) {
    for (std::uint64_t at = 0; at < length; at += piece_bytes)
      MPI_Send(text.data() + at, piece(length - at), MPI_CHAR, 0, kPieceTag, MPI_COMM_WORLD);
    return g;
  }
  std::uint64_t total = 0;
  for (std::size_t r = 0; r < g.lengths.size(); ++r) {
    g.offsets[r] = total;
    total += g.lengths[r];
  }
  g.all.resize(total);
  std::copy(text.begin(), text.end(), g.all.begin());
  for (int r = 1; r < size; ++r) {
    const auto i = static_cast<std::size_t>(r);
    for (std::uint64_t at = 0; at < g.lengths[i]; at += piece_bytes)
      MPI_Recv(g.all.data() + g.offsets[i] + at, piece(g.lengths[i] - at), MPI_CHAR, r, kPieceTag,
               MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  }
  return g;
}

}  // namespace

std::optional<MergedStudy> run_montecarlo_mpi(const api::MonteCarloStudy& study,
                                              unsigned jobs_per_rank) {
  const std::uint64_t piece_bytes = message_bytes();  // refused before MPI starts
  int initialised = 0, threads = MPI_THREAD_SINGLE;
  MPI_Initialized(&initialised);
  if (initialised)
    MPI_Query_thread(&threads);
  else
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &threads);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  api::MonteCarloResult mine;
  if (threads >= MPI_THREAD_SERIALIZED) {
    MpiCaseQueue queue(MPI_COMM_WORLD, study.base.dispersions.cases);
    api::MonteCarloControl control;
    control.next_case = [&queue] { return queue.next(); };
    mine = api::run_montecarlo(study, jobs_per_rank, control);
  } else {  // an MPI without threads for rank 0's queue: static cyclic shares
    mine = api::run_montecarlo(study, jobs_per_rank, {}, static_cast<std::size_t>(size),
                               static_cast<std::size_t>(rank));
  }
  // This rank's rows as printed, one after another, and each one's length.
  std::string texts;
  nlohmann::json share = {{"cases_done", mine.cases_done}, {"complete", mine.complete}};
  share["text_lengths"] = nlohmann::json::array();
  share["rows"] = nlohmann::json::array();
  for (const auto& row : mine.rows) {
    const std::string t = api::montecarlo_row_text(study, row);
    texts += t;
    share["text_lengths"].push_back(t.size());
    if (rank != 0) {  // rank 0 keeps its own rows as they are
      nlohmann::json j = api::montecarlo_row_to_json(study, row);
      j.erase("inputs");
      share["rows"].push_back(std::move(j));
    }
  }
  const Gathered shares = gather_text(share.dump(), rank, size, piece_bytes);
  const Gathered row_texts = gather_text(texts, rank, size, piece_bytes);
  MPI_Finalize();
  if (rank != 0) return std::nullopt;

  struct Flown {
    api::MonteCarloRow row;
    std::string_view text;
  };
  std::vector<Flown> flown;
  api::MonteCarloResult out;
  out.cases_done = 0;
  for (int r = 0; r < size; ++r) {
    const nlohmann::json part = nlohmann::json::parse(shares.part(r));
    out.cases_done += part.at("cases_done").get<std::size_t>();
    out.complete = out.complete && part.at("complete").get<bool>();
    const std::string_view text = row_texts.part(r);
    std::size_t at = 0;
    const auto& lengths = part.at("text_lengths");
    // A case's rows come together (its launch, or its aborts): its draws are made once.
    std::optional<std::size_t> drawn_case;
    std::vector<double> drawn;
    for (std::size_t i = 0; i < lengths.size(); ++i) {
      const auto n = lengths[i].get<std::size_t>();
      if (r == 0) {
        flown.push_back({std::move(mine.rows[i]), text.substr(at, n)});
      } else {
        const nlohmann::json& j = part.at("rows")[i];
        const auto k = j.at("case").get<std::size_t>();
        if (drawn_case != k) drawn = api::case_inputs(study, k), drawn_case = k;
        flown.push_back({api::montecarlo_row_from_json(study, j, &drawn), text.substr(at, n)});
      }
      at += n;
    }
  }
  // Case order, then abort-time order (each rank's rows are already in that order).
  std::stable_sort(flown.begin(), flown.end(), [](const Flown& a, const Flown& b) {
    return a.row.case_index < b.row.case_index;
  });
  MergedStudy merged;
  for (auto& f : flown) {
    merged.row_texts.emplace_back(f.text);
    out.rows.push_back(std::move(f.row));
  }
  merged.result = std::move(out);
  return merged;
}

#else

std::optional<MergedStudy> run_montecarlo_mpi(const api::MonteCarloStudy&, unsigned) {
  throw MpiUnavailable("this lass was built without MPI (install libopenmpi-dev: scripts/setup)");
}

#endif

}  // namespace lass::cli
