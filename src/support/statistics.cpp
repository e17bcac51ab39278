#include "fopid/support/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace fopid {

double quantile_type7(std::span<const double> sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("quantile_type7: no values");
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("quantile_type7: p must lie in [0, 1]");
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    if (std::isnan(sorted[i]) || sorted[i] == -std::numeric_limits<double>::infinity()) {
      throw std::invalid_argument("quantile_type7: a value is NaN or -infinity");
    }
    if (i > 0 && sorted[i] < sorted[i - 1]) {
      throw std::invalid_argument("quantile_type7: the values are not sorted");
    }
  }
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const double floor_h = std::floor(h);
  const auto j = static_cast<std::size_t>(floor_h);
  const double fraction = h - floor_h;
  if (fraction == 0.0) return sorted[j];
  const double low = sorted[j];
  const double high = sorted[j + 1];
  // Interpolating towards +infinity (or between two of them) gives +infinity, not inf - inf = NaN.
  if (std::isinf(high)) return high;
  return low + fraction * (high - low);
}

Quartiles quartiles(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return {quantile_type7(values, 0.25), quantile_type7(values, 0.5), quantile_type7(values, 0.75)};
}

namespace {

// P(U <= u) and P(U >= u) under the null hypothesis, for samples of sizes m and n without ties:
// every set of m ranks out of 1..m+n is equally likely. count[s] is the number of m-subsets of
// {1, ..., N} with rank sum s, built one rank at a time (a subset-sum count; all additions of
// non-negative numbers, so the doubles keep their relative precision even beyond 2^53).
std::pair<double, double> exact_tails(std::size_t m, std::size_t n, double u) {
  const std::size_t total = m + n;
  const std::size_t max_sum = total * (total + 1) / 2;
  // ways[k][s]: subsets of size k of the ranks seen so far with sum s.
  std::vector<std::vector<double>> ways(m + 1, std::vector<double>(max_sum + 1, 0.0));
  ways[0][0] = 1.0;
  for (std::size_t rank = 1; rank <= total; ++rank) {
    for (std::size_t k = std::min(m, rank); k >= 1; --k) {
      const std::vector<double>& fewer = ways[k - 1];
      std::vector<double>& row = ways[k];
      for (std::size_t s = max_sum; s >= rank; --s) row[s] += fewer[s - rank];
    }
  }
  // U = S - m(m+1)/2, where S is the rank sum of the first sample.
  const double offset = static_cast<double>(m * (m + 1) / 2);
  double all = 0.0;
  double at_most = 0.0;
  double at_least = 0.0;
  for (std::size_t s = 0; s <= max_sum; ++s) {
    const double count = ways[m][s];
    if (count == 0.0) continue;
    const double value = static_cast<double>(s) - offset;
    all += count;
    if (value <= u) at_most += count;
    if (value >= u) at_least += count;
  }
  return {at_most / all, at_least / all};
}

}  // namespace

RankSumTest rank_sum_test(std::span<const double> x, std::span<const double> y) {
  if (x.empty() || y.empty()) throw std::invalid_argument("rank_sum_test: a sample is empty");
  struct Value {
    double value;
    bool from_x;
  };
  std::vector<Value> pooled;
  pooled.reserve(x.size() + y.size());
  for (double v : x) pooled.push_back({v, true});
  for (double v : y) pooled.push_back({v, false});
  for (const Value& v : pooled) {
    if (!std::isfinite(v.value)) throw std::invalid_argument("rank_sum_test: a value is not finite");
  }
  std::stable_sort(pooled.begin(), pooled.end(),
                   [](const Value& a, const Value& b) { return a.value < b.value; });

  // Mid-ranks (1-based): a group of t tied values at positions i..i+t-1 all get i + (t+1)/2.
  const std::size_t total = pooled.size();
  double rank_sum_x = 0.0;
  double tie_term = 0.0;  // sum over tie groups of t^3 - t
  bool ties = false;
  for (std::size_t i = 0; i < total;) {
    std::size_t end = i + 1;
    while (end < total && pooled[end].value == pooled[i].value) ++end;
    const auto t = static_cast<double>(end - i);
    const double mid_rank = static_cast<double>(i) + (t + 1.0) / 2.0;
    for (std::size_t k = i; k < end; ++k) {
      if (pooled[k].from_x) rank_sum_x += mid_rank;
    }
    if (end - i > 1) {
      ties = true;
      tie_term += t * t * t - t;
    }
    i = end;
  }
  const auto nx = static_cast<double>(x.size());
  const auto ny = static_cast<double>(y.size());
  RankSumTest result;
  result.u = rank_sum_x - nx * (nx + 1.0) / 2.0;

  result.exact = !ties && x.size() < 50 && y.size() < 50;
  if (result.exact) {
    const auto [at_most, at_least] = exact_tails(x.size(), y.size(), result.u);
    result.p_value = std::min(1.0, 2.0 * std::min(at_most, at_least));
    return result;
  }
  const auto n = static_cast<double>(total);
  const double variance = nx * ny / 12.0 * ((n + 1.0) - tie_term / (n * (n - 1.0)));
  if (!(variance > 0.0)) {
    result.p_value = 1.0;
    return result;
  }
  const double centred = result.u - nx * ny / 2.0;
  const double correction = centred > 0.0 ? 0.5 : (centred < 0.0 ? -0.5 : 0.0);
  const double z = (centred - correction) / std::sqrt(variance);
  // 2 (1 - Phi(|z|)) = erfc(|z| / sqrt 2), without the cancellation of 1 - Phi for large |z|.
  result.p_value = std::min(1.0, std::erfc(std::fabs(z) / std::sqrt(2.0)));
  return result;
}

}  // namespace fopid
