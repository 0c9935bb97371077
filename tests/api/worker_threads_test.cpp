// api/worker_threads.h: every thread runs the work; a thrown exception reaches the caller after
// all threads have finished, and the others see `failed` (an exception left in a std::thread, or
// a joinable thread destroyed, would end the process instead).
#include "api/worker_threads.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>

namespace {

using lass::api::run_on_threads;

TEST(WorkerThreads, EveryThreadRunsTheWork) {
  std::atomic<int> ran{0};
  run_on_threads(3, [&](const std::atomic<bool>&) { ++ran; });
  EXPECT_EQ(ran, 3);
}

TEST(WorkerThreads, TheFirstExceptionReachesTheCallerAfterAllFinished) {
  std::atomic<int> saw_failed{0};
  std::atomic<bool> thrown{false};
  auto work = [&](const std::atomic<bool>& failed) {
    if (!thrown.exchange(true)) throw std::runtime_error("case 7: no orbiter ignition");
    // The others wait for the failure to be visible, then stop, as a batch loop does.
    while (!failed) std::this_thread::yield();
    ++saw_failed;
  };
  try {
    run_on_threads(3, work);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "case 7: no orbiter ignition");
  }
  EXPECT_EQ(saw_failed, 2);  // both others ran to the end after the failure
}

}  // namespace
