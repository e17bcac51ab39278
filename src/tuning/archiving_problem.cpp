#include "fopid/tuning/archiving_problem.hpp"

#include <cmath>
#include <stdexcept>

namespace fopid {

namespace {

std::size_t at_least_two(std::size_t objective_count) {
  if (objective_count < 2) {
    throw std::logic_error("ArchivingProblem: " + std::to_string(objective_count) +
                           " objectives (a multi-objective problem has at least two)");
  }
  return objective_count;
}

}  // namespace

ArchivingProblem::ArchivingProblem(Bounds bounds, std::int64_t budget, std::size_t objective_count)
    : MultiObjectiveProblem(bounds, budget), archive_(at_least_two(objective_count)) {}

void ArchivingProblem::evaluate_batch(std::span<const ParameterVector> points, std::span<double> costs) {
  const std::size_t width = objective_count();
  last_objectives_.assign(points.size() * width, 0.0);
  std::vector<char> admissible(points.size(), 0);
  evaluate_objectives(points, last_objectives_, admissible);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::span<const double> row = std::span<const double>(last_objectives_).subspan(i * width, width);
    for (const double value : row) {
      if (!std::isfinite(value)) throw std::logic_error("ArchivingProblem: an objective is not finite");
    }
    costs[i] = row[0];
    if (admissible[i] == 0) {
      ++inadmissible_;
      continue;
    }
    // Problem::evaluate counts this batch after evaluate_batch returns.
    archive_.add({points[i], std::vector<double>(row.begin(), row.end()), evaluations() + static_cast<std::int64_t>(i) + 1});
  }
}

void ArchivingProblem::on_reset() {
  archive_.clear();
  last_objectives_.clear();
  inadmissible_ = 0;
}

}  // namespace fopid
