#pragma once
// Sample statistics with stated definitions: quantiles and the two-sample rank-sum test.
//
// Quantiles are R's type 7 (Hyndman & Fan, "Sample quantiles in statistical packages", The
// American Statistician 50(4), 1996, definition 7; the default of R's quantile() and of NumPy's
// percentile): for n sorted values x[0] <= ... <= x[n-1] and p in [0, 1],
//     h = (n - 1) p,  j = floor(h),  Q(p) = x[j] + (h - j) (x[j+1] - x[j]),   Q(p) = x[j] if h = j.
// +infinity may stand for "never" (an unsuccessful bootstrap resample): it sorts last, and a
// quantile that interpolates towards it is +infinity.
//
// The rank-sum test is the Wilcoxon rank-sum / Mann-Whitney U test of two independent samples,
// two-sided, as R's wilcox.test(x, y) computes it (Hollander & Wolfe, "Nonparametric Statistical
// Methods", 1973, ch. 4):
//   U = #{(i, j): x_i > y_j} + #{(i, j): x_i = y_j} / 2   (R's statistic W; U = R_x - nx(nx+1)/2
//       with R_x the sum of x's mid-ranks in the pooled sample).
//   exact  (no tie in the pooled sample and nx < 50 and ny < 50, R's rule): the null distribution
//       of U, counted over all C(nx+ny, nx) rank sets; p = min(1, 2 min(P(U <= u), P(U >= u))).
//   normal (otherwise): z = (U - nx ny / 2 - c) / sigma with the continuity correction
//       c = sign(U - nx ny / 2) / 2 and the tie-corrected
//       sigma^2 = nx ny / 12 ((N + 1) - sum_t (t^3 - t) / (N (N - 1))), N = nx + ny, t the size of
//       each group of tied values; p = 2 (1 - Phi(|z|)). When every value is the same (sigma = 0)
//       p = 1: the samples cannot be told apart.
#include <span>
#include <vector>

namespace fopid {

// Type-7 quantile of `sorted` (ascending). Throws std::invalid_argument if `sorted` is empty, not
// ascending, holds a NaN or -infinity, or p is not in [0, 1].
double quantile_type7(std::span<const double> sorted, double p);

struct Quartiles {
  double q1 = 0.0;      // type-7 quantile 0.25
  double median = 0.0;  // type-7 quantile 0.5
  double q3 = 0.0;      // type-7 quantile 0.75
};

// The quartiles of `values` (any order; the vector is sorted here). Throws as quantile_type7.
Quartiles quartiles(std::vector<double> values);

struct RankSumTest {
  double u = 0.0;        // #(x_i > y_j) + #(x_i = y_j) / 2, in [0, nx ny]
  double p_value = 1.0;  // two-sided, in (0, 1]
  bool exact = false;    // the exact null distribution (else the normal approximation)
};

// Throws std::invalid_argument if x or y is empty or holds a value that is not finite.
RankSumTest rank_sum_test(std::span<const double> x, std::span<const double> y);

}  // namespace fopid
