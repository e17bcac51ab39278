#pragma once
// The interleaved layout of the lock-step simulator (internal to src/sim/).
//
// A LaneMatrix<W> is a table of `rows` rows of W lanes (one lane per candidate), lane l of row i
// at [i·W + l]: one row is W contiguous doubles, so an operation on a row is one vector operation
// across candidates, and consecutive rows follow each other, so rows [i, i + m) are one contiguous
// stretch of m·W values (a sum over rows streams memory forward). The kernels, histories and
// block sums of the lane operators are all kept this way; nothing else indexes [i·W + l] by hand.
//
// Preconditions (row and lane indices in range) are asserted in checked builds.
#include <cassert>
#include <cstddef>
#include <memory>

namespace fopid::sim {

template <std::size_t W>
class LaneMatrix {
 public:
  LaneMatrix() = default;
  // `rows` rows, not initialised: every row must be written before it is read (the histories
  // are written sample by sample, so zero-filling them would be wasted work).
  explicit LaneMatrix(std::size_t rows)
      : rows_(rows), values_(std::make_unique_for_overwrite<double[]>(rows * W)) {}
  // `rows` rows, every value `fill`.
  LaneMatrix(std::size_t rows, double fill) : LaneMatrix(rows) {
    for (std::size_t i = 0; i < rows * W; ++i) values_[i] = fill;
  }

  std::size_t rows() const { return rows_; }

  double* row(std::size_t i) {
    assert(i < rows_);
    return values_.get() + i * W;
  }
  const double* row(std::size_t i) const {
    assert(i < rows_);
    return values_.get() + i * W;
  }
  // Rows [first, first + count) as one stretch of count·W values.
  const double* rows_from(std::size_t first, [[maybe_unused]] std::size_t count) const {
    assert(first + count <= rows_);
    return values_.get() + first * W;
  }
  double& at(std::size_t i, std::size_t lane) {
    assert(lane < W);
    return row(i)[lane];
  }

 private:
  std::size_t rows_ = 0;
  std::unique_ptr<double[]> values_;
};

}  // namespace fopid::sim
