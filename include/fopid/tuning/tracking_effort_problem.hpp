#pragma once
// The tracking–effort problem (issue 13, item 5; docs/model.md §8): two objectives a candidate,
//   0  the tracking cost: the criterion of SimOptions summed over x, y, θ and the scenarios, with
//      the divergence charge, exactly the cost TuningProblem::evaluate returns (same bits);
//   1  the control effort E = T0 Σ_k (τR,k² + τL,k²) summed over the scenarios (N² m² s);
// and the Pareto archive of every candidate evaluated (archiving_problem.hpp).
//
// A candidate that diverges on some scenario is not admissible: it never enters the archive, and
// the optimiser sees its effort as kDivergedEffort, the largest finite double (its measured effort
// stops at the divergence, so it would look cheap): it then ranks behind every converged
// candidate of lower cost, and among the diverged by its cost alone.
//
// The simulations are the nominal TuningProblem's (its scenarios, options, threads and batch
// evaluator, MPI ranks included); this problem keeps its own counters, best point and history.
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "fopid/sim/cost.hpp"
#include "fopid/tuning/archiving_problem.hpp"
#include "fopid/tuning/tuning_problem.hpp"

namespace fopid {

// What `--objectives` names: a tracking criterion, then "effort".
struct TrackingEffortObjectives {
  Criterion criterion = Criterion::iae;

  // {"iae", "effort"}: the objectives' names, as the result file keys them.
  std::vector<std::string> names() const;
  std::string to_string() const;  // "iae,effort"
};

inline constexpr const char* kEffortObjective = "effort";

// Reads "iae,effort" (any criterion of criterion_names(), then effort). Throws InputError
// prefixed by `where` naming the text and the rule: not two names, an unknown name, or not a
// criterion followed by effort.
TrackingEffortObjectives parse_objectives(const std::string& text, const std::string& where);

struct TrackingEffort {
  double cost = 0.0;    // objective 0
  double effort = 0.0;  // objective 1, as measured (up to the divergence, for a diverged run)
  bool diverged = false;  // on some scenario
};

// Both objectives of every gain set on `problem`'s scenarios, in one batch through its evaluator;
// not counted against its budget and not limited to its box. Throws std::logic_error for a robust
// problem (its objective is over draws).
std::vector<TrackingEffort> tracking_effort(const TuningProblem& problem, std::span<const Gains> gains);

class TrackingEffortProblem : public ArchivingProblem {
 public:
  static constexpr double kDivergedEffort = std::numeric_limits<double>::max();

  // `simulator` (not owned; it outlives this problem) runs the simulations; the box is its box.
  // Throws std::logic_error for a robust simulator.
  TrackingEffortProblem(const TuningProblem& simulator, std::int64_t budget);

 protected:
  void evaluate_objectives(std::span<const ParameterVector> points, std::span<double> objectives,
                           std::span<char> admissible) override;

 private:
  const TuningProblem& simulator_;
};

}  // namespace fopid
