#pragma once
// The non-dominated set of a stream of evaluated candidates (every objective minimised), and the
// knee of a two-objective front (issue 13, item 5).
//
// Dominance: a dominates b when a_k <= b_k for every objective k and a_k < b_k for at least one.
// The archive holds exactly the non-dominated set of every candidate offered to it, one point per
// objective vector: a candidate equal in every objective to a point already held is dropped (the
// earlier one stays), so the same stream of candidates always gives the same archive.
//
// The knee (knee_of) of a front sorted by its first objective: each objective is normalised to
// [0, 1] between the front's extremes, u = (f1 − f1_min)/(f1_max − f1_min) and v the same of f2,
// so that the two ends are (0, 1) and (1, 0); the knee is the point farthest from the line
// through them on the side of the ideal point (0, 0), i.e. the largest (1 − u − v)/√2, the first
// of equals: the point that bulges most towards the ideal, the "maximum distance" knee (after Das
// 1999, normal-boundary intersection). The ends are at distance 0, so the knee's distance is >= 0;
// a front of one or two points, or one with either range zero, has no interior and its knee is
// its first point, at distance 0.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fopid/control/gains.hpp"

namespace fopid {

struct ParetoPoint {
  ParameterVector point{};
  std::vector<double> objectives;  // objective_count() values, each finite
  std::int64_t evaluation = 0;     // 1-based: the evaluation of the run that found it
};

// Whether `a` dominates `b` (same sizes; std::logic_error otherwise).
bool dominates(std::span<const double> a, std::span<const double> b);

class ParetoArchive {
 public:
  // objective_count >= 1 (std::logic_error otherwise).
  explicit ParetoArchive(std::size_t objective_count);

  std::size_t objective_count() const { return objective_count_; }

  // Keeps `candidate` unless a point held dominates it or has the same objectives, and removes
  // the points it dominates. Returns whether it was kept. Throws std::logic_error for a wrong
  // number of objectives or a value that is not finite.
  bool add(const ParetoPoint& candidate);

  // The points held, in increasing order of the first objective (then of the second, ...).
  const std::vector<ParetoPoint>& points() const { return points_; }

  void clear() { points_.clear(); }

 private:
  std::size_t objective_count_;
  std::vector<ParetoPoint> points_;
};

struct Knee {
  std::size_t index = 0;  // into the front
  double distance = 0.0;  // (1 − u − v)/√2 in the normalised objectives, >= 0
};

// The knee of a non-empty front of two-objective points sorted by the first objective (as
// ParetoArchive::points gives it). Throws std::logic_error for an empty front or points without
// exactly two objectives.
Knee knee_of(std::span<const ParetoPoint> front);

}  // namespace fopid
