#pragma once
// What makes a tuning job robust (issue 10, docs/model.md §7): the uncertainty set, how many training
// draws score each candidate, the risk measure over their costs, and how many held-out draws
// judge the results afterwards.
//
// One draw's cost is the criterion summed over the job's scenarios (in scenario order); a
// candidate's cost is `risk` of its M draw costs, in draw index order. Every candidate of a run
// is scored on the same M training draws (common random numbers): draw d of the training stream
// is DrawKey{D, training, d} (model/draw.hpp), the validation draws DrawKey{D, validation, d},
// so any thread, process or resumed run makes the same draws. D is the draw seed: `draw_seed`
// when set, else the job's own seed (a tune job's RunOptions::seed, so that a run's draws follow
// --seed as they always did; a study's seed_base, so that every run of a study optimises the
// same objective whatever its optimiser seed).
#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "fopid/model/uncertainty.hpp"
#include "fopid/sim/risk.hpp"

namespace fopid {

// The default of --samples: the benchmark (bench/README.md) and the held-out results
// (results/README.md) behind it.
inline constexpr std::int64_t kDefaultRobustSamples = 16;
inline constexpr std::int64_t kMaxRobustSamples = 100000;
inline constexpr std::int64_t kDefaultValidationDraws = 1000;
inline constexpr std::int64_t kMaxValidationDraws = 1000000;

// The default of --risk.
RiskMeasure default_robust_risk();

struct RobustSettings {
  UncertaintySet uncertainty;
  std::int64_t samples = kDefaultRobustSamples;            // M, in [1, kMaxRobustSamples]
  RiskMeasure risk = default_robust_risk();
  std::int64_t validation_draws = kDefaultValidationDraws;  // N, in [0, kMaxValidationDraws]
  std::optional<std::uint64_t> draw_seed;                   // D (any value); unset: the job's seed

  // D for a job whose own seed is `job_seed`.
  std::uint64_t draw_seed_or(std::uint64_t job_seed) const { return draw_seed.value_or(job_seed); }

  // Throws InputError naming the field, e.g. "RobustSettings::samples = 0: must be in [1, 100000]".
  void validate() const;
  // {uncertainty, samples, risk}: what fixes the objective besides the draw seed (checkpoints
  // compare it; the files that record it add "draw_seed" beside it).
  nlohmann::json objective_json() const;
};

}  // namespace fopid
