#pragma once
// Aerosurface trim: the elevons and body flap (pitch), the elevons differentially (roll) and the
// rudder (yaw) cancel the static aerodynamic moment about the CG up to their authority, which
// grows with q (moment = q S c dCm_max, q S b dCl_max, q S b dCn_max). What they cannot cancel
// is left to the gimbals or the pseudo-RCS. Surface deflections, hinge moments, rates and the
// surfaces' own lift and drag are not modelled: the vehicle is trimmed or it is not
// (docs/models/aerodynamics.md).

#include <Eigen/Core>
#include <array>
#include <cstddef>

#include "core/vehicle.h"

namespace lass {

struct SurfaceTrim {
  Eigen::Vector3d moment_ftlbf = Eigen::Vector3d::Zero();  // body X, Y, Z (roll, pitch, yaw)
  std::array<bool, 3> saturated{};  // the moment to cancel exceeded the authority on that axis
  bool any_saturated() const { return saturated[0] || saturated[1] || saturated[2]; }
};

// Authority on each axis at (q, Mach): the largest moment the surfaces give, ft*lbf; pitch
// nose-up (+Y) and nose-down (-Y) apart. Zero without surfaces.
struct SurfaceAuthority {
  Eigen::Vector3d positive_ftlbf = Eigen::Vector3d::Zero();  // largest +X, +Y, +Z moment
  Eigen::Vector3d negative_ftlbf = Eigen::Vector3d::Zero();  // largest -X, -Y, -Z moment (>= 0)
};
SurfaceAuthority surface_authority(const Aerosurfaces& s, const AeroReference& ref, double q_psf,
                                   double mach);

// The surfaces' moment cancelling `aero_moment_ftlbf` within `authority`. An axis is reported
// saturated when what is left exceeds `tolerance_ftlbf` (so a rudder without authority does not
// flag every hypersonic yaw moment); nothing without surfaces (nothing to saturate).
SurfaceTrim surface_trim(const SurfaceAuthority& authority,
                         const Eigen::Vector3d& aero_moment_ftlbf, bool have_surfaces,
                         double tolerance_ftlbf = 0);

// surface_trim(surface_authority(s, ref, q_psf, mach), aero_moment_ftlbf, !s.empty(),
// tolerance_ftlbf) for tolerance_ftlbf >= 0, looking up only the pitch table the moment's sign
// asks for (the other bound cannot bind or saturate) and starting the Mach segment searches from
// `mach_hint` (one hint for the four tables: they share their Mach break points as read). The
// same result: what the autopilots take every minor cycle.
SurfaceTrim surface_trim(const Aerosurfaces& s, const AeroReference& ref, double q_psf, double mach,
                         const Eigen::Vector3d& aero_moment_ftlbf, double tolerance_ftlbf,
                         std::size_t& mach_hint);

// The tolerance the autopilots use: a moment-coefficient excess of 0.001 (q S c).
double trim_tolerance_ftlbf(const AeroReference& ref, double q_psf);

}  // namespace lass
