// FAT (5.6): centre of gravity and inertias as functions of the present vehicle mass EWT.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/vehicle.h"

namespace lass {
namespace {

// The seed's two-point formula on the mass segment [WT(K-1), WT(K)] that brackets EWT:
//   X = (X(K-1) [WT(K) - EWT] - X(K) [WT(K-1) - EWT]) / (WT(K) - WT(K-1)).
// The OCR of 5.6 drops the closing parenthesis after "X(K-1"; the consistent form is the one
// above, which returns X(K-1) at WT(K-1) and X(K) at WT(K). Outside the table the end segment is
// used (the same expression then extends it linearly). All seven columns share the mass break
// points (the constructor gives each the same vector), so the segment and the three differences
// are formed once per lookup.
struct FatSegment {
  std::size_t k = 0;    // WT(K) is wt[k]; 0 when the table has a single break point
  double to_upper = 0;  // WT(K) - EWT
  double to_lower = 0;  // WT(K-1) - EWT
  double width = 0;     // WT(K) - WT(K-1)
};

FatSegment fat_segment(const std::vector<double>& wt, double ewt, std::size_t& hint) {
  FatSegment g;
  if (wt.size() < 2) return g;
  g.k = segment_index(wt, ewt, hint) + 1;
  g.to_upper = wt[g.k] - ewt;
  g.to_lower = wt[g.k - 1] - ewt;
  g.width = wt[g.k] - wt[g.k - 1];
  return g;
}

double fat(const Table1D& table, const FatSegment& g) {
  const std::vector<double>& x = table.y();
  // Under two break points (every column has the mass column's length): one value or none, a
  // default-constructed MassProperties.
  if (g.k == 0) return x.empty() ? 0.0 : x[0];
  return (x[g.k - 1] * g.to_upper - x[g.k] * g.to_lower) / g.width;
}

Table1D column(const std::vector<double>& mass, std::vector<double> values, const char* name) {
  if (values.size() != mass.size())
    throw std::invalid_argument(std::string("MassProperties: ") + name +
                                " does not match the mass break points in length");
  return Table1D(mass, std::move(values), Extrapolation::kLinear);
}

}  // namespace

MassProperties::MassProperties(std::vector<double> mass_slug, std::vector<double> xcg_ft,
                               std::vector<double> ycg_ft, std::vector<double> zcg_ft,
                               std::vector<double> ixx, std::vector<double> iyy,
                               std::vector<double> izz, std::vector<double> ixz)
    : xcg_(column(mass_slug, std::move(xcg_ft), "xcg")),
      ycg_(column(mass_slug, std::move(ycg_ft), "ycg")),
      zcg_(column(mass_slug, std::move(zcg_ft), "zcg")),
      ixx_(column(mass_slug, std::move(ixx), "ixx")),
      iyy_(column(mass_slug, std::move(iyy), "iyy")),
      izz_(column(mass_slug, std::move(izz), "izz")),
      ixz_(column(mass_slug, std::move(ixz), "ixz")) {}

MassPoint MassProperties::at(double mass_slug) const {
  std::size_t fresh = 0;
  return at(mass_slug, fresh);
}

MassPoint MassProperties::at(double mass_slug, std::size_t& hint) const {
  MassPoint p;
  const FatSegment g = fat_segment(xcg_.x(), mass_slug, hint);
  p.cg_ft = Eigen::Vector3d(fat(xcg_, g), fat(ycg_, g), fat(zcg_, g));
  if (!cg_offset_ft.isZero(0.0)) p.cg_ft += cg_offset_ft;  // none: the table's bits, -0.0 kept
  p.ixx = fat(ixx_, g);
  p.iyy = fat(iyy_, g);
  p.izz = fat(izz_, g);
  p.ixz = fat(ixz_, g);
  return p;
}

}  // namespace lass
