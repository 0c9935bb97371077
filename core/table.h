#pragma once
// Break-point tables with linear interpolation, the lookup behind FAT (5.6), COEF and COEFO
// (5.5.3, 5.5.4) and the pitch profile of GUIDAN (Table V).
//
// Break points must be strictly increasing (the api layer validates data files and names the
// offending field; the constructors here re-check and throw std::invalid_argument).

#include <cstddef>
#include <limits>
#include <memory>
#include <span>
#include <vector>

namespace lass {

// What a lookup does outside the break points.
enum class Extrapolation {
  kHold,    // hold the end value (Mach beyond the table, pitch profile past its last time)
  kLinear,  // extend the end segment (FAT's formula; COEF's linear-in-alpha model)
};

// Index i of the segment [x[i], x[i+1]] used for `value` (end segments outside the range).
std::size_t segment_index(std::span<const double> breaks, double value);
// The same index, tried first on the remembered segment `hint` and searched only when `value`
// lies outside it; `hint` is then updated. Successive steps of a run and tables on the same
// break points (AERO's coefficients, FAT's columns) rarely search. Any hint gives the result of
// segment_index: segment i is the one it returns exactly when breaks[i] <= value (not required
// of the first segment, which takes everything below) and value < breaks[i + 1] (not required of
// the last, which takes everything above); NaN fails both tests and is searched.
inline std::size_t segment_index(std::span<const double> breaks, double value, std::size_t& hint) {
  const std::size_t n = breaks.size(), i = hint;
  if (n < 2) return hint = 0;
  if (i + 2 <= n && (i == 0 || breaks[i] <= value) && (i + 2 == n || value < breaks[i + 1]))
    return i;
  return hint = segment_index(breaks, value);
}

// y(x) from one row of break points.
class Table1D {
 public:
  Table1D() = default;
  Table1D(std::vector<double> x, std::vector<double> y, Extrapolation ex = Extrapolation::kLinear);
  // A table on this one's break points and extrapolation with other values (same count).
  Table1D with_values(std::vector<double> y) const;
  double operator()(double x) const;
  // The same value, the segment search starting from `hint` (segment_index's hinted form).
  double operator()(double x, std::size_t& hint) const { return at(locate(x, hint)); }
  // Where x falls: the segment and the fraction along it.
  struct Point {
    std::size_t i = 0;
    double f = 0;
  };
  Point locate(double x, std::size_t& hint) const;
  // The value at a point located in this table or in one that shares_breaks with it: the same
  // value operator() gives there.
  double at(const Point& p) const {
    if (y_.size() <= 1) return y_.empty() ? std::numeric_limits<double>::quiet_NaN() : y_[0];
    return y_[p.i] + p.f * (y_[p.i + 1] - y_[p.i]);
  }
  // The same break points (one copy, see with_values) and extrapolation.
  bool shares_breaks(const Table1D& o) const { return x_ == o.x_ && ex_ == o.ex_; }
  const std::vector<double>& x() const { return x_ ? *x_ : no_breaks(); }
  const std::vector<double>& y() const { return y_; }
  bool empty() const { return y_.empty(); }

 private:
  static const std::vector<double>& no_breaks();
  std::shared_ptr<const std::vector<double>> x_;
  std::vector<double> y_;
  Extrapolation ex_ = Extrapolation::kLinear;
};

// z(row, col), bilinear, `values` row-major [row][col]. Rows are the first argument (alpha or
// beta, deg), columns the second (Mach), as the seed's tables are laid out per alpha row.
// Tables made by with_values share their break points (one copy), and a point located in one
// of them serves the others: AERO's eleven coefficients interpolate with one search and one pair
// of fractions.
class Table2D {
 public:
  Table2D() = default;
  Table2D(std::vector<double> rows, std::vector<double> cols, std::vector<double> values,
          Extrapolation row_ex, Extrapolation col_ex);
  // A table of one value everywhere.
  static Table2D constant(double value);
  // A table on this one's break points and extrapolations with other values (same count).
  Table2D with_values(std::vector<double> values) const;
  double operator()(double row, double col) const;
  // Remembered row and column segments: one Hint may serve several tables on the same break
  // points, or successive lookups of one table.
  struct Hint {
    std::size_t row = 0, col = 0;
  };
  // The same value as operator()(row, col), the segment searches starting from `hint`.
  double operator()(double row, double col, Hint& hint) const {
    if (values_.size() == 1) {
      // A constant: at() of segment (0, 0) with both fractions 0, without the searches. The
      // same operations give the same value (v + 0 * (v - v) treats NaN, inf and -0 alike).
      const double v = values_[0];
      const double lo = v + 0.0 * (v - v);
      return lo + 0.0 * (lo - lo);
    }
    return at(locate(row, col, hint));
  }
  // Where (row, col) falls: the segments and the fractions along them.
  struct Point {
    std::size_t i = 0, j = 0, i1 = 0, j1 = 0;
    double fr = 0, fc = 0;
  };
  Point locate(double row, double col, Hint& hint) const;
  // The value at a point located in this table or in one that shares_axes with it: the same
  // value operator() gives there.
  double at(const Point& p) const {
    const std::size_t nc = cols_->size();
    auto v = [&](std::size_t r, std::size_t c) { return values_[r * nc + c]; };
    const double lo = v(p.i, p.j) + p.fc * (v(p.i, p.j1) - v(p.i, p.j));
    const double hi = v(p.i1, p.j) + p.fc * (v(p.i1, p.j1) - v(p.i1, p.j));
    return lo + p.fr * (hi - lo);
  }
  // The same break points (one copy, see with_values) and extrapolations.
  bool shares_axes(const Table2D& o) const {
    return rows_ == o.rows_ && cols_ == o.cols_ && row_ex_ == o.row_ex_ && col_ex_ == o.col_ex_;
  }
  const std::vector<double>& rows() const { return *rows_; }
  const std::vector<double>& cols() const { return *cols_; }
  const std::vector<double>& values() const { return values_; }

 private:
  using Axis = std::shared_ptr<const std::vector<double>>;
  static const Axis& no_axis();

  Axis rows_ = no_axis(), cols_ = no_axis();
  std::vector<double> values_;
  Extrapolation row_ex_ = Extrapolation::kHold, col_ex_ = Extrapolation::kHold;
};

}  // namespace lass
