#include "fopid/tuning/pareto_front.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fopid {

bool dominates(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size()) {
    throw std::logic_error("dominates: " + std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                           " objectives");
  }
  bool better_somewhere = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k] > b[k]) return false;
    better_somewhere = better_somewhere || a[k] < b[k];
  }
  return better_somewhere;
}

ParetoArchive::ParetoArchive(std::size_t objective_count) : objective_count_(objective_count) {
  if (objective_count == 0) throw std::logic_error("ParetoArchive: no objective");
}

bool ParetoArchive::add(const ParetoPoint& candidate) {
  const std::vector<double>& f = candidate.objectives;
  if (f.size() != objective_count_) {
    throw std::logic_error("ParetoArchive::add: " + std::to_string(f.size()) + " objectives, expected " +
                           std::to_string(objective_count_));
  }
  for (const double value : f) {
    if (!std::isfinite(value)) throw std::logic_error("ParetoArchive::add: an objective is not finite");
  }
  for (const ParetoPoint& held : points_) {
    if (held.objectives == f || dominates(held.objectives, f)) return false;
  }
  std::erase_if(points_, [&](const ParetoPoint& held) { return dominates(f, held.objectives); });
  // Lexicographic order of the objective vectors: the first objective decides, ties go on.
  const auto at = std::upper_bound(points_.begin(), points_.end(), f,
                                   [](const std::vector<double>& value, const ParetoPoint& held) {
                                     return value < held.objectives;
                                   });
  points_.insert(at, candidate);
  return true;
}

Knee knee_of(std::span<const ParetoPoint> front) {
  if (front.empty()) throw std::logic_error("knee_of: an empty front");
  for (const ParetoPoint& p : front) {
    if (p.objectives.size() != 2) throw std::logic_error("knee_of: a point without exactly two objectives");
  }
  const double f1_min = front.front().objectives[0], f1_max = front.back().objectives[0];
  double f2_min = front.front().objectives[1], f2_max = f2_min;
  for (const ParetoPoint& p : front) {
    f2_min = std::min(f2_min, p.objectives[1]);
    f2_max = std::max(f2_max, p.objectives[1]);
  }
  Knee knee;
  const double range1 = f1_max - f1_min, range2 = f2_max - f2_min;
  if (front.size() < 3 || !(range1 > 0) || !(range2 > 0)) return knee;
  for (std::size_t i = 0; i < front.size(); ++i) {
    const double u = (front[i].objectives[0] - f1_min) / range1;
    const double v = (front[i].objectives[1] - f2_min) / range2;
    const double distance = (1.0 - u - v) / std::sqrt(2.0);
    if (distance > knee.distance) knee = {i, distance};
  }
  return knee;
}

}  // namespace fopid
