// short_value (api/json_reader.h) quotes a bad value in a field error; the server copies the
// message into a problem+json body, and json::dump throws on invalid UTF-8. A long non-ASCII
// string cut at a fixed byte count produced half a character (found with the fuzz targets'
// harness, docs/fuzzing.md).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "api/errors.h"
#include "api/json_reader.h"
#include "api/scenario_json.h"

namespace {

using lass::api::short_value;
using nlohmann::json;

// 'a' and then 40 copies of U+00E9 (two bytes each): byte 57 of the rendering `"aéé...` falls
// inside a character.
std::string long_utf8() {
  std::string s = "a";
  for (int i = 0; i < 40; ++i) s += "\xC3\xA9";
  return s;
}

bool valid_utf8(const std::string& s) {
  try {
    (void)json(s).dump();
    return true;
  } catch (const json::type_error&) {
    return false;
  }
}

TEST(ShortValue, CutsLongStringsOnACharacterBoundary) {
  const std::string v = short_value(json(long_utf8()));
  EXPECT_TRUE(valid_utf8(v)) << v;
  EXPECT_LE(v.size(), 60u);
  // The cut drops the split character: `"a` + 27 whole characters (54 bytes) + "...".
  EXPECT_EQ(v, "\"a" + long_utf8().substr(1, 54) + "...");
}

TEST(ShortValue, KeepsShortValuesWhole) {
  EXPECT_EQ(short_value(json("\xC3\xA9t\xC3\xA9")), "\"\xC3\xA9t\xC3\xA9\"");
  EXPECT_EQ(short_value(json(-5)), "-5");
}

TEST(ShortValue, ScenarioErrorsQuotingLongStringsAreValidUtf8) {
  try {
    lass::api::scenario_from_json(json{{"minor_step_s", long_utf8()}}, "test");
    FAIL() << "a string minor_step_s was accepted";
  } catch (const lass::api::ValidationError& e) {
    ASSERT_FALSE(e.errors().empty());
    EXPECT_EQ(e.errors()[0].path, "/minor_step_s");
    EXPECT_EQ(e.errors()[0].message.rfind("\"a\xC3\xA9", 0), 0u) << e.errors()[0].message;
    for (const auto& fe : e.errors()) EXPECT_TRUE(valid_utf8(fe.message)) << fe.message;
  }
}

}  // namespace
