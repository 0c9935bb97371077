// lass backup's copy (storage/backup.h) of real SQLite archives in temporary folders: the copy
// holds every row of the source, also while a writer commits throughout a copy of many small
// steps; it refuses to copy onto the source or over a file without `force`, and leaves no
// temporary or WAL file behind.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "storage/backup.h"
#include "storage/store.h"

namespace lass::storage {
namespace {

namespace fs = std::filesystem;

class Backup : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lass-backup-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // A completed run with `n` samples and two events.
  static std::int64_t completed_run(Store& store, const std::string& label, int n) {
    const auto id = store.create_run(label, R"({"label":")" + label + "\"}", "h", "v");
    store.mark_running(id);
    for (int i = 0; i < n; ++i) {
      Sample s;
      s.t_s = 0.1 * i;
      store.add_sample(id, i, s);
    }
    store.add_event(id, 0, 0.0, R"({"kind":"liftoff"})");
    store.add_event(id, 1, 0.1 * n, R"({"kind":"end"})");
    store.finish_run(id, "completed", R"({"ok":true})", "");
    return id;
  }

  fs::path dir_;
};

// Every row of every table, as text (blobs byte for byte), sorted.
std::vector<std::string> dump(const std::string& file) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  std::vector<std::string> tables, rows;
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "SELECT name FROM sqlite_master WHERE type='table' ORDER BY name", -1, &st,
                     nullptr);
  while (sqlite3_step(st) == SQLITE_ROW)
    tables.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)));
  sqlite3_finalize(st);
  for (const auto& t : tables) {
    sqlite3_prepare_v2(db, ("SELECT * FROM \"" + t + "\"").c_str(), -1, &st, nullptr);
    while (sqlite3_step(st) == SQLITE_ROW) {
      std::string row = t;
      for (int c = 0; c < sqlite3_column_count(st); ++c) {
        const auto* p = static_cast<const char*>(sqlite3_column_blob(st, c));
        row.push_back('|');
        row.append(std::to_string(sqlite3_column_type(st, c)));
        row.push_back(':');
        if (p) row.append(p, static_cast<std::size_t>(sqlite3_column_bytes(st, c)));
      }
      rows.push_back(row);
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  std::sort(rows.begin(), rows.end());
  return rows;
}

TEST_F(Backup, CopyHoldsEveryRowOfTheLiveSourceAndNoSidecarFiles) {
  Store store(path("src.db"));  // open: the source is live, its WAL beside it
  completed_run(store, "a", 700);
  completed_run(store, "b", 5);
  store.create_sweep("s", "{}", "v");
  store.flush();
  const auto s = backup_archive(path("src.db"), path("copy.db"));
  EXPECT_EQ(s.integrity, "ok");
  EXPECT_EQ(s.runs, 2);
  EXPECT_GT(s.pages, 2);
  EXPECT_EQ(s.pages * s.page_size_bytes, s.size_bytes);
  EXPECT_EQ(s.size_bytes, static_cast<std::int64_t>(fs::file_size(path("copy.db"))));
  // No temporary file and no WAL beside the copy (before anything else opens it).
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const auto name = entry.path().filename().string();
    EXPECT_TRUE(name.rfind("src.db", 0) == 0 || name == "copy.db") << name;
  }
  const auto rows = dump(path("copy.db"));
  EXPECT_EQ(rows, dump(path("src.db")));
  EXPECT_GT(rows.size(), 10u);
  // The copy is an archive a Store (the server's) opens and reads.
  Store copy(path("copy.db"));
  ASSERT_TRUE(copy.run(1));
  EXPECT_EQ(copy.run(1)->status, "completed");
  EXPECT_EQ(copy.samples(1, -1e300, 1e300, -1, -1).size(), 700u);
  EXPECT_EQ(copy.events(2).size(), 2u);
}

