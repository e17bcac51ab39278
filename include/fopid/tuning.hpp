#pragma once
// The main job: tune the gains with one or more optimisers on the same problem, and evaluate
// the paper's Table-1 rows beside the results.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "fopid/optimizer.hpp"
#include "fopid/scenario.hpp"
#include "fopid/simulate.hpp"

namespace fopid {

struct TuneJob {
  std::vector<Scenario> scenarios;
  SimOptions simulation;
  Bounds bounds = Bounds::paper();
  RunOptions run;                                // budget, seed, initial point, population
  std::vector<std::string> optimizers = {"ea"};  // each gets its own full budget
  int threads = 1;
  const std::atomic<bool>* stop_flag = nullptr;  // set (e.g. by SIGINT) to stop after a batch
  // Called after every batch of every run.
  std::function<void(const std::string& optimizer, const Progress&)> progress;

  // Throws InputError: bad bounds, options, names, or an initial point outside the bounds.
  void validate() const;
};

struct OptimizerRun {
  RunResult result;
  std::vector<SimResult> scenarios;  // per-scenario results of result.best_point
};

struct TuneOutcome {
  double initial_cost = 0.0;           // of job.run.initial
  std::vector<SimResult> paper_scenarios;  // the paper's Table-1 optimum on this problem
  double paper_cost = 0.0;
  std::vector<OptimizerRun> runs;      // in the order of job.optimizers (fewer if interrupted)
  std::size_t best_run = 0;            // index of the run with the lowest best cost
  bool interrupted = false;
};

// Runs every optimiser of the job on a fresh TuningProblem with the job's budget and seed.
TuneOutcome run_tune_job(const TuneJob& job);

}  // namespace fopid
