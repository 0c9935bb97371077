#pragma once
// The abort-mode determinator (study objective 2.2 d; beyond the seed, whose assumption 9 fixes
// the abort time and mode in advance). At the abort time every candidate — abort to orbit, and
// each reachable site flown with each of the mode's profiles of pre-flight I-loads — is flown in
// fast time from a copy of the flight state (Simulation, core/sequencer.h); the most preferred
// mode that succeeds is picked, the larger margin within a mode. As the Shuttle's Abort Region
// Determinator and Orion's abort-mode achievability algorithm decide. docs/aborts.md.
//
// Pure functions: the candidates of a state, the margin of an outcome, the choice.

#include <cstddef>
#include <vector>

#include "core/scenario.h"
#include "core/simulation_result.h"
#include "core/vehicle.h"

namespace lass {

// A ceiling on the fast-time flights one decision may cost.
inline constexpr std::size_t kMaxAbortCandidates = 32;

// Where the vehicle is over the earth at the decision: geocentric latitude, earth-fixed
// longitude and the compass heading of its air-relative velocity (READO's).
struct GroundPoint {
  double lat_rad = 0, lon_rad = 0, heading_rad = 0;
};

// Great-circle central angle (rad) and initial bearing (rad from north, east positive) from a to
// b on the sphere.
struct GreatCircle {
  double angle_rad = 0, bearing_rad = 0;
};
GreatCircle great_circle(double lat_a_rad, double lon_a_rad, double lat_b_rad, double lon_b_rad);

// A profile: the pre-flight I-loads of one mode, the abort-block fields a candidate sets besides
// its mode and site.
struct AbortProfile {
  const char* name;
  AbortMode mode;
  double fit_a0, fit_a1, fit_a2;  // Figure 22 burnout fit
  double intermediate_altitude_ft;
  double terminal_velocity_fps;
  double roll_deg;
  double open_loop_propellant_fraction;
};
const std::vector<AbortProfile>& abort_profiles();

// The candidates to fly for `request` (mode auto) from `here` (not yet flown: outcome pending),
// at most kMaxAbortCandidates, in a fixed order: abort to orbit; downrange to the nearest sites
// ahead (bearing within kAheadConeDeg of the heading), each with every downrange profile; a
// return with the pitch-around to the nearest sites behind, each with every launch-site profile.
// Each config is `request` with mode, site and the profile's fields set (with_profile).
std::vector<AbortCandidate> abort_candidates(const AbortConfig& request, const GroundPoint& here);
AbortConfig with_profile(const AbortConfig& request, const AbortSite& site, const AbortProfile& p);

// Sites ahead and behind that abort_candidates flies, and the cone that tells them apart.
inline constexpr std::size_t kDownrangeSites = 10, kReturnSites = 4;
inline constexpr double kAheadConeDeg = 60.0;

// The dimensionless margins of a judged abort, each criterion's fractional one, smallest first:
// range 1 - r / r_max, the altitude window's distance to its nearer edge over half its width,
// each orbiter limit's 1 - peak / limit, the landing weight's, the normal load's; for an abort to
// orbit short of its perigee (h_p - h_target) / h_target, in orbit the propellant left over the
// orbiter's load. The first is the abort's margin: > 0 inside every criterion, < 0 the shortfall
// of the worst; -1 alone for an abort that never reached a terminal state or an orbit.
AbortMargins abort_margins(const AbortSummary& a, const AbortConfig& c,
                           const OrbiterLimits& limits);

// The preference of a mode (higher first): orbit, downrange, launch site — the Shuttle's order
// for a performance loss (abort to orbit, transoceanic, return to launch site).
int mode_preference(AbortMode mode);

// The candidate to fly: a success of the most preferred mode, the largest margin among them;
// with no success, the best outcome (miss before loss), the largest margin. Margins within 1e-9
// of each other tie, and the next smallest criterion's margin decides (`margins`, smallest
// first: the most margin where each is tightest); all tied, the first.
std::size_t choose_candidate(const std::vector<AbortCandidate>& candidates);

}  // namespace lass
