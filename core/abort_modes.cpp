#include "core/abort_modes.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/abort_outcome.h"
#include "core/constants.h"
#include "core/earth.h"

namespace lass {

// The profiles: pre-flight I-loads per mode, found by scanning the built-in vehicle's aborts
// over every site of data/sites (docs/aborts.md, "The determinator"). Launch site: the Figure 22
// fit of the seed (alpha_E = 50 deg) to a low or a high intermediate target, heads-up; downrange:
// the fit re-derived for the downrange coast (lass burnout-fit) with a 3,500 ft/s terminal state
// (the glide's energy spent over the site), to a low or a high intermediate target.
const std::vector<AbortProfile>& abort_profiles() {
  static const std::vector<AbortProfile> profiles = {
      {"downrange_low", AbortMode::kDownrange, 0.24077, 0.93563, -0.38781, 200000.0, 3500.0, 0.0,
       0.0},
      {"downrange_high", AbortMode::kDownrange, 0.24077, 0.93563, -0.38781, 240000.0, 3500.0, 0.0,
       0.0},
      {"launch_site_low", AbortMode::kLaunchSite, 0.06236, 2.47813, -3.4733, 200000.0, 2000.0,
       180.0, 0.25},
      {"launch_site_high", AbortMode::kLaunchSite, 0.06236, 2.47813, -3.4733, 300000.0, 2000.0, 0.0,
       0.25},
  };
  return profiles;
}

GreatCircle great_circle(double lat_a_rad, double lon_a_rad, double lat_b_rad, double lon_b_rad) {
  const double dlon = lon_b_rad - lon_a_rad;
  const double ca = std::cos(lat_a_rad), sa = std::sin(lat_a_rad);
  const double cb = std::cos(lat_b_rad), sb = std::sin(lat_b_rad);
  const double y = cb * std::sin(dlon), x = ca * sb - sa * cb * std::cos(dlon);
  GreatCircle g;
  g.angle_rad = std::atan2(std::hypot(y, x), sa * sb + ca * cb * std::cos(dlon));
  g.bearing_rad = std::atan2(y, x);
  return g;
}

AbortConfig with_profile(const AbortConfig& request, const AbortSite& site, const AbortProfile& p) {
  AbortConfig c = request;
  c.mode = p.mode;
  c.site_name = site.name;
  c.site_lat_rad = site.lat_deg * kDegToRad;  // as the scenario reader converts
  c.site_lon_rad = site.lon_deg * kDegToRad;
  c.fit_a0 = p.fit_a0, c.fit_a1 = p.fit_a1, c.fit_a2 = p.fit_a2;
  c.intermediate_altitude_ft = p.intermediate_altitude_ft;
  c.terminal_velocity_fps = p.terminal_velocity_fps;
  c.roll_rad = p.roll_deg * kDegToRad;
  c.open_loop_propellant_fraction = p.open_loop_propellant_fraction;
  return c;
}

std::vector<AbortCandidate> abort_candidates(const AbortConfig& request, const GroundPoint& here) {
  std::vector<AbortCandidate> out;
  AbortCandidate orbit;
  orbit.config = request;
  orbit.config.mode = AbortMode::kOrbit;
  out.push_back(orbit);
  // Sites by range, split by the bearing from here against the heading.
  std::vector<std::pair<double, std::size_t>> ahead, behind;
  for (std::size_t i = 0; i < request.sites.size(); ++i) {
    const AbortSite& s = request.sites[i];
    const GreatCircle g =
        great_circle(here.lat_rad, here.lon_rad, s.lat_deg * kDegToRad, s.lon_deg * kDegToRad);
    const bool is_ahead =
        std::abs(wrap_pi(g.bearing_rad - here.heading_rad)) < kAheadConeDeg * kDegToRad;
    (is_ahead ? ahead : behind).emplace_back(g.angle_rad, i);
  }
  auto by_range = [](const auto& a, const auto& b) { return a.first < b.first; };
  std::stable_sort(ahead.begin(), ahead.end(), by_range);
  std::stable_sort(behind.begin(), behind.end(), by_range);
  auto add = [&](const auto& sites, std::size_t count, AbortMode mode) {
    const auto& profiles = abort_profiles();
    for (std::size_t i = 0; i < std::min(count, sites.size()); ++i)
      for (std::size_t p = 0; p < profiles.size(); ++p)
        if (profiles[p].mode == mode && out.size() < kMaxAbortCandidates) {
          AbortCandidate c;
          c.site_index = sites[i].second;
          c.profile_index = p;
          c.config = with_profile(request, request.sites[sites[i].second], profiles[p]);
          out.push_back(std::move(c));
        }
  };
  add(ahead, kDownrangeSites, AbortMode::kDownrange);
  add(behind, kReturnSites, AbortMode::kLaunchSite);
  return out;
}

AbortMargins abort_margins(const AbortSummary& a, const AbortConfig& c,
                           const OrbiterLimits& limits) {
  AbortMargins out;
  auto add = [&out](double m) {  // kept sorted: insertion into at most kMaxCriteria
    std::size_t i = out.count++;
    for (; i > 0 && out.smallest_first[i - 1] > m; --i)
      out.smallest_first[i] = out.smallest_first[i - 1];
    out.smallest_first[i] = m;
  };
  auto only = [](double m) {
    AbortMargins one;
    one.smallest_first[0] = m;
    one.count = 1;
    return one;
  };
  auto below = [&add](double value, double limit) {
    if (limit > 0) add(1.0 - value / limit);
  };
  below(a.max_q_psf, limits.max_q_psf);
  below(a.max_heating_btu_ft2_s, limits.max_heating_rate_btu_ft2_s);
  below(a.max_normal_load_g, std::min(limits.max_normal_load_g, c.load_limit_g));
  below(a.max_q_alpha_psf_deg, limits.max_q_alpha_psf_deg);
  if (a.mode_flown == AbortMode::kOrbit) {
    if (!a.orbit) return only(-1.0);
    const double target = c.orbit_perigee_altitude_ft;
    const double perigee = (a.orbit->perigee_alt_ft - target + kOrbitPerigeeToleranceFt) / target;
    // In orbit the perigee is the target's by construction: the margin is the propellant left.
    add(std::min(1.0, perigee >= 0 ? a.orbit_propellant_fraction : perigee));
    return out;
  }
  if (!a.terminal_reached) return only(-1.0);
  below(a.terminal_weight_lb, limits.max_landing_weight_lb);
  below(a.terminal_range_to_site_nmi, c.max_range_nmi);
  const double half = 0.5 * (c.max_altitude_ft - c.min_altitude_ft);
  if (half > 0)
    add(std::min(1.0, std::min(a.terminal_altitude_ft - c.min_altitude_ft,
                               c.max_altitude_ft - a.terminal_altitude_ft) /
                          half));
  if (out.count == 0) add(1.0);
  return out;
}

int mode_preference(AbortMode mode) {
  switch (mode) {
    case AbortMode::kOrbit:
      return 3;
    case AbortMode::kDownrange:
      return 2;
    case AbortMode::kLaunchSite:
      return 1;
    case AbortMode::kAuto:
      break;
  }
  return 0;
}

// Margins this close are a tie. Many are equal by design (the landing weight after the dump
// bounds most returns and downrange successes alike); rounding, not physics, would decide them.
constexpr double kMarginTie = 1e-9;

// Whether c has the more margin: the smallest margins compared first, the next where they tie.
bool more_margin(const AbortCandidate& c, const AbortCandidate& b) {
  const std::size_t n = std::min(c.margins.count, b.margins.count);
  for (std::size_t k = 0; k < n; ++k) {
    const double mc = c.margins.smallest_first[k], mb = b.margins.smallest_first[k];
    if (mc > mb + kMarginTie) return true;
    if (mc < mb - kMarginTie) return false;
  }
  return false;
}

std::size_t choose_candidate(const std::vector<AbortCandidate>& candidates) {
  auto outcome_rank = [](AbortOutcome o) {
    return o == AbortOutcome::kSuccess ? 2 : o == AbortOutcome::kMiss ? 1 : 0;
  };
  std::size_t best = 0;
  for (std::size_t i = 1; i < candidates.size(); ++i) {
    const AbortCandidate &c = candidates[i], &b = candidates[best];
    const int rc = outcome_rank(c.outcome), rb = outcome_rank(b.outcome);
    if (rc != rb) {
      if (rc > rb) best = i;
      continue;
    }
    if (rc == 2) {
      const int pc = mode_preference(c.config.mode), pb = mode_preference(b.config.mode);
      if (pc != pb) {
        if (pc > pb) best = i;
        continue;
      }
    }
    if (more_margin(c, b)) best = i;
  }
  return best;
}

}  // namespace lass
