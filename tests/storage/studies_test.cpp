// Studies beside sweeps in the `sweeps` table (schema migration 4: `kind`): each kind lists
// alone, newest first and paged, and a study or sweep left running or queued by a process that
// stopped reads interrupted on the next open, its message naming its kind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "storage/store.h"

namespace lass::storage {
namespace {

namespace fs = std::filesystem;

struct TempDb {
  fs::path dir =
      fs::temp_directory_path() / ("lass-studies-test-" + std::to_string(::getpid()) + "-" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDb() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDb() { fs::remove_all(dir); }
  std::string path() const { return (dir / "lass.db").string(); }
};

TEST(Studies, ListByKindNewestFirstAndPaged) {
  TempDb db;
  Store store(db.path());
  const auto sweep = store.create_sweep("s", "{}", "v");
  const auto a = store.create_sweep("a", R"({"x":1})", "v", "study");
  const auto b = store.create_sweep("b", "{}", "v", "study");
  store.update_sweep(b, "completed", 1.0, R"({"rows":[]})");
  store.flush();
  EXPECT_EQ(store.sweep(sweep)->kind, "sweep");
  EXPECT_EQ(store.sweep(a)->kind, "study");
  EXPECT_EQ(store.sweep(b)->result_json, R"({"rows":[]})");
  SweepQuery q;
  q.kind = "study";
  const auto studies = store.sweeps(q);
  ASSERT_EQ(studies.size(), 2u);
  EXPECT_EQ(studies[0].id, b);
  EXPECT_EQ(studies[0].status, "completed");
  EXPECT_EQ(studies[0].result_json, "");  // a listing leaves the documents out
  EXPECT_EQ(studies[1].id, a);
  EXPECT_EQ(studies[1].request_json, R"({"x":1})");
  q.before_id = b;
  q.limit = 5;
  ASSERT_EQ(store.sweeps(q).size(), 1u);
  EXPECT_EQ(store.sweeps(q)[0].id, a);
  q.kind = "sweep";
  q.before_id = 0;
  ASSERT_EQ(store.sweeps(q).size(), 1u);
  EXPECT_EQ(store.sweeps(q)[0].id, sweep);
}

TEST(Studies, LeftRunningOrQueuedReadInterruptedNamingTheirKind) {
  TempDb db;
  std::int64_t running = 0, queued = 0, sweep = 0;
  {
    Store store(db.path());
    running = store.create_sweep("", "{}", "v", "study");
    queued = store.create_sweep("", "{}", "v", "study");
    sweep = store.create_sweep("", "{}", "v");
    store.update_sweep(running, "running", 0.5);
    store.update_sweep(sweep, "running", 0.5);
  }
  Store again(db.path());
  EXPECT_EQ(again.sweep(running)->status, "interrupted");
  EXPECT_EQ(again.sweep(running)->error, "the server stopped during the study");
  EXPECT_EQ(again.sweep(queued)->error, "the server stopped before the study started");
  EXPECT_EQ(again.sweep(sweep)->error, "the server stopped during the sweep");
}

}  // namespace
}  // namespace lass::storage
