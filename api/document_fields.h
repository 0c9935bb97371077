#pragma once
// The field tables of the documents (api/fields.h): the launch and free-flight scenarios, their
// results and the abort sweep, and the OpenAPI components and docs tables made from them.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api/fields.h"

namespace lass::api {

// The launch scenario (api/scenario_json.h). Its defaults are the nominal's: the table is where
// they are written, in the interface units the document prints back.
const std::vector<FieldSpec>& launch_scenario_fields();
// Its row at `path` ("abort/time_s"); std::logic_error for a path not in the table (a bug).
const FieldSpec& launch_scenario_field(const std::string& path);
// Table V, the inertial pitch profile as the seed prints it (seconds, radians), and its degrees:
// each radian value times kRadToDeg. Dividing a printed degree value by kRadToDeg gives the
// seed's radians back to the last bit (multiplying by kDegToRad does not, for two of them).
const std::vector<double>& table_v_time_s();
const std::vector<double>& table_v_pitch_rad();
double pitch_deg_to_rad(double deg);

// The free-flight scenario (api/free_flight_json.h); defaults: case 6, the writer's document.
const std::vector<FieldSpec>& free_flight_scenario_fields();

// The result of `lass run` for a launch (api/result_json.h) and a free flight, and of
// `lass sweep` (api/sweep.h). Every row is written unless opt().
const std::vector<FieldSpec>& launch_result_fields();
const std::vector<FieldSpec>& free_flight_result_fields();
const std::vector<FieldSpec>& sweep_result_fields();

// The generated components.schemas of api/openapi.json (LaunchScenario, FreeFlightScenario,
// Scenario, LaunchResult, LaunchSample, FreeFlightResult, FreeFlightSample, SweepRow,
// SweepSummary, SweepResult); the file must hold them unchanged (tests/api/field_table_test.cpp,
// scripts/update_schemas).
nlohmann::json generated_schemas();
// The generated tables of docs/scenario.md, by name (launch, abort, free_flight, result, sweep).
std::vector<std::pair<std::string, std::string>> generated_docs_tables();

}  // namespace lass::api
