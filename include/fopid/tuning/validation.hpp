#pragma once
// Held-out validation of robust tuning (issue 10, item 3): gain sets scored on N fresh draws of
// the validation stream, DrawKey{seed, validation, 0 … N − 1}, which the search never saw (the
// training stream is another word of every key: model/draw.hpp).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fopid/control/gains.hpp"
#include "fopid/sim/risk.hpp"
#include "fopid/tuning/tuning_problem.hpp"

namespace fopid {

struct LabelledGains {
  std::string label;  // e.g. "paper (Table 1)", "ea optimum", a file's name
  Gains gains;
  // The control law the gains are for; none: the job's. A tune job validates gain sets of
  // another law on a problem of that law (run_tune_job).
  std::optional<ControllerSettings> controller = std::nullopt;
};

struct GainSetValidation {
  std::string label;
  Gains gains;
  CostSummary summary;             // of the N draw costs
  double diverged_fraction = 0.0;  // draws on which some scenario diverged / N
  std::vector<double> costs;       // draw d's cost (summed over the scenarios), d = 0 … N − 1
  std::vector<char> diverged;      // whether some scenario diverged on draw d
  std::size_t worst_draw = 0;      // the index of the highest cost (the first, for ties)
};

// Scores every gain set on draws 0 … draws − 1 of the validation stream of `problem`'s
// uncertainty set under `seed`, with `problem`'s scenarios, options and evaluator (its threads,
// or MPI ranks; uncounted). The draws are made in chunks (a batch each), so memory stays
// bounded for any N; the numbers do not depend on the chunking, the thread or the rank count.
// draws >= 1, and problem.uncertainty() set.
std::vector<GainSetValidation> validate_gain_sets(const TuningProblem& problem, std::uint64_t seed,
                                                  std::size_t draws,
                                                  const std::vector<LabelledGains>& gain_sets);

}  // namespace fopid
