#include "core/wind.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/table.h"

namespace lass {

bool WindProfile::calm() const {
  if (speed_fps.empty() || speed_scale == 0.0) return true;
  return std::all_of(speed_fps.begin(), speed_fps.end(), [](double v) { return v == 0.0; });
}

WindAt wind_at(const WindProfile& w, double altitude_ft) {
  const std::size_t n = w.altitude_ft.size();
  if (n == 0) return {};
  if (n == 1) return {w.speed_fps[0], w.from_rad[0]};
  const std::size_t i = segment_index(w.altitude_ft, altitude_ft);
  const double f = std::clamp(
      (altitude_ft - w.altitude_ft[i]) / (w.altitude_ft[i + 1] - w.altitude_ft[i]), 0.0, 1.0);
  return {w.speed_fps[i] + f * (w.speed_fps[i + 1] - w.speed_fps[i]),
          w.from_rad[i] + f * (w.from_rad[i + 1] - w.from_rad[i])};
}

Eigen::Vector3d wind_platform_fps(const WindProfile& w, double altitude_ft,
                                  const Eigen::Vector3d& position_platform_ft,
                                  const Eigen::Vector3d& pole_unit_platform) {
  if (w.calm()) return Eigen::Vector3d::Zero();
  const WindAt at = wind_at(w, altitude_ft);
  const double speed = at.speed_fps * w.speed_scale;
  const Eigen::Vector3d up = position_platform_ft.normalized();
  const Eigen::Vector3d east_dir = pole_unit_platform.cross(up);
  const double en = east_dir.norm();
  if (!(en > 1e-12) || speed == 0.0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d east = east_dir / en;
  const Eigen::Vector3d north = up.cross(east);
  // Blowing toward from + 180 deg: -(cos from) north - (sin from) east.
  const double from = at.from_rad + w.from_offset_rad;
  return -speed * (std::cos(from) * north + std::sin(from) * east);
}

}  // namespace lass
