#pragma once
// The vehicle data file (schema "lass-vehicle/1", docs/vehicle-data.md): JSON <-> lass::Vehicle,
// with validation that names the file, the field path and the rule.

#include <nlohmann/json.hpp>
#include <string>

#include "core/vehicle.h"

namespace lass::api {

// Path of the built-in data set (data/vehicles/lass-161c.json), in api::data_dir()
// (api/install_paths.h: LASS_DATA_DIR, the installed share/lass/data, or the source tree's).
std::string builtin_vehicle_path();

// Parses and validates a vehicle document; throws ValidationError naming `source`.
Vehicle vehicle_from_json(const nlohmann::json& doc, const std::string& source);

// The document of a file (a missing file or malformed JSON is a ValidationError), and of the
// built-in data set (read once per process).
nlohmann::json load_vehicle_document(const std::string& path);
const nlohmann::json& builtin_vehicle_document();

// Reads a file (a missing file or malformed JSON is a ValidationError too).
Vehicle load_vehicle(const std::string& path);
Vehicle load_builtin_vehicle();

// The summary `lass vehicle` prints: per stage (booster, orbiter) its engines, thrust, Isp and
// weights; under "mated" the stack's lift-off and booster burn-out weights, lift-off T/W and
// acceleration limit (docs/vehicle-data.md).
nlohmann::json vehicle_summary(const Vehicle& v);

}  // namespace lass::api
