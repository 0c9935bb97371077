// `lass montecarlo` from the outside: the same document for --jobs 1 and --jobs 2 and, under
// `mpirun --oversubscribe -np 3 ... --mpi`, byte for byte the single-process document; --case K
// prints a scenario `lass run` flies to its row; a bad path is refused naming it (exit 2).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/run_command.h"

namespace {

using lass::testing_cli::run_lass;
using nlohmann::json;
using ::testing::HasSubstr;

// A 7-case nominal-dispersed, in a file of this test's own (ctest runs the tests of this file in
// parallel processes).
std::string study_file() {
  const std::string path = ::testing::TempDir() + "/lass_mc_study_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                           std::to_string(::getpid()) + ".json";
  json doc = json::parse(run_lass("scenario nominal-dispersed").out);
  doc["dispersions"]["cases"] = 7;
  std::ofstream(path) << doc.dump();
  return path;
}

TEST(MonteCarloCli, SameBytesForOneTwoThreadsAndThreeMpiRanks) {
  const std::string file = study_file();
  const auto one = run_lass("montecarlo " + file + " --jobs 1");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(run_lass("montecarlo " + file + " --jobs 2").out, one.out);
  const json doc = json::parse(one.out);
  EXPECT_EQ(doc["rows"].size(), 7u);
  EXPECT_EQ(doc["summary"]["cases"], 7);

  // Open MPI refuses root without these (CI runs as root); loopback only, no other hosts.
  const std::string out =
      ::testing::TempDir() + "/lass_mc_mpi_" + std::to_string(::getpid()) + ".json";
  const std::string cmd =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader "
      "mpirun --oversubscribe -np 3 " +
      std::string(LASS_EXE) + " montecarlo " + file + " --mpi > " + out + " 2>" + out + ".err";
  if (std::system("command -v mpirun > /dev/null") != 0) GTEST_SKIP() << "no mpirun";
  const int status = std::system(cmd.c_str());
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  // A sanitizer build has no MPI (cli/CMakeLists.txt) and says so; the normal build runs ranks.
  if (status != 0 && slurp(out + ".err").find("built without MPI") != std::string::npos)
    GTEST_SKIP() << "this lass was built without MPI";
  ASSERT_EQ(status, 0) << cmd << "\n" << slurp(out + ".err");
  EXPECT_EQ(slurp(out), one.out);

  // Each rank's text in pieces of 1,000 bytes (the rows of 7 cases print ~20 kB): the same bytes.
  const std::string pieces = "LASS_MPI_MESSAGE_BYTES=1000 " + cmd;
  ASSERT_EQ(std::system(pieces.c_str()), 0) << pieces << "\n" << slurp(out + ".err");
  EXPECT_GT(slurp(out).size(), 3 * 1000u);
  EXPECT_EQ(slurp(out), one.out);

  // A piece size MPI cannot count is refused before MPI starts, naming the setting.
  const std::string bad = "LASS_MPI_MESSAGE_BYTES=3000000000 " + std::string(LASS_EXE) +
                          " montecarlo " + file + " --mpi > " + out + " 2>" + out + ".err";
  const int bad_status = std::system(bad.c_str());
  EXPECT_TRUE(WIFEXITED(bad_status) && WEXITSTATUS(bad_status) == 2) << bad;
  EXPECT_THAT(slurp(out + ".err"),
              HasSubstr("LASS_MPI_MESSAGE_BYTES: '3000000000' is not a byte count"));
}

TEST(MonteCarloCli, CaseKIsAScenarioLassRunFliesToItsRow) {
  const std::string file = study_file();
  const json doc = json::parse(run_lass("montecarlo " + file).out);
  const auto scenario = run_lass("montecarlo " + file + " --case 4");
  ASSERT_EQ(scenario.status, 0) << scenario.err;
  EXPECT_FALSE(json::parse(scenario.out).contains("dispersions"));
  const json run = json::parse(run_lass("run -", scenario.out).out);
  const json& row = doc["rows"][4];
  EXPECT_EQ(row["insertion_t_s"], run["insertion"]["t_s"]);
  EXPECT_EQ(row["max_q_alpha_psf_deg"], run["peaks"]["max_q_alpha_psf_deg"]);
  EXPECT_EQ(row["max_accel_g"], run["peaks"]["max_accel_g"]);
}

TEST(MonteCarloCli, BadInputNamesTheField) {
  json doc = json::parse(run_lass("scenario nominal-dispersed").out);
  doc["dispersions"]["parameters"][3]["path"] = "/vehicle/configurations/mated/engines/thrust";
  const auto r = run_lass("montecarlo -", doc.dump());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("/dispersions/parameters/3/path"));
  EXPECT_THAT(r.err, HasSubstr("/configurations/mated/engines/thrust"));
  const auto c = run_lass("montecarlo " + study_file() + " --case 7");
  EXPECT_EQ(c.status, 2);
  EXPECT_THAT(c.err, HasSubstr("--case"));
  const auto t = run_lass("montecarlo " + study_file() + " --abort-times 10:5:1");
  EXPECT_EQ(t.status, 2);
  EXPECT_THAT(t.err, HasSubstr("--abort-times"));
}

}  // namespace
