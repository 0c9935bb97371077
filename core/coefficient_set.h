#pragma once
// AERO's eleven coefficient tables (COEF 5.5.3, COEFO 5.5.4) looked up together: the tables on
// one grid of break points interleaved per break point, so that one located (alpha, Mach) point
// interpolates them all, and the constant ones carried as their values.

#include <array>
#include <cstddef>
#include <vector>

#include "core/table.h"

namespace lass {

class CoefficientSet {
 public:
  static constexpr std::size_t kCount = 11;
  using Tables = std::array<const Table2D*, kCount>;
  using Values = std::array<double, kCount>;

  CoefficientSet() = default;
  // The set of `tables`, in their order; unbound when the tables that are neither empty nor
  // constant do not all share_axes (each is then looked up alone).
  static CoefficientSet bind(const Tables& tables);
  bool bound() const { return bound_; }
  // out[k] = tables[k] at (alpha, Mach held at the end columns), the value each table's own
  // lookup gives (Table2D::at's arithmetic per coefficient, a constant's value, 0 if empty).
  void lookup(double alpha_deg, double mach, Table2D::Hint& hint, Values& out) const;

 private:
  bool bound_ = false;
  Values constant_{};              // every coefficient's value if constant (0 for tabulated ones)
  Table2D axes_;                   // the shared break points and extrapolations
  std::vector<std::size_t> slot_;  // the tabulated coefficients' indices, the interleaving order
  std::vector<double> values_;     // [row][col][slot]
};

}  // namespace lass
