#pragma once
// The one summation order of the controller's long sums (internal to src/): the
// Grünwald–Letnikov sum over the error history and gl_blocked's sum over its blocks.
//
// A sum S = Σ_{i=0}^{n−1} a_i b_i is computed as eight partial sums P_p = Σ_{i ≡ p (mod 8)} a_i b_i,
// each added up in increasing i, then combined as S = ((P0 + P4) + (P2 + P6)) + ((P1 + P5) +
// (P3 + P7)). Rounding depends on the order of the additions, so every path that must give the
// same bits has to use one order; this one suits both of them:
//
//  * a candidate alone (FopidController, and the simulator's one-lane pass that NLopt's
//    one-point evaluations take) vectorises along its history: eight consecutive terms are one
//    vector operation, where a single running sum would be one scalar addition per term;
//  * W candidates in lock-step (interleaved, term i of lane l at [i·W + l]) keep eight
//    accumulators per lane, so a row of W lanes is still one vector operation.
//
// Both compute, for every lane, the same IEEE operations in the same order (the project builds
// with -ffp-contract=off), so a candidate gives the same bits alone and in a group, and the
// standalone FopidController gives the bits of the simulator.
#include <array>
#include <cstddef>

namespace fopid {

inline constexpr std::size_t kPartialSums = 8;

// For each of C series sharing one kernel, and each of W lanes, the sum over the rows
// i = 0 … rows−1 of kernel[i·W + l] · series[c][i·W + l], in the order above:
// sums[c][l]. rows may be 0 (the sums are then 0).
template <std::size_t W, std::size_t C>
inline void interleaved_dot_products(const double* kernel, const std::array<const double*, C>& series,
                                     std::size_t rows, double (&sums)[C][W]) {
  constexpr std::size_t P = kPartialSums;
  // partial[c][p·W + l]: partial sum p of lane l. A group of P consecutive rows is P·W
  // consecutive values, and value q of a group belongs to partial q / W of lane q % W.
  double partial[C][P * W] = {};
  const std::size_t groups = rows / P;
  if constexpr (W >= P) {
    // A row is a full vector: the group's P rows are unrolled so that the P·C accumulators
    // stay in registers.
    for (std::size_t g = 0; g < groups; ++g) {
#pragma GCC unroll 8
      for (std::size_t p = 0; p < P; ++p) {
        const std::size_t row = (g * P + p) * W;
#pragma omp simd
        for (std::size_t l = 0; l < W; ++l) {
          const double k = kernel[row + l];
          for (std::size_t c = 0; c < C; ++c) partial[c][p * W + l] += k * series[c][row + l];
        }
      }
    }
  } else {
    // Fewer lanes than partials: a group is one short vector loop per series.
    for (std::size_t g = 0; g < groups; ++g) {
      const double* k = kernel + g * P * W;
      for (std::size_t c = 0; c < C; ++c) {
        const double* s = series[c] + g * P * W;
#pragma omp simd
        for (std::size_t q = 0; q < P * W; ++q) partial[c][q] += k[q] * s[q];
      }
    }
  }
  // The last rows − groups·P rows: row groups·P + p goes to partial p, after all its others.
  const std::size_t done = groups * P * W;
  const std::size_t rest = rows * W - done;
  for (std::size_t c = 0; c < C; ++c) {
#pragma omp simd
    for (std::size_t q = 0; q < rest; ++q) partial[c][q] += kernel[done + q] * series[c][done + q];
  }
  for (std::size_t c = 0; c < C; ++c) {
    const double* a = partial[c];
#pragma omp simd
    for (std::size_t l = 0; l < W; ++l) {
      sums[c][l] = ((a[0 * W + l] + a[4 * W + l]) + (a[2 * W + l] + a[6 * W + l])) +
                   ((a[1 * W + l] + a[5 * W + l]) + (a[3 * W + l] + a[7 * W + l]));
    }
  }
}

}  // namespace fopid
