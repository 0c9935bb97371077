#pragma once
// The JSON spelling of a run's status, termination reason, abort outcome and cut-off reason
// (core keeps them as enums): the strings of the result document's contract.

#include <optional>
#include <string>

#include "core/simulation_result.h"

namespace lass::api {

const char* to_string(RunStatus s);                                // completed | failed
std::string termination_reason_string(const SimulationResult& r);  // "initia: why" for INITIA
const char* to_string(AbortOutcome o);                 // success | miss | loss ("" before judged)
std::optional<std::string> to_string(CutoffReason c);  // tgo | fuel, nothing before a cut-off
// launch_site | downrange | orbit | auto: the scenario's abort/mode, and back ("" -> launch_site).
const char* to_string(AbortMode m);
AbortMode abort_mode_from_string(const std::string& name);
const char* to_string(AbortFailure f);  // booster_shutdown | orbiter_engine_out

}  // namespace lass::api
