// Aerosurface trim within authority.
#include "core/aero_surfaces.h"

#include <algorithm>

namespace lass {
namespace {

double at_mach(const Table1D& t, double mach, std::size_t& hint) {
  if (t.empty()) return 0.0;
  return std::max(t(std::clamp(mach, t.x().front(), t.x().back()), hint), 0.0);
}

// Which pitch bounds to look up: both, or only the one a pitch moment of this sign needs.
enum class PitchSides { kBoth, kUp, kDown };

// The authority at (q, Mach), the Mach segment searches started from `hint`; a pitch bound not
// asked for is left 0. Tables on one Mach axis (a vehicle file's `mach`) share one located
// point: the values at_mach gives each.
SurfaceAuthority authority_at(const Aerosurfaces& s, const AeroReference& ref, double q_psf,
                              double mach, std::size_t& hint, PitchSides pitch) {
  SurfaceAuthority a;
  if (s.empty()) return a;
  const double qsc = q_psf * ref.area_ft2 * ref.chord_ft, qsb = q_psf * ref.area_ft2 * ref.span_ft;
  const Table1D& roll_t = s.roll_dcl;
  const bool one_axis = roll_t.shares_breaks(s.yaw_dcn) && roll_t.shares_breaks(s.pitch_up_dcm) &&
                        roll_t.shares_breaks(s.pitch_down_dcm);
  const Table1D::Point p =
      one_axis ? roll_t.locate(std::clamp(mach, roll_t.x().front(), roll_t.x().back()), hint)
               : Table1D::Point{};
  const auto value = [&](const Table1D& t) {
    return one_axis ? std::max(t.at(p), 0.0) : at_mach(t, mach, hint);
  };
  const double roll = qsb * value(roll_t), yaw = qsb * value(s.yaw_dcn);
  a.positive_ftlbf = {roll, 0.0, yaw};
  a.negative_ftlbf = {roll, 0.0, yaw};
  if (pitch != PitchSides::kDown) a.positive_ftlbf.y() = qsc * value(s.pitch_up_dcm);
  if (pitch != PitchSides::kUp) a.negative_ftlbf.y() = qsc * value(s.pitch_down_dcm);
  return a;
}

}  // namespace

SurfaceAuthority surface_authority(const Aerosurfaces& s, const AeroReference& ref, double q_psf,
                                   double mach) {
  std::size_t fresh = 0;
  return authority_at(s, ref, q_psf, mach, fresh, PitchSides::kBoth);
}

double trim_tolerance_ftlbf(const AeroReference& ref, double q_psf) {
  return 1e-3 * q_psf * ref.area_ft2 * ref.chord_ft;
}

SurfaceTrim surface_trim(const Aerosurfaces& s, const AeroReference& ref, double q_psf, double mach,
                         const Eigen::Vector3d& aero_moment_ftlbf, double tolerance_ftlbf,
                         std::size_t& mach_hint) {
  if (s.empty()) return {};
  // The surfaces give -M_Y: a +Y one within the pitch-up authority, a -Y one within the
  // pitch-down. The other bound, left 0, neither binds the clamp nor flags (tolerance >= 0).
  const PitchSides pitch = -aero_moment_ftlbf.y() >= 0 ? PitchSides::kUp : PitchSides::kDown;
  return surface_trim(authority_at(s, ref, q_psf, mach, mach_hint, pitch), aero_moment_ftlbf, true,
                      tolerance_ftlbf);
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
