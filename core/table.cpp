#include "core/table.h"

#include <algorithm>
#include <stdexcept>

namespace lass {
namespace {

void require_increasing(const std::vector<double>& v, const char* what) {
  if (v.empty()) throw std::invalid_argument(std::string(what) + ": no break points");
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1]))
      throw std::invalid_argument(std::string(what) + ": break points not strictly increasing");
}

// Fraction along segment i, limited to [0, 1] when holding the end values.
double fraction(std::span<const double> b, std::size_t i, double v, Extrapolation ex) {
  if (b.size() == 1) return 0.0;
  const double f = (v - b[i]) / (b[i + 1] - b[i]);
  return ex == Extrapolation::kHold ? std::clamp(f, 0.0, 1.0) : f;
}

}  // namespace

std::size_t segment_index(std::span<const double> breaks, double value) {
  if (breaks.size() < 2) return 0;
  const auto it = std::upper_bound(breaks.begin() + 1, breaks.end() - 1, value);
  return static_cast<std::size_t>(it - breaks.begin()) - 1;
}

Table1D::Table1D(std::vector<double> x, std::vector<double> y, Extrapolation ex)
    : x_(std::move(x)), y_(std::move(y)), ex_(ex) {
  require_increasing(x_, "Table1D");
  if (x_.size() != y_.size()) throw std::invalid_argument("Table1D: x and y differ in length");
}

double Table1D::operator()(double v) const {
  if (x_.size() == 1) return y_[0];
  const std::size_t i = segment_index(x_, v);
  const double f = fraction(x_, i, v, ex_);
  return y_[i] + f * (y_[i + 1] - y_[i]);
}

Table2D::Table2D(std::vector<double> rows, std::vector<double> cols, std::vector<double> values,
                 Extrapolation row_ex, Extrapolation col_ex)
    : rows_(std::move(rows)),
      cols_(std::move(cols)),
      values_(std::move(values)),
      row_ex_(row_ex),
      col_ex_(col_ex) {
  require_increasing(rows_, "Table2D rows");
  require_increasing(cols_, "Table2D columns");
  if (values_.size() != rows_.size() * cols_.size())
    throw std::invalid_argument("Table2D: values do not fill rows x columns");
}

Table2D Table2D::constant(double value) {
  return Table2D({0.0}, {0.0}, {value}, Extrapolation::kHold, Extrapolation::kHold);
}

double Table2D::operator()(double row, double col) const {
  return at_segments(segment_index(rows_, row), segment_index(cols_, col), row, col);
}

double Table2D::at_segments(std::size_t i, std::size_t j, double row, double col) const {
  const std::size_t nc = cols_.size();
  const double fr = fraction(rows_, i, row, row_ex_);
  const double fc = fraction(cols_, j, col, col_ex_);
  const std::size_t i1 = rows_.size() > 1 ? i + 1 : i;
  const std::size_t j1 = nc > 1 ? j + 1 : j;
  auto at = [&](std::size_t r, std::size_t c) { return values_[r * nc + c]; };
  const double lo = at(i, j) + fc * (at(i, j1) - at(i, j));
  const double hi = at(i1, j) + fc * (at(i1, j1) - at(i1, j));
  return lo + fr * (hi - lo);
}

}  // namespace lass
