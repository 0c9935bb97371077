#include "core/coefficient_set.h"

#include <algorithm>

namespace lass {

CoefficientSet CoefficientSet::bind(const Tables& tables) {
  CoefficientSet s;
  const Table2D* grid = nullptr;
  for (std::size_t k = 0; k < kCount; ++k) {
    const Table2D& t = *tables[k];
    if (t.values().empty()) continue;  // not supplied: 0
    if (t.values().size() == 1) {
      Table2D::Hint any;
      s.constant_[k] = t(0.0, 0.0, any);  // a constant's lookup ignores the point
      continue;
    }
    if (grid && !t.shares_axes(*grid)) return CoefficientSet();
    grid = &t;
    s.slot_.push_back(k);
  }
  if (grid) {
    s.axes_ = *grid;
    const std::size_t n = grid->values().size(), m = s.slot_.size();
    s.values_.resize(n * m);
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t p = 0; p < n; ++p) s.values_[p * m + j] = tables[s.slot_[j]]->values()[p];
  }
  s.bound_ = true;
  return s;
}

void CoefficientSet::lookup(double alpha_deg, double mach, Table2D::Hint& hint, Values& out) const {
  out = constant_;
  if (slot_.empty()) return;
  const auto& m = axes_.cols();
  const Table2D::Point p = axes_.locate(alpha_deg, std::clamp(mach, m.front(), m.back()), hint);
  // Table2D::at for each slot, the corners `ns` doubles apart.
  const std::size_t ns = slot_.size(), nc = m.size();
  const double* v00 = &values_[(p.i * nc + p.j) * ns];
  const double* v01 = &values_[(p.i * nc + p.j1) * ns];
  const double* v10 = &values_[(p.i1 * nc + p.j) * ns];
  const double* v11 = &values_[(p.i1 * nc + p.j1) * ns];
  for (std::size_t s = 0; s < ns; ++s) {
    const double lo = v00[s] + p.fc * (v01[s] - v00[s]);
    const double hi = v10[s] + p.fc * (v11[s] - v10[s]);
    out[slot_[s]] = lo + p.fr * (hi - lo);
  }
}

}  // namespace lass
