#pragma once
// One term of a discrete transfer function's recursion (internal to src/): the sum of a kernel
// against the past of a signal, Σ_{k = first_lag .. min(index, length − 1)} kernel_k x_{index−k},
// for W interleaved lanes (row i of the history holds x_i of every lane, as LaneMatrix lays it
// out), the kernel stored last tap first (row length − 1 − k holds kernel_k of every lane) so that
// the sum streams both forward, oldest sample first, in the one order of summation.hpp. The scalar
// DiscreteSisoController (W = 1) and the lock-step simulator (sim/siso_lanes.hpp) share it, so a
// candidate gives the same bits alone and among others.
#include <algorithm>
#include <cstddef>

#include "control/summation.hpp"

namespace fopid {

// `length` >= 1 taps; `first_lag` 0 (the convolution at `index`) or 1 (its past only). The rows
// index − min(index, length − 1) … index − first_lag of `history` are read.
template <std::size_t W>
inline void lag_window_sum(const double* kernel_reversed, std::size_t length, std::size_t first_lag,
                           const double* history, std::size_t index, double (&sum)[1][W]) {
  const std::size_t last_lag = std::min(index, length - 1);
  const std::size_t terms = last_lag >= first_lag ? last_lag - first_lag + 1 : 0;
  interleaved_dot_products<W, 1>(kernel_reversed + (length - 1 - last_lag) * W, {history + (index - last_lag) * W},
                                 terms, sum);
}

}  // namespace fopid
