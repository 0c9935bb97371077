// A JSON number past the range of double (1e400) makes nlohmann::json throw out_of_range, not
// parse_error; the file readers caught only parse_error, so `lass run` ended with the library's
// message and status 1 (the fuzz target's harness aborted on it, docs/fuzzing.md). It is malformed
// input: status 2 and the file named, like any other malformed JSON.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "tests/cli/run_command.h"

namespace {

using lass::testing_cli::run_lass;
using ::testing::HasSubstr;

TEST(NumberOverflowCli, LaunchScenarioOnStdinIsMalformedJson) {
  const auto r = run_lass("run -", R"({"launch": {"beta_deg": -1e400}})");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_THAT(r.err, HasSubstr("<stdin>"));
  EXPECT_THAT(r.err, HasSubstr("malformed JSON"));
  EXPECT_THAT(r.err, HasSubstr("number overflow"));
}

TEST(NumberOverflowCli, FreeFlightScenarioFileIsMalformedJson) {
  const std::string path = ::testing::TempDir() + "/lass_overflow_free_flight.json";
  std::ofstream(path) << R"({"kind": "free_flight", "name": "x", "extra": 1e999})";
  const auto r = run_lass("run " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(path));
  EXPECT_THAT(r.err, HasSubstr("malformed JSON"));
}

TEST(NumberOverflowCli, VehicleFileIsMalformedJson) {
  const std::string path = ::testing::TempDir() + "/lass_overflow_vehicle.json";
  std::ofstream(path) << R"({"name": "x", "gross_weight_lb": 1e400})";
  const auto r = run_lass("vehicle " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(path));
  EXPECT_THAT(r.err, HasSubstr("malformed JSON"));
}

}  // namespace
