#pragma once
// The outcome of an abort (study objective 2.2 d), judged when the run ends: success, miss
// (reached a terminal state but not within the criteria) or loss (never reached one: impact,
// loss of control, an orbiter limit broken on the way, over the landing weight, ...).

#include <string>

#include "core/constants.h"

#include "core/scenario.h"
#include "core/simulation_result.h"
#include "core/vehicle.h"

namespace lass {

// "dynamic pressure 797.0 psf above the limit 500.0 psf at 312.0 s": the breach for a reader.
std::string limit_breach_text(const LimitBreach& b);

// An abort to orbit succeeds with a perigee this far below its target or above (E-guidance aims
// at the target itself; the insertion cut-off leaves a few hundred feet either side).
inline constexpr double kOrbitPerigeeToleranceFt = 0.1 * kFtPerNmi;

// A number with one decimal, as the outcome reasons and the abort events print it.
std::string fmt1(double v);

// The fixed vocabulary of AbortSummary::cause (a coverage study's gap reasons, docs/aborts.md):
// dynamic_pressure_over_limit, heating_over_limit, normal_load_over_limit, q_alpha_over_limit
// (an orbiter limit broken, the first), ground_impact, loss_of_control, time_limit, diverged (no
// terminal state), over_landing_weight, site_out_of_glide_range (terminal state too far),
// terminal_altitude_outside_window, orbit_perigee_too_low (abort to orbit short of its target).
// Sets a.outcome, a.outcome_reason and a.cause from the summary, the criteria of `c`, the orbiter's
// limits and how the run ended. In this order: a limit broken on the way (the first one, loss),
// no terminal state (loss, how the run ended), the terminal weight above the maximum landing
// weight (loss), the scenario's load limit (loss), range and altitude window (miss).
void judge_abort(AbortSummary& a, const AbortConfig& c, const OrbiterLimits& limits,
                 TerminationReason reason);

}  // namespace lass
