#pragma once
// Break-point tables with linear interpolation, the lookup behind FAT (5.6), COEF and COEFO
// (5.5.3, 5.5.4) and the pitch profile of GUIDAN (Table V).
//
// Break points must be strictly increasing (the api layer validates data files and names the
// offending field; the constructors here re-check and throw std::invalid_argument).

#include <cstddef>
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
  double operator()(double x) const;
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  bool empty() const { return x_.empty(); }

 private:
  std::vector<double> x_, y_;
  Extrapolation ex_ = Extrapolation::kLinear;
};

// z(row, col), bilinear, `values` row-major [row][col]. Rows are the first argument (alpha or
// beta, deg), columns the second (Mach), as the seed's tables are laid out per alpha row.
class Table2D {
 public:
  Table2D() = default;
  Table2D(std::vector<double> rows, std::vector<double> cols, std::vector<double> values,
          Extrapolation row_ex, Extrapolation col_ex);
  // A table of one value everywhere.
  static Table2D constant(double value);
  double operator()(double row, double col) const;
  // Remembered row and column segments: one Hint may serve several tables on the same break
  // points, or successive lookups of one table.
  struct Hint {
    std::size_t row = 0, col = 0;
  };
  // The same value as operator()(row, col), the segment searches starting from `hint`.
  double operator()(double row, double col, Hint& hint) const {
    if (values_.size() == 1) {
      // A constant: at_segments(0, 0, ...) with both fractions 0, without the searches. The
      // same operations give the same value (v + 0 * (v - v) treats NaN, inf and -0 alike).
      const double v = values_[0];
      const double lo = v + 0.0 * (v - v);
      return lo + 0.0 * (lo - lo);
    }
    return at_segments(segment_index(rows_, row, hint.row), segment_index(cols_, col, hint.col),
                       row, col);
  }
  const std::vector<double>& rows() const { return rows_; }
  const std::vector<double>& cols() const { return cols_; }
  const std::vector<double>& values() const { return values_; }

 private:
  double at_segments(std::size_t i, std::size_t j, double row, double col) const;

  std::vector<double> rows_, cols_, values_;
  Extrapolation row_ex_ = Extrapolation::kHold, col_ex_ = Extrapolation::kHold;
};

}  // namespace lass
