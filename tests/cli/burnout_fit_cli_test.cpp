// lass burnout-fit: the Figure 22 fit re-derived from the scenario's own vehicle; pasting its
// block into the scenario reproduces the built-in downrange fit; bad options name the option.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/cli/run_command.h"

namespace lass::testing_cli {
namespace {

using nlohmann::json;

TEST(BurnoutFitCli, RederivesTheBuiltinDownrangeFit) {
  const CommandResult sc = run_lass("scenario abort-downrange");
  ASSERT_EQ(sc.status, 0) << sc.err;
  const CommandResult r = run_lass(
      "burnout-fit - --weight-lb 900000 --from-fps 9000 --to-fps 21000 --samples 25", sc.out);
  ASSERT_EQ(r.status, 0) << r.err;
  const json d = json::parse(r.out);
  EXPECT_TRUE(d["ok"].get<bool>());
  EXPECT_EQ(d["samples_used"].get<int>(), 25);
  EXPECT_EQ(d["coasts"].size(), 25u);
  EXPECT_EQ(d["intermediate_altitude_ft"].get<double>(), 240000.0);
  EXPECT_EQ(d["terminal_energy"]["velocity_fps"].get<double>(), 3500.0);
  // The scenario carries the printed block rounded to 5 digits.
  const json scenario = json::parse(sc.out);
  const json& fit = scenario["abort"]["burnout_fit"];
  for (const char* k : {"a0", "a1", "a2"})
    EXPECT_NEAR(d["burnout_fit"][k].get<double>(), fit[k].get<double>(), 1e-5) << k;
  // Each coast's range grows with burnout speed and the fit represents it.
  double prev = 0;
  for (const json& c : d["coasts"]) {
    EXPECT_TRUE(c["reached"].get<bool>());
    EXPECT_GT(c["range_nmi"].get<double>(), prev);
    prev = c["range_nmi"].get<double>();
    EXPECT_NEAR(c["fit_velocity_over_unit"].get<double>(), c["velocity_over_unit"].get<double>(),
                0.03);
  }
}

TEST(BurnoutFitCli, BadOptionsNameTheOption) {
  for (const auto& [args, option] : std::vector<std::pair<std::string, std::string>>{
           {"--from-fps 20000 --to-fps 10000", "--to-fps"},
           {"--to-fps 40000", "--to-fps"},
           {"--samples 2", "--samples"},
           {"--alpha-law sideways", "--alpha-law"},
           {"--weight-lb=-5", "--weight-lb"}}) {
    const CommandResult r = run_lass("burnout-fit " + args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_THAT(r.err, ::testing::HasSubstr(option)) << args;
    EXPECT_TRUE(r.out.empty()) << args;
  }
}

}  // namespace
}  // namespace lass::testing_cli
