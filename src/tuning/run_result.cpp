#include "fopid/tuning/run_result.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace fopid {

namespace {

constexpr std::array<std::pair<StopReason, std::string_view>, 6> kStopReasonNames = {{
    {StopReason::budget_spent, "budget"},
    {StopReason::interrupted, "interrupted"},
    {StopReason::converged, "converged"},
    {StopReason::roundoff_limited, "roundoff_limited"},
    {StopReason::out_of_memory, "out_of_memory"},
    {StopReason::failed, "failure"},
}};

}  // namespace

std::string_view to_string(StopReason reason) {
  for (const auto& [value, name] : kStopReasonNames) {
    if (value == reason) return name;
  }
  throw std::logic_error("to_string: unknown StopReason");
}

std::optional<StopReason> stop_reason_from_string(std::string_view name) {
  for (const auto& [value, known] : kStopReasonNames) {
    if (known == name) return value;
  }
  return std::nullopt;
}

std::string stop_reason_names() {
  std::string names;
  for (const auto& [value, name] : kStopReasonNames) {
    names += (names.empty() ? "" : ", ") + std::string(name);
  }
  return names;
}

std::string stop_message_of(StopReason reason, std::int64_t evaluations, std::int64_t budget) {
  switch (reason) {
    case StopReason::budget_spent:
      return "spent the budget of " + std::to_string(budget) + " evaluations";
    case StopReason::interrupted:
      return "stopped on request after " + std::to_string(evaluations) + " of " +
             std::to_string(budget) + " evaluations";
    default: return "";
  }
}

GenerationStats generation_stats(std::int64_t generation, const Problem& problem,
                                 std::vector<double> costs) {
  if (costs.empty()) throw std::logic_error("generation_stats: a generation without candidates");
  std::sort(costs.begin(), costs.end());
  const std::size_t middle = costs.size() / 2;
  GenerationStats stats;
  stats.generation = generation;
  stats.evaluations = problem.evaluations();
  stats.best = problem.best_cost();
  stats.median = costs.size() % 2 == 1 ? costs[middle] : 0.5 * (costs[middle - 1] + costs[middle]);
  stats.worst = costs.back();
  return stats;
}

std::string RunResult::brief_report() const {
  char numbers[128];
  std::snprintf(numbers, sizeof numbers, "best cost %.6g after %lld evaluations in %.3g s",
                best_cost, static_cast<long long>(evaluations), wall_seconds);
  return optimizer + ": " + numbers + " (" + std::string(to_string(stop_reason)) + ")";
}

}  // namespace fopid
