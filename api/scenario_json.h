#pragma once
// Launch scenarios as JSON (docs/scenario.md): parse with defaults and validation that names
// every bad field, and print with every default written out. The scenario hash is the FNV-1a-64
// of the canonical (fully defaulted, key-sorted) document, recorded with every run.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api/dispersions.h"
#include "api/json_reader.h"
#include "core/scenario.h"
#include "core/vehicle.h"

namespace lass::api {

// A launch's success as a Monte Carlo row judges it: insertion within these of the target.
struct InsertionTolerance {
  double velocity_fps = 10, altitude_ft = 2000, flight_path_deg = 0.1, inclination_deg = 0.1;
};

struct LoadedScenario {
  LaunchScenario scenario;
  Vehicle vehicle;
  nlohmann::json canonical;  // the scenario with every default written out, values as written
  std::string hash;          // 16 hex digits
  nlohmann::json vehicle_document;  // the vehicle document flown, vehicle_overrides applied
  InsertionTolerance tolerance;
  Dispersions dispersions;  // the study block (its parameters empty: none)
};

// Names of the built-in scenarios (`lass scenario NAME`).
std::vector<std::string> builtin_scenario_names();
// The built-in scenario NAME, complete; throws ValidationError for an unknown name.
nlohmann::json builtin_scenario(const std::string& name);

// Parses a (possibly partial) scenario: absent fields take the defaults of `nominal` (the field
// table, api/document_fields.h), unknown fields are errors. Interface values (degrees, nmi) are
// kept as written in the canonical document and converted once into the core's units. Throws
// ValidationError naming `source`.
LoadedScenario scenario_from_json(const nlohmann::json& doc, const std::string& source);
// The same with the vehicle document given instead of read from vehicle_file, and (check_flight
// false) without the rules that fly the launch (the abort time within its powered flight): a
// Monte Carlo case, whose abort after the end of its powered flight is a row, not an error.
LoadedScenario scenario_from_documents(const nlohmann::json& doc,
                                       const nlohmann::json& vehicle_document,
                                       const std::string& source, bool check_flight);
// Reads a file, or standard input for "-".
LoadedScenario load_scenario(const std::string& path);

// The orbiter's ignition time of the scenario's launch flown without its abort (from the
// powered-flight cache): an orbiter engine can fail only after it.
double orbiter_ignition_s(const LoadedScenario& scenario);

std::string fnv1a_hex(const std::string& text);

// The `wind` block (the launch scenario's rows `wind/...`, which the free-flight scenario shares):
// break points and their rules, errors appended through `r`.
WindProfile read_wind(JsonReader& r, std::vector<FieldError>& errors);
nlohmann::json wind_to_json(const WindProfile& w);

}  // namespace lass::api
