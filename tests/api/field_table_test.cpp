// The field tables (api/document_fields.h) against what they describe: the readers enforce every
// range and enum a table states, the writers write exactly the tables' rows, the launch
// defaults are the nominal's values as written, and api/openapi.json and docs/scenario.md hold
// the schemas and tables generated from them (scripts/update_schemas rewrites both).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "api/document_fields.h"
#include "api/errors.h"
#include "api/free_flight_json.h"
#include "api/result_json.h"
#include "api/scenario_json.h"
#include "api/sweep.h"
#include "core/sequencer.h"

namespace lass::api {
namespace {

using nlohmann::json;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every leaf path of a document ("launch/pad_lat_deg"); arrays of objects through their items.
void leaf_paths(const json& node, const std::string& path, std::set<std::string>& out) {
  if (node.is_object() && !node.empty()) {
    for (const auto& [k, v] : node.items()) leaf_paths(v, path.empty() ? k : path + "/" + k, out);
  } else if (node.is_array() && !node.empty() && node[0].is_object()) {
    for (const auto& item : node) leaf_paths(item, path, out);
  } else {
    out.insert(path);
  }
}

std::set<std::string> table_leaves(const std::vector<FieldSpec>& fields) {
  std::set<std::string> out;
  for (const auto& f : fields)
    if (f.type != FieldType::kObject && f.type != FieldType::kObjects) out.insert(f.path);
  return out;
}

// The table rows of the document's leaves that are not null objects (an absent insertion or
// abort summary prints null, and its members then do not appear).
void expect_rows_match(const std::vector<FieldSpec>& fields, const json& doc,
                       const std::set<std::string>& may_be_absent = {}) {
  std::set<std::string> leaves;
  leaf_paths(doc, "", leaves);
  const std::set<std::string> rows = table_leaves(fields);
  std::set<std::string> object_rows;
  for (const auto& f : fields)
    if (f.type == FieldType::kObject || f.type == FieldType::kObjects) object_rows.insert(f.path);
  for (const auto& leaf : leaves)
    EXPECT_TRUE(rows.count(leaf) || object_rows.count(leaf)) << leaf << ": not in the table";
  for (const auto& r : rows) {
    bool absent_ok = false;
    for (const auto& p : may_be_absent) absent_ok |= r.rfind(p, 0) == 0;
    if (!absent_ok) {
      EXPECT_TRUE(leaves.count(r)) << r << ": not written";
    }
  }
}

// The errors of reading `doc`, as "path" and as "path: message".
struct Errors {
  std::vector<std::string> paths, messages;
};
Errors read_errors(const std::function<void()>& read) {
  Errors out;
  try {
    read();
  } catch (const ValidationError& e) {
    for (const auto& fe : e.errors()) {
      out.paths.push_back(fe.path);
      out.messages.push_back(fe.path + ": " + fe.message);
    }
  }
  return out;
}
std::vector<std::string> error_paths(const std::function<void()>& read) {
  return read_errors(read).paths;
}

json with_value(json doc, const std::string& path, const json& v) {
  doc[json::json_pointer("/" + path)] = v;
  return doc;
}

// Every range and enum of a table, probed through the reader: a value just outside is an error
// at that field's path, the closed bound itself is not, and so is a wrong type.
void probe_rules(const std::vector<FieldSpec>& fields, const json& base,
                 const std::function<void(const json&)>& read) {
  using ::testing::Contains;
  using ::testing::Not;
  std::vector<std::string> arrays;  // rows of arrays of objects: their members are item rows
  for (const auto& f : fields)
    if (f.type == FieldType::kObjects) arrays.push_back(f.path + "/");
  for (const auto& f : fields) {
    if (std::any_of(arrays.begin(), arrays.end(),
                    [&](const std::string& a) { return f.path.rfind(a, 0) == 0; }))
      continue;  // probed with their items (abort/sites: LaunchScenarioFields.SitesAreChecked)
    const std::string p = "/" + f.path;
    auto errors = [&](const json& v) {
      return error_paths([&] { read(with_value(base, f.path, v)); });
    };
    // At a closed bound the range rule holds (a rule between fields may still name the field:
    // an inclination of 180 deg is not reachable from 28.5 deg).
    auto range_error = [&](double v) {
      const auto m = read_errors([&] { read(with_value(base, f.path, v)); }).messages;
      return std::any_of(m.begin(), m.end(), [&](const std::string& x) {
        return x.rfind(p + ": ", 0) == 0 && x.find(range_message(f)) != std::string::npos;
      });
    };
    if (f.type == FieldType::kNumber) {
      EXPECT_THAT(errors("a string"), Contains(p)) << f.path;
      if (std::isfinite(f.lo)) {
        EXPECT_THAT(errors(f.lo_open ? f.lo : f.lo - 1e-3 * std::max(1.0, std::abs(f.lo))),
                    Contains(p))
            << f.path << " below " << f.lo;
        if (!f.lo_open) {
          EXPECT_FALSE(range_error(f.lo)) << f.path << " at " << f.lo;
        }
      }
      if (std::isfinite(f.hi)) {
        EXPECT_THAT(errors(f.hi_open ? f.hi : f.hi + 1e-3 * std::max(1.0, std::abs(f.hi))),
                    Contains(p))
            << f.path << " above " << f.hi;
        if (!f.hi_open) {
          EXPECT_FALSE(range_error(f.hi)) << f.path << " at " << f.hi;
        }
      }
      if (!f.nullable) {
        EXPECT_THAT(errors(nullptr), Contains(p)) << f.path << " null";
      }
    } else if (f.type == FieldType::kEnum) {
      EXPECT_THAT(errors("not-a-value"), Contains(p)) << f.path;
      for (const auto& v : f.values) EXPECT_THAT(errors(v), Not(Contains(p))) << f.path << v;
    } else if (f.type == FieldType::kBoolean) {
      EXPECT_THAT(errors(1), Contains(p)) << f.path;
    } else if (f.type == FieldType::kString) {
      EXPECT_THAT(errors(1), Contains(p)) << f.path;
    } else if (f.type == FieldType::kObject) {
      EXPECT_THAT(errors(json::array()), Contains(p)) << f.path;
      EXPECT_THAT(errors(json{{"no_such_field", 1}}), Contains(p + "/no_such_field")) << f.path;
    } else if (f.type == FieldType::kNumbers && f.min_items) {
      const json* cur = at_path(base, f.path);
      ASSERT_TRUE(cur) << f.path;
      json few = json::array();
      for (std::size_t i = 0; i + 1 < f.min_items; ++i) few.push_back((*cur)[i]);
      EXPECT_FALSE(errors(few).empty()) << f.path << " with too few values";
      if (f.max_items) {
        json many = *cur;
        many.push_back(0.0);
        EXPECT_THAT(errors(many), Contains(p)) << f.path << " with too many values";
      }
    }
  }
}

TEST(LaunchScenarioFields, TheReaderEnforcesEveryRuleOfTheTable) {
  probe_rules(launch_scenario_fields(), builtin_scenario("nominal"),
              [](const json& d) { scenario_from_json(d, "t"); });
}

TEST(LaunchScenarioFields, TheCanonicalDocumentWritesExactlyTheTablesRows) {
  // abort/sites is empty (the built-in list) in each, and so are vehicle_overrides and (but in
  // nominal-dispersed) the dispersed parameters: their item rows are not written; a parameter
  // writes the members of its distribution only.
  const std::set<std::string> items = {"abort/sites/", "vehicle_overrides/",
                                       "dispersions/parameters/"};
  for (const auto& name : builtin_scenario_names())
    if (name.rfind("nesc-", 0) != 0)
      expect_rows_match(launch_scenario_fields(), builtin_scenario(name), items);
  expect_rows_match(launch_scenario_fields(), scenario_from_json(json::object(), "t").canonical,
                    items);
}

TEST(LaunchScenarioFields, SitesAreChecked) {
  json doc = builtin_scenario("abort-auto");
  doc["abort"]["sites"] = {{{"name", "A"}, {"lat_deg", 30.0}, {"lon_deg", -80.0}},
                           {{"name", "B"}, {"lat_deg", 95.0}, {"lon_deg", -80.0}},
                           {{"name", "C"}, {"lat_deg", 10.0}, {"lon_deg", "east"}}};
  const Errors e = read_errors([&] { scenario_from_json(doc, "t"); });
  EXPECT_THAT(e.paths, ::testing::Contains("/abort/sites/1/lat_deg"));
  EXPECT_THAT(e.paths, ::testing::Contains("/abort/sites/2/lon_deg"));
  EXPECT_THAT(e.paths, ::testing::Not(::testing::Contains("/abort/sites/0/lat_deg")));
  // Given sites replace the built-in list; none given: the built-in list (29 runways).
  doc["abort"]["sites"] = {{{"name", "A"}, {"lat_deg", 30.0}, {"lon_deg", -80.0}}};
  const LaunchScenario s = scenario_from_json(doc, "t").scenario;
  ASSERT_EQ(s.abort.sites.size(), 1u);
  EXPECT_EQ(s.abort.sites[0].lat_deg, 30.0);
  EXPECT_EQ(scenario_from_json(builtin_scenario("abort-auto"), "t").scenario.abort.sites.size(),
            29u);
}

TEST(LaunchScenarioFields, DefaultsAreTheNominalValuesAsWritten) {
  const json n = builtin_scenario("nominal");
  EXPECT_EQ(n["launch"]["pad_lat_deg"].dump(), "28.5");
  EXPECT_EQ(n["orbit"]["apogee_alt_nmi"].dump(), "100.0");
  EXPECT_EQ(n["sequence"]["loss_of_control_error_deg"].dump(), "30.0");
  EXPECT_EQ(builtin_scenario("abort-downrange")["abort"]["landing_site"]["lon_deg"].dump(),
            "-53.98");
  for (const auto& f : launch_scenario_fields())
    if (f.default_value && f.type != FieldType::kObject) {
      EXPECT_EQ(*at_path(n, f.path), *f.default_value) << f.path;
    }
  // An empty document is the nominal, and reads back unchanged.
  EXPECT_EQ(scenario_from_json(json::object(), "t").canonical, n);
  EXPECT_EQ(scenario_from_json(n, "t").canonical, n);
}

TEST(LaunchScenarioFields, IntegersAndTheirDoublesHashAlike) {
  const auto a = scenario_from_json({{"launch", {{"pad_height_ft", 10}}}}, "t");
  const auto b = scenario_from_json({{"launch", {{"pad_height_ft", 10.0}}}}, "t");
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.canonical["launch"]["pad_height_ft"].dump(), "10.0");
}

TEST(LaunchScenarioFields, TheConversionIntoCoreUnitsHappensOnce) {
  const LaunchScenario s = scenario_from_json(json::object(), "t").scenario;
  EXPECT_EQ(s.pad_geodetic_latitude_rad, 28.5 * kDegToRad);
  EXPECT_EQ(s.apogee_altitude_ft, 100.0 * kFtPerNmi);
  EXPECT_EQ(s.loss_of_control_error_rad, 30.0 * kDegToRad);
  ASSERT_TRUE(s.launch_azimuth_rad);
  EXPECT_EQ(*s.launch_azimuth_rad, 37.8 * kDegToRad);
}

// Table V is given in radians; the interface prints degrees, and the core flies the seed's
// radians to the last bit.
TEST(LaunchScenarioFields, ThePitchProfileInDegreesGivesTableVRadiansBack) {
  const json n = builtin_scenario("nominal");
  const json& deg = n["guidance"]["pitch_profile"]["pitch_deg"];
  ASSERT_EQ(deg.size(), table_v_pitch_rad().size() + 1);
  const Table1D& p = scenario_from_json(json::parse(n.dump()), "t").scenario.pitch_profile;
  ASSERT_EQ(p.y().size(), deg.size());
  EXPECT_EQ(p.y()[0], 0.0);
  for (std::size_t i = 0; i < table_v_pitch_rad().size(); ++i) {
    EXPECT_EQ(p.y()[i + 1], table_v_pitch_rad()[i]) << i;  // bit-exact
    EXPECT_NEAR(deg[i + 1].get<double>(), table_v_pitch_rad()[i] * 180.0 / kPi, 1e-12);
    EXPECT_EQ(p.x()[i + 1], table_v_time_s()[i]);
  }
  EXPECT_EQ(deg[12].dump(), "-91.57183369119356");
}

TEST(LaunchScenarioFields, ANullAzimuthIsTheDueAzimuthForTheInclination) {
  json doc = builtin_scenario("nominal");
  doc["launch"]["azimuth_deg"] = nullptr;
  const LoadedScenario sc = scenario_from_json(doc, "t");
  EXPECT_FALSE(sc.scenario.launch_azimuth_rad.has_value());
  EXPECT_TRUE(sc.canonical["launch"]["azimuth_deg"].is_null());
  EXPECT_NE(sc.hash, scenario_from_json(builtin_scenario("nominal"), "t").hash);
  LaunchScenario short_flight = sc.scenario;
  short_flight.max_time_s = 5;
  const SimulationResult r = simulate(sc.vehicle, short_flight);
  const EarthModel& e = sc.scenario.earth;
  const double lat_c = std::atan((1 - e.flattening) * (1 - e.flattening) *
                                 std::tan(sc.scenario.pad_geodetic_latitude_rad));
  const auto due = due_azimuth_for_inclination(lat_c, sc.scenario.inclination_rad);
  ASSERT_TRUE(due);
  EXPECT_EQ(r.launch_azimuth_rad, *due);
  EXPECT_NEAR(r.launch_azimuth_rad * kRadToDeg, 40.7, 0.1);  // not the nominal's 37.8
}

TEST(FreeFlightScenarioFields, TheReaderEnforcesEveryRuleOfTheTable) {
  probe_rules(free_flight_scenario_fields(), nesc_scenario("nesc-06"),
              [](const json& d) { free_flight_from_json(d, "t"); });
}

TEST(FreeFlightScenarioFields, TheCanonicalDocumentWritesExactlyTheTablesRows) {
  for (const auto& name : nesc_scenario_names())
    expect_rows_match(free_flight_scenario_fields(), nesc_scenario(name));
}

TEST(ResultFields, ALaunchResultWritesExactlyTheTablesRows) {
  for (const char* name : {"nominal", "abort-launch-site", "abort-downrange"}) {
    const LoadedScenario sc = scenario_from_json(builtin_scenario(name), name);
    const json doc = result_to_json(simulate(sc.vehicle, sc.scenario), sc);
    // The nominal has no abort summary, the aborts no insertion; an abort may not reach its
    // terminal state.
    expect_rows_match(launch_result_fields(), doc, {"abort/", "insertion/", "structural_breach/"});
    if (doc["abort"].is_object())
      expect_rows_match(launch_result_fields(), doc,
                        {"insertion/", "abort/terminal/", "abort/limit_broken/", "abort/orbit/",
                         "abort/candidates/", "abort/settings/", "structural_breach/"});
  }
  // Mode auto: the candidates and the pick's settings are written in full.
  {
    const LoadedScenario sc = scenario_from_json(builtin_scenario("abort-auto"), "auto");
    const json doc = result_to_json(simulate(sc.vehicle, sc.scenario), sc);
    ASSERT_FALSE(doc["abort"]["candidates"].empty());
    expect_rows_match(launch_result_fields(), doc,
                      {"insertion/", "structural_breach/", "abort/limit_broken/", "abort/orbit/",
                       "abort/candidates/settings/", "abort/candidates/range_to_site_nmi",
                       "abort/candidates/terminal_altitude_ft"});
    if (doc["insertion"].is_object())
      expect_rows_match(launch_result_fields(), doc, {"abort/", "structural_breach/"});
  }
  // A downrange abort at 230 s breaks the heating limit: `limit_broken` is written in full.
  json lost = builtin_scenario("abort-downrange");
  lost["abort"]["time_s"] = 230.0;
  const LoadedScenario sc = scenario_from_json(lost, "lost");
  const json doc = result_to_json(simulate(sc.vehicle, sc.scenario), sc);
  ASSERT_TRUE(doc["abort"]["limit_broken"].is_object());
  expect_rows_match(launch_result_fields(), doc,
                    {"insertion/", "abort/terminal/", "abort/orbit/", "abort/candidates/",
                     "abort/settings/", "structural_breach/"});
}

TEST(ResultFields, AFreeFlightResultWritesExactlyTheTablesRows) {
  const LoadedFreeFlight sc = free_flight_from_json(nesc_scenario("nesc-01"), "t");
  FreeFlightScenario short_flight = sc.scenario;
  short_flight.duration_s = 1;
  expect_rows_match(free_flight_result_fields(),
                    free_flight_result_to_json(simulate_free_flight(short_flight), sc));
}

TEST(ResultFields, ASweepWritesExactlyTheTablesRows) {
  // Mode auto from 20 s (lost: a gap) to 30 s (the first downrange success: a boundary).
  const LoadedScenario sc = scenario_from_json(builtin_scenario("abort-auto"), "t");
  SweepResult partial = run_sweep(sc, 20, 30, 5, 1);
  ASSERT_FALSE(partial.gaps.empty());
  ASSERT_FALSE(partial.boundaries.empty());
  expect_rows_match(sweep_result_fields(), sweep_to_json(partial),
                    {"summary/complete", "summary/cases_total"});
  partial.complete = false;
  expect_rows_match(sweep_result_fields(), sweep_to_json(partial));
}

// api/openapi.json (embedded in the server) and docs/scenario.md hold what the tables generate.
TEST(GeneratedSchemas, TheOpenApiDocumentHoldsThemUnchanged) {
  const json doc = json::parse(read_text(LASS_SOURCE_DIR "/api/openapi.json"));
  const json& schemas = doc["components"]["schemas"];
  const json generated = generated_schemas();
  for (const auto& [name, schema] : generated.items()) {
    ASSERT_TRUE(schemas.contains(name)) << name << ": run scripts/update_schemas";
    EXPECT_EQ(schemas[name], schema) << name << " differs: run scripts/update_schemas";
  }
  const json& scenario = schemas["LaunchScenario"]["properties"]["launch"]["properties"];
  EXPECT_EQ(scenario["pad_lat_deg"]["default"], 28.5);
  EXPECT_EQ(scenario["pad_lat_deg"]["maximum"], 90);
  EXPECT_EQ(scenario["azimuth_deg"]["exclusiveMaximum"], 360);
}

TEST(GeneratedSchemas, TheDocsHoldTheGeneratedTables) {
  const std::string docs = read_text(LASS_SOURCE_DIR "/docs/scenario.md");
  for (const auto& [name, table] : generated_docs_tables()) {
    const std::string begin = "<!-- generated: " + name + " -->\n";
    const auto at = docs.find(begin);
    ASSERT_NE(at, std::string::npos) << name << ": run scripts/update_schemas";
    EXPECT_EQ(docs.substr(at + begin.size(), table.size()), table)
        << name << " differs: run scripts/update_schemas";
  }
}

}  // namespace
}  // namespace lass::api
