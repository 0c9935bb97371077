#pragma once
// Launch scenarios as JSON (docs/scenario.md): parse with defaults and validation that names
// every bad field, and print with every default written out. The scenario hash is the FNV-1a-64
// of the canonical (fully defaulted, key-sorted) document, recorded with every run.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "core/vehicle.h"

namespace lass::api {

struct LoadedScenario {
  LaunchScenario scenario;
  Vehicle vehicle;
  nlohmann::json canonical;  // the scenario with every default written out, values as written
  std::string hash;          // 16 hex digits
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
// Reads a file, or standard input for "-".
LoadedScenario load_scenario(const std::string& path);

// The orbiter's ignition time of the scenario's launch flown without its abort (from the
// powered-flight cache): an orbiter engine can fail only after it.
double orbiter_ignition_s(const LoadedScenario& scenario);

std::string fnv1a_hex(const std::string& text);

}  // namespace lass::api
