#pragma once
// The batch runners' threads (sweeps, Monte Carlo studies): `work` runs on the caller's thread
// and on threads - 1 more until it returns. The first exception any of them throws is rethrown
// in the caller once every thread has finished: an exception must not leave a std::thread, nor a
// joinable thread be destroyed — either ends the process. `work(failed)` may read `failed` to
// stop early once another thread has thrown.
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace lass::api {

template <class Work>
void run_on_threads(std::size_t threads, Work&& work) {
  std::atomic<bool> failed{false};
  std::exception_ptr first;
  std::mutex mutex;
  auto guarded = [&] {
    try {
      work(static_cast<const std::atomic<bool>&>(failed));
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!first) first = std::current_exception();
      failed.store(true);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(threads);
  try {
    for (std::size_t j = 1; j < threads; ++j) pool.emplace_back(guarded);
  } catch (const std::system_error&) {
    // No more threads to be had: the ones started and this one do the work.
  }
  guarded();
  for (auto& t : pool) t.join();
  if (first) std::rethrow_exception(first);
}

}  // namespace lass::api
