// Request bodies (api/request_json.h): one set of limits and the scenario given by name.
#include "api/request_json.h"

#include <gtest/gtest.h>

#include "api/scenario_json.h"

namespace lass::api {
namespace {

using nlohmann::json;

std::vector<FieldError> read(const json& doc, json* scenario = nullptr,
                             std::string* label = nullptr) {
  std::vector<FieldError> errors;
  JsonReader body(doc, "", errors);
  const std::string l = read_label(body);
  const json s = read_scenario(body);
  body.finish();
  if (scenario) *scenario = s;
  if (label) *label = l;
  return errors;
}

TEST(RequestJson, LabelLimitCountsCharactersNotBytes) {
  const auto limit = kRequestLimits.label_chars;
  std::string label;
  EXPECT_TRUE(read({{"label", std::string(limit, 'x')}}, nullptr, &label).empty());
  EXPECT_EQ(label.size(), limit);
  std::string accents;
  for (std::size_t i = 0; i < limit; ++i) accents += "\u00e9";  // 2 bytes each
  EXPECT_TRUE(read({{"label", accents}}).empty());
  const auto errors = read({{"label", std::string(limit + 1, 'x')}});
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].path, "/label");
  EXPECT_NE(errors[0].message.find("at most 200 characters"), std::string::npos);
  EXPECT_EQ(read({{"label", 5}})[0].path, "/label");
}

TEST(RequestJson, ScenarioByNameReadsAsTheBuiltInDocument) {
  json s;
  EXPECT_TRUE(read({{"scenario", "abort-downrange"}}, &s).empty());
  EXPECT_EQ(s, builtin_scenario("abort-downrange"));
  EXPECT_TRUE(read(json::object(), &s).empty());
  EXPECT_EQ(s, json::object());  // absent: the nominal's defaults
  const auto errors = read({{"scenario", "nominl"}}, &s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].path, "/scenario");
  EXPECT_NE(errors[0].message.find("\"nominl\""), std::string::npos);
  EXPECT_NE(errors[0].message.find("nominal, nominal-windy, nominal-dispersed, abort-launch-site"),
            std::string::npos);
}

TEST(RequestJson, BodyLimitsSizeDepthAndObject) {
  EXPECT_EQ(parse_request_body(R"({"label": "x"})")["label"], "x");
  auto rule = [](const std::string& body) {
    try {
      parse_request_body(body);
    } catch (const ValidationError& e) {
      return e.errors().at(0).message;
    }
    return std::string("accepted");
  };
  EXPECT_EQ(rule("{not json"), "malformed JSON");
  EXPECT_NE(rule("[1]").find("must be a JSON object"), std::string::npos);
  const int d = kRequestLimits.depth;
  EXPECT_EQ(rule("{\"a\":" + std::string(d - 1, '[') + std::string(d - 1, ']') + "}"), "accepted");
  EXPECT_NE(rule("{\"a\":" + std::string(d, '[') + std::string(d, ']') + "}").find("nested"),
            std::string::npos);
  // Brackets inside strings do not count.
  EXPECT_EQ(rule("{\"a\":\"" + std::string(1000, '[') + "\"}"), "accepted");
  EXPECT_NE(rule(std::string(kRequestLimits.body_bytes + 1, ' ')).find("bytes"), std::string::npos);
}

}  // namespace
}  // namespace lass::api
