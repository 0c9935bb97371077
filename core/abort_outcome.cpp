#include "core/abort_outcome.h"

#include <cstdio>
#include <string>

#include "core/constants.h"

namespace lass {

std::string fmt1(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

namespace {

// How a run that never reached a terminal state ended, for a reader and as a cause.
struct LossName {
  TerminationReason reason;
  const char* text;
  const char* cause;
};
constexpr LossName kLossNames[] = {
    {TerminationReason::kGroundImpact, "ground impact before the terminal state", "ground_impact"},
    {TerminationReason::kLossOfControl, "loss of control", "loss_of_control"},
    {TerminationReason::kTimeLimit, "no terminal state within the time limit", "time_limit"},
    {TerminationReason::kNonFiniteState, "the state diverged (non-finite)", "diverged"},
};

std::string loss_reason(TerminationReason r) {
  for (const LossName& n : kLossNames)
    if (n.reason == r) return n.text;
  return to_string(r);
}

const char* loss_cause(TerminationReason r) {
  for (const LossName& n : kLossNames)
    if (n.reason == r) return n.cause;
  return "diverged";
}

struct LimitName {
  const char* limit;
  const char* what;
  const char* unit;
  const char* cause;
};
// The limits entry_limit_breach reports (core/monitors.h), for a reader.
constexpr LimitName kLimitNames[] = {
    {"max_q_psf", "dynamic pressure", "psf", "dynamic_pressure_over_limit"},
    {"max_heating_rate_btu_ft2_s", "heating rate", "BTU/ft^2/s", "heating_over_limit"},
    {"max_normal_load_g", "normal load", "g", "normal_load_over_limit"},
    {"max_q_alpha_psf_deg", "q-alpha", "psf deg", "q_alpha_over_limit"},
};

// Abort to orbit, judged from the state vector at the end of the burn (the insertion cut-off, or
// the orbiter's propellant depletion): an orbit whose perigee is at least the target's.
void judge_orbit(AbortSummary& a, const AbortConfig& c, TerminationReason reason) {
  a.outcome = AbortOutcome::kLoss;
  if (!a.orbit) {
    a.outcome_reason = loss_reason(reason);
    a.cause = loss_cause(reason);
    return;
  }
  const double perigee_nmi = a.orbit->perigee_alt_ft / kFtPerNmi;
  const double target_nmi = c.orbit_perigee_altitude_ft / kFtPerNmi;
  if (a.orbit->perigee_alt_ft >= c.orbit_perigee_altitude_ft - kOrbitPerigeeToleranceFt) {
    a.outcome = AbortOutcome::kSuccess;
    a.outcome_reason =
        "orbit with perigee " + fmt1(perigee_nmi) + " nmi (target " + fmt1(target_nmi) + " nmi)";
  } else {
    a.cause = "orbit_perigee_too_low";
    a.outcome_reason = "perigee " + fmt1(perigee_nmi) + " nmi below the abort-to-orbit target " +
                       fmt1(target_nmi) + " nmi";
  }
}

}  // namespace

std::string limit_breach_text(const LimitBreach& b) {
  std::string what = b.limit, unit;
  for (const LimitName& n : kLimitNames)
    if (b.limit == n.limit) what = n.what, unit = std::string(" ") + n.unit;
  return what + " " + fmt1(b.value) + unit + " above the limit " + fmt1(b.limit_value) + unit +
         " at " + fmt1(b.t_s) + " s";
}

void judge_abort(AbortSummary& a, const AbortConfig& c, const OrbiterLimits& limits,
                 TerminationReason reason) {
  a.cause = "";
  if (a.limit_broken) {
    a.outcome = AbortOutcome::kLoss;
    a.outcome_reason = limit_breach_text(*a.limit_broken);
    a.cause = "diverged";
    for (const LimitName& n : kLimitNames)
      if (a.limit_broken->limit == n.limit) a.cause = n.cause;
  } else if (a.mode_flown == AbortMode::kOrbit) {
    judge_orbit(a, c, reason);
  } else if (!a.terminal_reached) {
    a.outcome = AbortOutcome::kLoss;
    a.outcome_reason = loss_reason(reason);
    a.cause = loss_cause(reason);
  } else if (a.terminal_weight_lb > limits.max_landing_weight_lb) {
    a.outcome = AbortOutcome::kLoss;
    a.outcome_reason = "weight " + fmt1(a.terminal_weight_lb) +
                       " lb at the terminal state above the maximum landing weight " +
                       fmt1(limits.max_landing_weight_lb) + " lb";
    a.cause = "over_landing_weight";
  } else if (a.max_normal_load_g > c.load_limit_g) {
    a.outcome = AbortOutcome::kLoss;
    a.outcome_reason = "normal load factor " + fmt1(a.max_normal_load_g) + " g above the limit";
    a.cause = "normal_load_over_limit";
  } else if (a.terminal_range_to_site_nmi > c.max_range_nmi) {
    a.outcome = AbortOutcome::kMiss;
    a.outcome_reason =
        "terminal state " + fmt1(a.terminal_range_to_site_nmi) + " nmi from the site";
    a.cause = "site_out_of_glide_range";
  } else if (a.terminal_altitude_ft < c.min_altitude_ft ||
             a.terminal_altitude_ft > c.max_altitude_ft) {
    a.outcome = AbortOutcome::kMiss;
    a.outcome_reason =
        "terminal altitude " + fmt1(a.terminal_altitude_ft) + " ft outside the window";
    a.cause = "terminal_altitude_outside_window";
  } else {
    a.outcome = AbortOutcome::kSuccess;
    a.outcome_reason = "terminal state over the site within the window";
  }
}

}  // namespace lass
