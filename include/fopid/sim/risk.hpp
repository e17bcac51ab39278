#pragma once
// Risk measures over the costs of M draws (docs/model.md §7), and the summary of a cost sample.
//
// Here, beside the per-scenario criteria (cost.hpp), because everything that scores gains over
// draws needs the same definitions: the tuner's robust objective, the held-out validation and
// `simulate --draws`; sim is the lowest layer that deals in costs, so all of them can use it.
//
// Definitions, for costs c_1 … c_M (M >= 1) and their ascending order c_(1) <= … <= c_(M):
//   mean      (1/M) Σ c_i, summed in the order given (draw index order: reproducible)
//   worst     c_(M)
//   CVaR_q    the mean of the worst n = ⌈(1 − q) M⌉ costs, q in (0, 1): q = 0.9 averages the
//             worst tenth. n is rounded up as a decimal would be: a product that is a whole number
//             but for floating-point rounding counts as that number ((1 − 0.7)·10 is 3, not 4).
//   p-quantile  linear interpolation between order statistics, h = (M − 1) p, j = ⌊h⌋:
//             c_(j+1) + (h − j)(c_(j+2) − c_(j+1)) — NumPy's default and R's type 7, so p50 of
//             {1, 2, 3, 4} is 2.5 and p90 of {1, …, 10} is 9.1.
// Costs must be finite (the simulator charges diverged runs finite costs) and M >= 1; anything
// else is a broken invariant, std::logic_error.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace fopid {

double mean_cost(std::span<const double> costs);
double worst_cost(std::span<const double> costs);
// n = ⌈(1 − q) M⌉, in [1, M] for q in (0, 1).
std::size_t cvar_tail_count(std::size_t draws, double q);
double cvar_cost(std::span<const double> costs, double q);
double quantile_cost(std::span<const double> costs, double p);  // p in [0, 1]

// What a robust search minimises over a candidate's draw costs.
struct RiskMeasure {
  enum class Kind { mean, cvar, worst };
  Kind kind = Kind::mean;
  double q = 0.0;  // CVaR's level, in (0, 1); 0 for mean and worst

  double of(std::span<const double> costs) const;
  // The draws `of` averages, in ascending index order: all of them for the mean, the worst
  // ⌈(1 − q) M⌉ for CVaR, the worst one for worst (ties go to the lower index). A cost made of
  // parts (a draw's cost is the sum of its scenarios') splits the measure into the parts' means
  // over these draws, which add up to it.
  std::vector<std::size_t> weighed_draws(std::span<const double> costs) const;
  // "mean", "worst" or "cvar:Q" with Q written shortest (reads back by parse_risk).
  std::string to_string() const;
  bool operator==(const RiskMeasure&) const = default;
};

// "mean", "worst" or "cvar:Q", Q a number in (0, 1). Throws InputError naming `where` (e.g.
// "--risk"), the text and the rule: --risk = "cvar:1.5": Q = 1.5 must be in (0, 1) ...
RiskMeasure parse_risk(const std::string& text, const std::string& where);

// The held-out summary of a gain set.
struct CostSummary {
  double mean = 0.0, p50 = 0.0, p90 = 0.0, cvar90 = 0.0, worst = 0.0;
  bool operator==(const CostSummary&) const = default;
};
CostSummary summarize_costs(std::span<const double> costs);

}  // namespace fopid
