// Shared autopilot helpers (AUTOPI 5.7.3.2, AUTOP2 5.8.1).
#include "core/autopilot_io.h"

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
