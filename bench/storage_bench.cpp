// Google Benchmark of the run archive: samples written through the real storage::Store (its
// writer thread, batched transactions, prepared statements) into a real SQLite file in a
// temporary directory. Each iteration queues a batch of real nominal-run samples (lass::Sample,
// as RunManager passes them; add_sample packs them and the writer stores them in blocks) and
// waits for the commit, so the rate is samples committed per second.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "api/result_json.h"
#include "api/scenario_json.h"
#include "core/sequencer.h"
#include "storage/store.h"

namespace {

namespace fs = std::filesystem;

// Every sample of the nominal run.
const std::vector<lass::Sample>& nominal_samples() {
  static const std::vector<lass::Sample> rows = [] {
    const auto sc = lass::api::scenario_from_json(nlohmann::json::object(), "bench");
    return lass::simulate(sc.vehicle, sc.scenario).samples;
  }();
  return rows;
}

void BM_StoreSamples(benchmark::State& state) {
  const auto batch = static_cast<std::int64_t>(state.range(0));
  const auto& rows = nominal_samples();
  const fs::path dir = fs::temp_directory_path() / ("lass-bench-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    lass::storage::Store store((dir / "bench.db").string());
    const std::int64_t run = store.create_run("bench", "{}", "0000000000000000", "bench");
    store.mark_running(run);
    std::int64_t seq = 0;
    for (auto _ : state) {
      for (std::int64_t i = 0; i < batch; ++i, ++seq) {
        store.add_sample(run, seq, rows[static_cast<std::size_t>(seq) % rows.size()]);
      }
      store.flush();
    }
    state.SetItemsProcessed(state.iterations() * batch);
    state.counters["json_bytes"] =
        static_cast<double>(lass::api::sample_to_json(rows.front()).dump().size());
  }
  // What one sample costs on disk: the archive's size over the samples stored.
  std::uintmax_t bytes = 0;
  for (const auto& f : fs::directory_iterator(dir))
    if (f.is_regular_file()) bytes += f.file_size();
  state.counters["disk_bytes_per_sample"] =
      static_cast<double>(bytes) / static_cast<double>(state.iterations() * batch);
  fs::remove_all(dir);
}
// UseRealTime: the commits happen on the store's writer thread.
BENCHMARK(BM_StoreSamples)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
