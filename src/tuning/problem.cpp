#include "fopid/tuning/problem.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fopid/support/errors.hpp"
#include "fopid/tuning/run_observer.hpp"
#include "support/text.hpp"

namespace fopid {

bool Bounds::contains(const ParameterVector& p) const {
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (!(p[i] >= lower[i] && p[i] <= upper[i])) return false;
  }
  return true;
}

ParameterVector Bounds::clamp(const ParameterVector& p) const {
  ParameterVector out = p;
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    out[i] = std::min(std::max(p[i], lower[i]), upper[i]);
  }
  return out;
}

void Bounds::validate(const std::string& where) const {
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    const std::string name = std::string(kParameterNames[i]);
    const std::string pair = format_double(lower[i]) + ":" + format_double(upper[i]);
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i])) {
      throw InputError(where + " " + name + "=" + pair + ": bounds must be finite numbers");
    }
    if (lower[i] > upper[i]) {
      throw InputError(where + " " + name + "=" + pair + ": lower bound " +
                       format_double(lower[i]) + " > upper bound " + format_double(upper[i]));
    }
    for (const double bound : {lower[i], upper[i]}) {
      const std::string broken = parameter_rule_error(i, bound);
      if (!broken.empty()) throw InputError(where + " " + name + "=" + pair + ": " + broken);
    }
  }
}

void Bounds::apply_overrides(const std::string& text, const std::string& where) {
  Bounds changed = *this;  // these bounds stay as they are if the text is bad
  if (trim(text).empty()) throw InputError(where + " = \"\": expected NAME=LOW:HIGH[,...]");
  for (const std::string& item : split(text, ',')) {
    const auto eq = item.find('=');
    const std::string name = trim(item.substr(0, eq));
    if (eq == std::string::npos) {
      throw InputError(where + " item \"" + item + "\": expected NAME=LOW:HIGH");
    }
    const std::size_t index = parameter_index(name, where);
    const std::string range = trim(item.substr(eq + 1));
    const auto colon = range.find(':');
    if (colon == std::string::npos) {
      throw InputError(where + " " + name + "=" + range + ": expected LOW:HIGH");
    }
    changed.lower[index] = parse_double(range.substr(0, colon), where + " " + name + " lower bound");
    changed.upper[index] = parse_double(range.substr(colon + 1), where + " " + name + " upper bound");
  }
  changed.validate(where);
  *this = changed;
}

Problem::Problem(Bounds bounds, std::int64_t budget) : bounds_(bounds), budget_(budget) {}

void Problem::reset(std::int64_t budget) {
  budget_ = budget;
  stop_seen_ = false;
  evaluations_ = 0;
  best_cost_ = std::numeric_limits<double>::infinity();
  best_point_ = {};
  history_.clear();
  on_reset();
}

ProblemState Problem::state() const {
  return {budget_, evaluations_, best_cost_, best_point_, history_};
}

std::string problem_state_error(const ProblemState& state) {
  if (state.budget < 1) return "budget " + std::to_string(state.budget) + " is not >= 1";
  if (state.evaluations < 0 || state.evaluations > state.budget) {
    return std::to_string(state.evaluations) + " evaluations lie outside [0, the budget " +
           std::to_string(state.budget) + "]";
  }
  if ((state.evaluations == 0) != state.history.empty()) {
    return "the history must be empty exactly when no evaluation is done";
  }
  for (std::size_t i = 0; i < state.history.size(); ++i) {
    const HistoryEntry& h = state.history[i];
    const bool in_order = i == 0 || (h.evaluation > state.history[i - 1].evaluation &&
                                     h.best_cost < state.history[i - 1].best_cost);
    if (!in_order || h.evaluation < 1 || h.evaluation > state.evaluations ||
        !std::isfinite(h.best_cost)) {
      return "history entry " + std::to_string(i) +
             " is out of order (evaluations must increase and costs decrease)";
    }
  }
  if (!state.history.empty() && (state.history.back().best_cost != state.best_cost ||
                                 state.history.back().point != state.best_point)) {
    return "the best point and cost are not those of the last history entry";
  }
  return "";
}

void Problem::restore(const ProblemState& state) {
  const std::string error = problem_state_error(state);
  if (!error.empty()) throw std::logic_error("Problem::restore: " + error);
  budget_ = state.budget;
  evaluations_ = state.evaluations;
  best_cost_ = state.evaluations == 0 ? std::numeric_limits<double>::infinity() : state.best_cost;
  best_point_ = state.evaluations == 0 ? ParameterVector{} : state.best_point;
  history_ = state.history;
}

void Problem::evaluate(std::span<const ParameterVector> points, std::span<double> costs) {
  if (points.size() != costs.size()) {
    throw std::logic_error("Problem::evaluate: " + std::to_string(points.size()) + " points but " +
                           std::to_string(costs.size()) + " cost slots");
  }
  if (static_cast<std::int64_t>(points.size()) > remaining()) {
    throw std::logic_error("Problem::evaluate: a batch of " + std::to_string(points.size()) +
                           " exceeds the remaining budget of " + std::to_string(remaining()));
  }
  for (const ParameterVector& p : points) {
    if (!bounds_.contains(p)) {
      throw std::logic_error("Problem::evaluate: point outside the bounds: " +
                             to_string(Gains::from_vector(p)));
    }
  }
  evaluate_batch(points, costs);
  for (std::size_t i = 0; i < points.size(); ++i) {
    ++evaluations_;
    if (!std::isfinite(costs[i])) {
      throw std::logic_error("Problem::evaluate: non-finite cost for " +
                             to_string(Gains::from_vector(points[i])));
    }
    if (costs[i] < best_cost_) {
      best_cost_ = costs[i];
      best_point_ = points[i];
      history_.push_back({evaluations_, best_cost_, best_point_});
    }
  }
  if (observer_ != nullptr) observer_->batch_evaluated({evaluations_, budget_, best_cost_});
}

void Problem::set_observer(RunObserver* observer) {
  observer_ = observer;
  stop_seen_ = false;
}

bool Problem::stop_requested() const {
  if (!stop_seen_ && observer_ != nullptr) stop_seen_ = observer_->stop_requested();
  return stop_seen_;
}

double Problem::evaluate(const ParameterVector& point) {
  double cost = 0.0;
  evaluate(std::span<const ParameterVector>(&point, 1), std::span<double>(&cost, 1));
  return cost;
}

}  // namespace fopid
