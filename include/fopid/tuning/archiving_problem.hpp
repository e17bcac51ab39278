#pragma once
// A multi-objective problem that keeps the Pareto archive of its run: the non-dominated set of
// EVERY candidate it evaluated (pareto_front.hpp), not only of the optimiser's last population.
//
// A subclass gives, for a batch, each candidate's objectives and whether it is admissible (may
// enter the archive: for the tuning problem, a closed loop that did not diverge). The objectives
// of an inadmissible candidate are what the optimiser sees of it (finite, chosen by the subclass
// so that it ranks behind the admissible ones); they never reach the archive. Objective 0 is the
// cost Problem::evaluate returns, so the budget, the best point and the history are those of the
// first objective, as for every optimiser.
//
// The archive grows with the candidates in evaluation order, so the same evaluations give the
// same archive, whatever the batch sizes or the thread count. Problem::reset clears it.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fopid/tuning/multi_objective_problem.hpp"
#include "fopid/tuning/pareto_front.hpp"

namespace fopid {

class ArchivingProblem : public MultiObjectiveProblem {
 public:
  // objective_count >= 2 (std::logic_error otherwise).
  ArchivingProblem(Bounds bounds, std::int64_t budget, std::size_t objective_count);

  std::size_t objective_count() const override { return archive_.objective_count(); }
  std::span<const double> last_batch_objectives() const override { return last_objectives_; }

  // The non-dominated admissible candidates of the run so far, by the first objective.
  const ParetoArchive& archive() const { return archive_; }
  // The candidates of the run that were not admissible (left out of the archive).
  std::int64_t inadmissible() const { return inadmissible_; }

 protected:
  // The objectives of every point, row by row (objectives[i * objective_count() + k]), each
  // finite, and admissible[i] != 0 for a point that may enter the archive.
  virtual void evaluate_objectives(std::span<const ParameterVector> points, std::span<double> objectives,
                                   std::span<char> admissible) = 0;

 private:
  void evaluate_batch(std::span<const ParameterVector> points, std::span<double> costs) final;
  void on_reset() final;

  ParetoArchive archive_;
  std::vector<double> last_objectives_;
  std::int64_t inadmissible_ = 0;
};

}  // namespace fopid
