#include "fopid/sim/risk.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "fopid/support/errors.hpp"
#include "fopid/support/statistics.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

// The invariants every measure relies on.
void check_costs(std::span<const double> costs) {
  if (costs.empty()) throw std::logic_error("a risk measure needs at least one draw cost");
  for (const double c : costs) {
    if (!std::isfinite(c)) throw std::logic_error("a draw cost is not finite");
  }
}

std::vector<double> sorted_costs(std::span<const double> costs) {
  check_costs(costs);
  std::vector<double> sorted(costs.begin(), costs.end());
  std::sort(sorted.begin(), sorted.end());
  return sorted;
}

}  // namespace

double mean_cost(std::span<const double> costs) {
  check_costs(costs);
  double sum = 0.0;
  for (const double c : costs) sum += c;
  return sum / static_cast<double>(costs.size());
}

double worst_cost(std::span<const double> costs) { return sorted_costs(costs).back(); }

std::size_t cvar_tail_count(std::size_t draws, double q) {
  if (!(q > 0.0 && q < 1.0)) throw std::logic_error("CVaR level outside (0, 1)");
  if (draws == 0) throw std::logic_error("a risk measure needs at least one draw cost");
  const double tail = (1.0 - q) * static_cast<double>(draws);
  const double whole = std::round(tail);
  // (1 − 0.7) · 10 = 3.0000000000000004 in doubles: that is 3 draws, not 4.
  const double n = std::abs(tail - whole) <= 1e-9 * std::max(1.0, tail) ? whole : std::ceil(tail);
  return std::clamp(static_cast<std::size_t>(n), std::size_t{1}, draws);
}

double cvar_cost(std::span<const double> costs, double q) {
  const std::vector<double> sorted = sorted_costs(costs);
  const std::size_t n = cvar_tail_count(sorted.size(), q);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += sorted[sorted.size() - 1 - i];  // worst first
  return sum / static_cast<double>(n);
}

double quantile_cost(std::span<const double> costs, double p) {
  if (!(p >= 0.0 && p <= 1.0)) throw std::logic_error("quantile level outside [0, 1]");
  return quantile_type7(sorted_costs(costs), p);
}

double RiskMeasure::of(std::span<const double> costs) const {
  switch (kind) {
    case Kind::mean: return mean_cost(costs);
    case Kind::cvar: return cvar_cost(costs, q);
    case Kind::worst: return worst_cost(costs);
  }
  throw std::logic_error("unknown risk measure");
}

std::vector<std::size_t> RiskMeasure::weighed_draws(std::span<const double> costs) const {
  check_costs(costs);
  std::vector<std::size_t> order(costs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  if (kind == Kind::mean) return order;
  // Highest cost first; among equal costs the lower index first.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return costs[a] > costs[b]; });
  order.resize(kind == Kind::worst ? 1 : cvar_tail_count(costs.size(), q));
  std::sort(order.begin(), order.end());
  return order;
}

std::string RiskMeasure::to_string() const {
  switch (kind) {
    case Kind::mean: return "mean";
    case Kind::cvar: return "cvar:" + format_double(q);
    case Kind::worst: return "worst";
  }
  throw std::logic_error("unknown risk measure");
}

RiskMeasure parse_risk(const std::string& text, const std::string& where) {
  const std::string head = where + " = \"" + text + "\": ";
  if (text == "mean") return {RiskMeasure::Kind::mean, 0.0};
  if (text == "worst") return {RiskMeasure::Kind::worst, 0.0};
  if (text.starts_with("cvar")) {
    if (!text.starts_with("cvar:") || text.size() == 5) {
      throw InputError(head + "expected cvar:Q with Q in (0, 1), e.g. cvar:0.9");
    }
    const std::string level = text.substr(5);
    double q = 0.0;
    try {
      q = parse_double(level, "Q");
    } catch (const InputError&) {
      throw InputError(head + "Q = \"" + level + "\" must be a finite number in (0, 1)");
    }
    if (!(q > 0.0 && q < 1.0)) {
      throw InputError(head + "Q = " + format_double(q) +
                       " must be in (0, 1) (CVaR_Q is the mean of the worst ceil((1 - Q) M) of "
                       "the M draw costs)");
    }
    return {RiskMeasure::Kind::cvar, q};
  }
  throw InputError(head + "unknown risk measure (expected one of: mean, cvar:Q with Q in (0, 1), worst)");
}

CostSummary summarize_costs(std::span<const double> costs) {
  return {mean_cost(costs), quantile_cost(costs, 0.5), quantile_cost(costs, 0.9),
          cvar_cost(costs, 0.9), worst_cost(costs)};
}

}  // namespace fopid
