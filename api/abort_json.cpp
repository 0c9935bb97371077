#include "api/abort_json.h"

#include <cmath>
#include <vector>

#include "api/result_strings.h"
#include "core/abort_modes.h"

namespace lass::api {

using nlohmann::json;

namespace {
json number_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}
}  // namespace

json candidate_settings(const AbortCandidate& c) {
  json s = {{"mode", to_string(c.config.mode)}};
  if (c.site_index) {
    const AbortSite& site = c.config.sites.at(*c.site_index);
    s["landing_site"] = {{"name", site.name}, {"lat_deg", site.lat_deg}, {"lon_deg", site.lon_deg}};
  }
  if (c.profile_index) {
    const AbortProfile& p = abort_profiles().at(*c.profile_index);
    s["burnout_fit"] = {{"a0", p.fit_a0}, {"a1", p.fit_a1}, {"a2", p.fit_a2}};
    s["intermediate_altitude_ft"] = p.intermediate_altitude_ft;
    s["terminal_energy"] = {{"velocity_fps", p.terminal_velocity_fps}};
    s["roll_deg"] = p.roll_deg;
    s["open_loop_propellant_fraction"] = p.open_loop_propellant_fraction;
  }
  return s;
}

json abort_settings(const AbortSummary& a) {
  if (a.decision) return candidate_settings(a.decision->candidates.at(a.decision->chosen));
  return {{"mode", to_string(a.mode_flown)}};
}

json candidates_json(const AbortSummary& a) {
  json out = json::array();
  if (!a.decision) return out;
  for (const AbortCandidate& c : a.decision->candidates)
    out.push_back({{"mode", to_string(c.config.mode)},
                   {"site_name",
                    c.config.mode == AbortMode::kOrbit ? json(nullptr) : json(c.config.site_name)},
                   {"outcome", to_string(c.outcome)},
                   {"outcome_reason", c.outcome_reason},
                   {"range_to_site_nmi", number_or_null(c.range_to_site_nmi)},
                   {"terminal_altitude_ft", number_or_null(c.terminal_altitude_ft)},
                   {"margin", c.margin},
                   {"margins", std::vector<double>(c.margins.smallest_first.begin(),
                                                   c.margins.smallest_first.begin() +
                                                       static_cast<long>(c.margins.count))},
                   {"settings", candidate_settings(c)}});
  return out;
}

}  // namespace lass::api
