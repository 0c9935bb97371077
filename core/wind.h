#pragma once
// Winds aloft (the seed's limitation 2: "no provisions for wind effects"): a horizontal wind
// profile over geometric altitude, blowing over the rotating earth. AERO takes the air-relative
// velocity V_A = V_P - W_EP x R_P - V_W; EOM is unchanged. Direction is meteorological: the
// direction the wind blows FROM, clockwise from north (a 270 deg wind blows toward the east).

#include <Eigen/Core>
#include <vector>

namespace lass {

struct WindProfile {
  std::vector<double> altitude_ft;  // strictly increasing break points; ends held beyond them
  std::vector<double> speed_fps;    // >= 0
  std::vector<double> from_rad;     // interpolated as given (no wrap: write 350, 370 not 350, 10)
  double speed_scale = 1.0;         // the whole profile's speed times this (a dispersion's knob)
  double from_offset_rad = 0.0;     // ... and its direction turned by this
  // Empty, or every speed (or the scale) zero: no wind, and AERO's inputs are left as they are.
  bool calm() const;
};

// Speed (ft/s) and from-direction (rad) at an altitude: linear between break points.
struct WindAt {
  double speed_fps = 0, from_rad = 0;
};
WindAt wind_at(const WindProfile& w, double altitude_ft);

// The wind's velocity relative to the earth's surface, in platform axes, at position
// `position_platform_ft` (from the earth's centre) and `altitude_ft`: horizontal in the local
// geocentric frame (up = R / |R|, east = pole x up, north = up x east). Zero when calm or at the
// pole axis.
Eigen::Vector3d wind_platform_fps(const WindProfile& w, double altitude_ft,
                                  const Eigen::Vector3d& position_platform_ft,
                                  const Eigen::Vector3d& pole_unit_platform);

}  // namespace lass
