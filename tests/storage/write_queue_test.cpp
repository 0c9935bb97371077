// The archive's write queue is bounded (storage/store.h, kMaxQueuedWrites): while the writer
// cannot commit (here another connection holds the database's write lock), a producer finds the
// queue full and waits instead of queueing without bound; once the writer commits again every
// write is stored, none dropped.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "storage/store.h"

namespace lass::storage {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class WriteQueue : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lass-write-queue-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string db() const { return (dir_ / "archive.db").string(); }
  fs::path dir_;
};

Sample sample_at(double t) {
  Sample s;
  s.t_s = t;
  s.altitude_ft = 1000 * t;
  return s;
}

TEST_F(WriteQueue, AProducerWaitsWhileTheWriterIsBlockedAndNothingIsDropped) {
  constexpr std::size_t kBound = 8;
  constexpr int kSamples = 500;
  Store store(db(), kBound);
  const auto run = store.create_run("t", "{}", "h", "v");

  // Another process's write lock: the writer's BEGIN IMMEDIATE waits (busy timeout 5 s).
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open(db().c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);

  std::atomic<int> produced{0};
  std::thread producer([&] {
    for (int i = 0; i < kSamples; ++i) {
      store.add_sample(run, i, sample_at(i * 0.5));
      ++produced;
    }
  });
  std::this_thread::sleep_for(1s);
  // The writer holds at most one batch; the queue is full and the producer waits.
  EXPECT_LE(store.queued(), kBound);
  EXPECT_LE(produced.load(), static_cast<int>(2 * kBound + 1));
  EXPECT_LT(produced.load(), kSamples);

  ASSERT_EQ(sqlite3_exec(other, "COMMIT", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(other);
  producer.join();
  store.flush();
  EXPECT_EQ(store.queued(), 0u);
  EXPECT_FALSE(store.run_write_failed(run).has_value());
  const auto back = store.samples(run, -1e300, 1e300, -1, -1);
  ASSERT_EQ(back.size(), static_cast<std::size_t>(kSamples));
  for (int i = 0; i < kSamples; ++i) {
    EXPECT_EQ(back[static_cast<std::size_t>(i)].seq, i);
    EXPECT_EQ(back[static_cast<std::size_t>(i)].t_s, i * 0.5);
  }
}

// The observer hook (Store::observe, the server's lass_storage_* metrics): one report per
// transaction with its writes, those that failed and its time; a write the writer cannot commit
// (another connection holds the lock past the busy timeout) is reported failed.
TEST_F(WriteQueue, TheObserverSeesEveryBatchAndItsFailedWrites) {
  Store store(db());
  std::mutex m;
  std::vector<BatchReport> reports;
  store.observe([&](const BatchReport& r) {
    std::lock_guard lock(m);
    reports.push_back(r);
  });
  const auto run = store.create_run("t", "{}", "h", "v");
  for (int i = 0; i < 10; ++i) store.add_sample(run, i, sample_at(i));
  store.flush();
  {
    std::lock_guard lock(m);
    std::size_t writes = 0;
    for (const auto& r : reports) {
      writes += r.writes;
      EXPECT_EQ(r.failed, 0u);
      EXPECT_GE(r.seconds, 0.0);
      EXPECT_LT(r.seconds, 5.0);
    }
    EXPECT_EQ(writes, 12u);  // the insert, ten samples, flush()'s own no-op write
  }

  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open(db().c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  store.add_sample(run, 10, sample_at(10));
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  BatchReport failed;
  while (failed.failed == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(50ms);
    std::lock_guard lock(m);
    for (const auto& r : reports)
      if (r.failed > 0) failed = r;
  }
  ASSERT_EQ(sqlite3_exec(other, "COMMIT", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(other);
  EXPECT_EQ(failed.failed, 1u);
  EXPECT_EQ(failed.writes, 1u);
  EXPECT_GE(failed.seconds, 1.0);  // it waited for the lock (busy timeout)
  EXPECT_TRUE(store.run_write_failed(run).has_value());
}

}  // namespace
}  // namespace lass::storage
