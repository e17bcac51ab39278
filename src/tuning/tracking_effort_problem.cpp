#include "fopid/tuning/tracking_effort_problem.hpp"

#include <stdexcept>

#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

std::vector<std::string> TrackingEffortObjectives::names() const {
  return {std::string(fopid::to_string(criterion)), kEffortObjective};
}

std::string TrackingEffortObjectives::to_string() const {
  return std::string(fopid::to_string(criterion)) + "," + kEffortObjective;
}

TrackingEffortObjectives parse_objectives(const std::string& text, const std::string& where) {
  const std::string quoted = where + " = \"" + text + "\": ";
  std::string criteria;
  for (const std::string& name : criterion_names()) criteria += (criteria.empty() ? "" : ", ") + name;
  const std::string known = criteria + ", " + kEffortObjective;
  const std::vector<std::string> items = trim(text).empty() ? std::vector<std::string>{} : split(text, ',');
  for (const std::string& item : items) {
    const std::string name = trim(item);
    bool is_known = name == kEffortObjective;
    for (const std::string& c : criterion_names()) is_known = is_known || name == c;
    if (!is_known) throw InputError(quoted + "unknown objective \"" + name + "\" (expected one of: " + known + ")");
  }
  if (items.size() != 2) {
    throw InputError(quoted + "needs two objectives, a tracking criterion then effort (e.g. iae,effort); " +
                     "one objective alone is SimOptions::criterion's");
  }
  const std::string first = trim(items[0]), second = trim(items[1]);
  if (first == kEffortObjective || second != kEffortObjective) {
    throw InputError(quoted + "the first objective must be a tracking criterion (" + criteria +
                     ") and the second effort");
  }
  return {criterion_from_string(first, where)};
}

std::vector<TrackingEffort> tracking_effort(const TuningProblem& problem, std::span<const Gains> gains) {
  if (problem.robust()) throw std::logic_error("tracking_effort: a robust problem");
  const std::vector<SimResult> results = problem.simulate_batch_all(gains);
  std::vector<TrackingEffort> out(gains.size());
  const std::size_t scenarios = problem.scenarios().size();
  for (std::size_t c = 0; c < gains.size(); ++c) {
    // In scenario order, as TuningProblem sums its cost: the same bits.
    for (std::size_t s = 0; s < scenarios; ++s) {
      const SimResult& r = results[s * gains.size() + c];
      out[c].cost += r.cost;
      out[c].effort += r.metrics.effort;
      out[c].diverged = out[c].diverged || r.metrics.diverged;
    }
  }
  return out;
}

TrackingEffortProblem::TrackingEffortProblem(const TuningProblem& simulator, std::int64_t budget)
    : ArchivingProblem(simulator.bounds(), budget, 2), simulator_(simulator) {
  if (simulator.robust()) throw std::logic_error("TrackingEffortProblem: a robust simulator");
}

void TrackingEffortProblem::evaluate_objectives(std::span<const ParameterVector> points,
                                                std::span<double> objectives, std::span<char> admissible) {
  std::vector<Gains> gains;
  gains.reserve(points.size());
  for (const ParameterVector& p : points) gains.push_back(Gains::from_vector(p));
  const std::vector<TrackingEffort> values = tracking_effort(simulator_, gains);
  for (std::size_t i = 0; i < points.size(); ++i) {
    objectives[2 * i] = values[i].cost;
    objectives[2 * i + 1] = values[i].diverged ? kDivergedEffort : values[i].effort;
    admissible[i] = values[i].diverged ? 0 : 1;
  }
}

}  // namespace fopid
