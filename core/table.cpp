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
    : x_(std::make_shared<const std::vector<double>>(std::move(x))), y_(std::move(y)), ex_(ex) {
  require_increasing(*x_, "Table1D");
  if (x_->size() != y_.size()) throw std::invalid_argument("Table1D: x and y differ in length");
}

Table1D Table1D::with_values(std::vector<double> y) const {
  if (y.size() != y_.size()) throw std::invalid_argument("Table1D: x and y differ in length");
  Table1D t = *this;
  t.y_ = std::move(y);
  return t;
}

const std::vector<double>& Table1D::no_breaks() {
  static const std::vector<double> none;
  return none;
}

double Table1D::operator()(double v) const {
  std::size_t fresh = 0;  // segment_index with any hint gives the plain search's segment
  return (*this)(v, fresh);
}

Table1D::Point Table1D::locate(double v, std::size_t& hint) const {
  if (y_.size() <= 1) return {};  // one value, or none (at: NaN)
  const std::size_t i = segment_index(*x_, v, hint);
  return {i, fraction(*x_, i, v, ex_)};
}

Table2D::Table2D(std::vector<double> rows, std::vector<double> cols, std::vector<double> values,
                 Extrapolation row_ex, Extrapolation col_ex)
    : rows_(std::make_shared<const std::vector<double>>(std::move(rows))),
      cols_(std::make_shared<const std::vector<double>>(std::move(cols))),
      values_(std::move(values)),
      row_ex_(row_ex),
      col_ex_(col_ex) {
  require_increasing(*rows_, "Table2D rows");
  require_increasing(*cols_, "Table2D columns");
  if (values_.size() != rows_->size() * cols_->size())
    throw std::invalid_argument("Table2D: values do not fill rows x columns");
}

const Table2D::Axis& Table2D::no_axis() {
  static const Axis empty = std::make_shared<const std::vector<double>>();
  return empty;
}

Table2D Table2D::constant(double value) {
  return Table2D({0.0}, {0.0}, {value}, Extrapolation::kHold, Extrapolation::kHold);
}

Table2D Table2D::with_values(std::vector<double> values) const {
  if (values.size() != values_.size())
    throw std::invalid_argument("Table2D: values do not fill rows x columns");
  Table2D t = *this;
  t.values_ = std::move(values);
  return t;
}

double Table2D::operator()(double row, double col) const {
  Hint fresh;  // segment_index with any hint gives the plain search's segment
  return at(locate(row, col, fresh));
}

Table2D::Point Table2D::locate(double row, double col, Hint& hint) const {
  Point p;
  p.i = segment_index(*rows_, row, hint.row);
  p.j = segment_index(*cols_, col, hint.col);
  p.fr = fraction(*rows_, p.i, row, row_ex_);
  p.fc = fraction(*cols_, p.j, col, col_ex_);
  p.i1 = rows_->size() > 1 ? p.i + 1 : p.i;
  p.j1 = cols_->size() > 1 ? p.j + 1 : p.j;
  return p;
}

}  // namespace lass
