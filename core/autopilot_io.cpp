// Shared autopilot helpers (AUTOPI 5.7.3.2, AUTOP2 5.8.1).
#include "core/autopilot_io.h"

#include <algorithm>
#include <cmath>

#include "core/aero_surfaces.h"
#include "core/constants.h"
#include "core/remainder.h"

namespace lass {

EulerAngles wrapped_difference(const EulerAngles& to, const EulerAngles& from) {
  const auto wrap = [](double a) { return remainder_of(a, 2 * kPi); };
  return {wrap(to.theta_rad - from.theta_rad), wrap(to.psi_rad - from.psi_rad),
          wrap(to.phi_rad - from.phi_rad)};
}

EngineThrusts engine_thrusts(const EngineSet& engines, const AutopilotInput& in) {
  EngineThrusts t;
  t.count = static_cast<std::size_t>(std::clamp(engines.count(), 0, kMaxEngines));
  const std::span<const double> factor = in.engine_factor;
  for (std::size_t k = 0; k < t.count; ++k)
    t.lbf[k] = factor.empty()      ? in.engine_thrust_lbf
               : k < factor.size() ? in.engine_thrust_lbf * factor[k]
                                   : 0.0;
  return t;
}

void trim_with_surfaces(const Configuration& config, const AutopilotInput& in,
                        AutopilotOutput& out) {
  std::size_t fresh = 0;
  const SurfaceTrim t =
      surface_trim(config.surfaces, config.aero.reference, in.q_psf, in.mach, in.aero_moment_ftlbf,
                   trim_tolerance_ftlbf(config.aero.reference, in.q_psf),
                   in.surface_mach_hint ? *in.surface_mach_hint : fresh);
  out.surface_moment_ftlbf = t.moment_ftlbf;
  out.trim_saturated = t.saturated;
}

}  // namespace lass
