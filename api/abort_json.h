#pragma once
// The abort-mode determinator's record as JSON (docs/aborts.md): a candidate's settings (the
// abort-block fields it flew besides the request's), the candidates of a decision, the mode
// and site flown. Shared by the result document and the sweep rows.

#include <nlohmann/json.hpp>

#include "core/simulation_result.h"

namespace lass::api {

// {mode, landing_site {name, lat_deg, lon_deg}, and the profile's fields: burnout_fit,
// intermediate_altitude_ft, terminal_energy {velocity_fps}, roll_deg,
// open_loop_propellant_fraction}, in the scenario's abort-block names: merged into the request's
// abort block they make the fixed-mode abort that flies the same flight.
nlohmann::json candidate_settings(const AbortCandidate& c);

// The settings of a flown abort: the decision's pick for mode auto, else {mode}.
nlohmann::json abort_settings(const AbortSummary& a);

// [{mode, site_name, outcome, outcome_reason, range_to_site_nmi, terminal_altitude_ft, margin,
// settings}] of a decision, in the order flown; [] without one.
nlohmann::json candidates_json(const AbortSummary& a);

}  // namespace lass::api
