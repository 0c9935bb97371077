// Studies beside sweeps in the `sweeps` table (schema migration 4: `kind`): each kind lists
// alone, newest first and paged, and a study or sweep left running or queued by a process that
// stopped reads interrupted on the next open, its message naming its kind; a study imported in
// parts (status importing) keeps its rows through completion and a restart, read in pages.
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

TEST(Studies, AnImportInPartsKeepsItsRowsThroughARestartAndItsCompletion) {
  TempDb db;
  std::int64_t id = 0;
  {
    Store store(db.path());
    id = store.create_sweep("big", R"({"imported":true})", "v", "study", "importing",
                            R"({"rows_total":5})");
    store.add_sweep_rows(id, {{0, R"({"case":0})"}, {1, R"({"case":1})"}, {2, R"({"case":2})"}});
    store.update_sweep(id, "importing", 0.6);
    store.flush();
    const auto rec = store.sweep(id);
    EXPECT_EQ(rec->status, "importing");
    EXPECT_FALSE(rec->started_at.empty());
    EXPECT_EQ(rec->finished_at, "");  // an active state
    EXPECT_EQ(rec->result_json, R"({"rows_total":5})");
  }
  Store again(db.path());  // not marked interrupted: the client resumes where the rows end
  EXPECT_EQ(again.sweep(id)->status, "importing");
  EXPECT_EQ(again.sweep_rows_end(id), 3);
  again.add_sweep_rows(id, {{3, R"({"case":3})"}, {4, R"({"case":4})"}});
  again.update_sweep(id, "completed", 1.0);  // no document: the rows stay
  again.flush();
  EXPECT_EQ(again.sweep(id)->status, "completed");
  EXPECT_FALSE(again.sweep(id)->finished_at.empty());
  EXPECT_EQ(again.sweep(id)->result_json, R"({"rows_total":5})");
  const auto page = again.sweep_rows(id, 1, 2);
  ASSERT_EQ(page.size(), 2u);
  EXPECT_EQ(page[0], (std::pair<std::int64_t, std::string>{1, R"({"case":1})"}));
  EXPECT_EQ(page[1].first, 2);
  EXPECT_EQ(again.sweep_rows(id, 4, 10).size(), 1u);
  EXPECT_EQ(again.sweep_rows(id, 5, 10).size(), 0u);
  EXPECT_EQ(again.sweep_rows_end(id + 1), 0);
}

TEST(Studies, ADocumentsArrayIsReadInPagesWithoutTheRest) {
  TempDb db;
  Store store(db.path());
  const auto id = store.create_sweep("", "{}", "v", "study");
  store.update_sweep(id, "completed", 1.0,
                     R"({"rows":[{"case":0,"x":1.5e-7},{"case":1},{"case":2}],"summary":{}})");
  const auto bare = store.create_sweep("", "{}", "v", "study");
  store.flush();
  EXPECT_EQ(store.document_array_length(id, "$.rows"), 3);
  EXPECT_EQ(store.document_array(id, "$.rows", 0, 1),
            std::vector<std::string>{R"({"case":0,"x":1.5e-7})"});  // the stored text
  EXPECT_EQ(store.document_array(id, "$.rows", 1, 5),
            (std::vector<std::string>{R"({"case":1})", R"({"case":2})"}));
  EXPECT_TRUE(store.document_array(id, "$.rows", 3, 5).empty());
  EXPECT_EQ(store.document_array_length(bare, "$.rows"), 0);  // no document
  EXPECT_TRUE(store.document_array(bare, "$.rows", 0, 5).empty());
  EXPECT_EQ(store.document_array_length(id, "$.missing"), 0);
}

}  // namespace
}  // namespace lass::storage
