// Aerosurface trim within authority.
#include "core/aero_surfaces.h"

#include <algorithm>

namespace lass {
namespace {

double at_mach(const Table1D& t, double mach, std::size_t& hint) {
  if (t.empty()) return 0.0;
  return std::max(t(std::clamp(mach, t.x().front(), t.x().back()), hint), 0.0);
}

double at_mach(const Table1D& t, double mach) {
  std::size_t fresh = 0;
  return at_mach(t, mach, fresh);
}

}  // namespace

SurfaceAuthority surface_authority(const Aerosurfaces& s, const AeroReference& ref, double q_psf,
                                   double mach) {
  SurfaceAuthority a;
  if (s.empty()) return a;
  const double qsc = q_psf * ref.area_ft2 * ref.chord_ft, qsb = q_psf * ref.area_ft2 * ref.span_ft;
  const double roll = qsb * at_mach(s.roll_dcl, mach), yaw = qsb * at_mach(s.yaw_dcn, mach);
  a.positive_ftlbf = {roll, qsc * at_mach(s.pitch_up_dcm, mach), yaw};
  a.negative_ftlbf = {roll, qsc * at_mach(s.pitch_down_dcm, mach), yaw};
  return a;
}

double trim_tolerance_ftlbf(const AeroReference& ref, double q_psf) {
  return 1e-3 * q_psf * ref.area_ft2 * ref.chord_ft;
}

SurfaceTrim surface_trim(const Aerosurfaces& s, const AeroReference& ref, double q_psf, double mach,
                         const Eigen::Vector3d& aero_moment_ftlbf, double tolerance_ftlbf,
                         std::size_t& mach_hint) {
  if (s.empty()) return {};
  const double qsc = q_psf * ref.area_ft2 * ref.chord_ft, qsb = q_psf * ref.area_ft2 * ref.span_ft;
  const double roll = qsb * at_mach(s.roll_dcl, mach, mach_hint);
  const double yaw = qsb * at_mach(s.yaw_dcn, mach, mach_hint);
  // The surfaces give -M_Y: a +Y one within the pitch-up authority, a -Y one within the
  // pitch-down. The other bound, left 0, neither binds the clamp nor flags (tolerance >= 0).
  SurfaceAuthority a;
  a.positive_ftlbf = {roll, 0.0, yaw};
  a.negative_ftlbf = {roll, 0.0, yaw};
  if (-aero_moment_ftlbf.y() >= 0)
    a.positive_ftlbf.y() = qsc * at_mach(s.pitch_up_dcm, mach, mach_hint);
  else
    a.negative_ftlbf.y() = qsc * at_mach(s.pitch_down_dcm, mach, mach_hint);
  return surface_trim(a, aero_moment_ftlbf, true, tolerance_ftlbf);
}

SurfaceTrim surface_trim(const SurfaceAuthority& authority,
                         const Eigen::Vector3d& aero_moment_ftlbf, bool have_surfaces,
                         double tolerance_ftlbf) {
  SurfaceTrim t;
  if (!have_surfaces) return t;
  for (int k = 0; k < 3; ++k) {
    const double want = -aero_moment_ftlbf[k];
    const double lo = -authority.negative_ftlbf[k], hi = authority.positive_ftlbf[k];
    t.moment_ftlbf[k] = std::clamp(want, lo, hi);
    t.saturated[static_cast<std::size_t>(k)] =
        want > hi + tolerance_ftlbf || want < lo - tolerance_ftlbf;
  }
  return t;
}

}  // namespace lass
