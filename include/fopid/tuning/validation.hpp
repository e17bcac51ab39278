#pragma once
// Held-out validation of robust tuning (issue 10, item 3): gain sets scored on N fresh draws of
// the validation stream, DrawKey{seed, validation, 0 … N − 1}, which the search never saw (the
// training stream is another word of every key: model/draw.hpp).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fopid/control/gains.hpp"
#include "fopid/sim/risk.hpp"
#include "fopid/tuning/tuning_problem.hpp"

namespace fopid {

struct LabelledGains {
  std::string label;  // e.g. "paper (Table 1)", "ea optimum", a file's name
  Gains gains;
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

// Called before each chunk of draws and after the last with the draws scored so far and the
// draws asked for; false stops the validation there (Ctrl-C). Also how progress is shown.
using ValidationProgress = std::function<bool(std::size_t done, std::size_t total)>;

// Draws per chunk (a batch each): their noise tables (3 values a sample and scenario) stay in
// the megabytes, and a stop is answered after at most one chunk.
inline constexpr std::size_t kValidationChunkDraws = 128;

// Scores every gain set on draws 0 … draws − 1 of the validation stream of `problem`'s
// uncertainty set under `seed`, with `problem`'s scenarios, options and evaluator (its threads,
// or MPI ranks; uncounted). The draws are made in chunks of kValidationChunkDraws, so memory
// stays bounded for any N; the numbers do not depend on the chunking, the thread or the rank
// count. draws >= 1, and problem.uncertainty() set. If `progress` stops it, every gain set holds
// the draws scored until then (costs.size() < draws; the summary is of those, and zero if there
// are none), the same numbers as the first draws of a whole validation.
std::vector<GainSetValidation> validate_gain_sets(const TuningProblem& problem, std::uint64_t seed,
                                                  std::size_t draws,
                                                  const std::vector<LabelledGains>& gain_sets,
                                                  const ValidationProgress& progress = {});

}  // namespace fopid