TEST_F(Backup, ASteadyWriterNeitherStallsTheCopyNorBreaksIt) {
  Store store(path("src.db"));
  for (int i = 0; i < 4; ++i) completed_run(store, "before", 1500);
  store.flush();
  std::atomic<bool> stop{false};
  std::atomic<int> written{0};
  // The writer gives up after 20 s: a copy that restarts at every commit would never end
  // before it (and then fails the time bound below instead of hanging).
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::thread writer([&] {
    while (!stop && std::chrono::steady_clock::now() < give_up) {
      completed_run(store, "during", 50);
      store.flush();
      ++written;
    }
  });
  BackupOptions small;
  small.pages_per_step = 1;  // many steps, a commit of the writer between most of them
  small.pause = std::chrono::milliseconds(1);
  const auto s = backup_archive(path("src.db"), path("copy.db"), small);
  stop = true;
  writer.join();
  EXPECT_GT(written.load(), 0);
  EXPECT_GT(s.steps, 20);
  EXPECT_LT(s.elapsed_s, 10.0);
  EXPECT_EQ(s.integrity, "ok");
  EXPECT_GE(s.runs, 4);
  Store copy(path("copy.db"));
  for (std::int64_t id = 1; id <= 4; ++id) {
    ASSERT_TRUE(copy.run(id)) << id;
    EXPECT_EQ(copy.run(id)->status, "completed");
    EXPECT_EQ(copy.samples(id, -1e300, 1e300, -1, -1).size(), 1500u);
  }
}

TEST_F(Backup, RefusesTheSourceItselfAMissingSourceAndAnExistingCopyWithoutForce) {
  {
    Store store(path("src.db"));
    completed_run(store, "a", 3);
  }
  EXPECT_THROW(backup_archive(path("src.db"), path("src.db")), BackupRefused);
  EXPECT_THROW(backup_archive(path("src.db"), (dir_ / "." / "src.db").string()), BackupRefused);
  EXPECT_THROW(backup_archive(path("none.db"), path("copy.db")), BackupRefused);
  EXPECT_THROW(backup_archive(path("src.db"), path("no-such-folder/copy.db")), BackupRefused);
  EXPECT_FALSE(fs::exists(path("copy.db")));

  std::ofstream(path("copy.db")) << "keep me";
  try {
    backup_archive(path("src.db"), path("copy.db"));
    ADD_FAILURE() << "an existing file was overwritten";
  } catch (const BackupRefused& e) {
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  EXPECT_EQ(fs::file_size(path("copy.db")), 7u);

  // A WAL beside the target: a server may have it open, so not even --force replaces it.
  std::ofstream(path("copy.db-wal")) << "";
  BackupOptions force;
  force.force = true;
  EXPECT_THROW(backup_archive(path("src.db"), path("copy.db"), force), BackupRefused);
  fs::remove(path("copy.db-wal"));
  const auto s = backup_archive(path("src.db"), path("copy.db"), force);
  EXPECT_EQ(s.runs, 1);
  EXPECT_EQ(dump(path("copy.db")), dump(path("src.db")));
}

TEST_F(Backup, IntegrityCheckFindsADamagedFile) {
  {
    Store store(path("src.db"));
    completed_run(store, "a", 2000);
  }
  ASSERT_EQ(integrity_check_file(path("src.db")), "ok");
  // Garbage over the pages after the schema's: b-tree pages no longer parse.
  std::fstream f(path("src.db"), std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(3 * 4096);
  const std::string junk(8 * 4096, '\x5a');
  f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  f.close();
  EXPECT_NE(integrity_check_file(path("src.db")), "ok");
}

// A file that is no archive is refused by name, and nothing is left at the destination: an
// SQLite database without the runs table, and a text file SQLite cannot read at all (whose
// integrity check reports SQLite's finding rather than "ok").
TEST_F(Backup, RefusesAFileThatIsNoArchive) {
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path("other.db").c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE t(x)", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  std::ofstream(path("notes.txt")) << std::string(8192, 'x');
  for (const char* name : {"other.db", "notes.txt"}) {
    try {
      backup_archive(path(name), path("copy.db"), {});
      ADD_FAILURE() << name << " was copied";
    } catch (const StorageError& e) {
      EXPECT_NE(std::string(e.what()).find(path(name) + " is not a LASS archive: "),
                std::string::npos)
          << e.what();
    }
    EXPECT_FALSE(fs::exists(path("copy.db"))) << name;
  }
  const std::string finding = integrity_check_file(path("notes.txt"));
  EXPECT_NE(finding, "ok");
  EXPECT_NE(finding.find("not a database"), std::string::npos) << finding;
}

}  // namespace
}  // namespace lass::storage
