#pragma once
// The main job: tune the gains with one or more optimisers on the same problem, and evaluate
// the paper's Table-1 rows beside the results.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fopid/engine/batch_evaluator.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/deployability.hpp"
#include "fopid/tuning/optimizer.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/pareto_front.hpp"
#include "fopid/tuning/robust_settings.hpp"
#include "fopid/tuning/run_observer.hpp"
#include "fopid/tuning/stability_constraints.hpp"
#include "fopid/tuning/tracking_effort_problem.hpp"
#include "fopid/tuning/validation.hpp"

namespace fopid {

struct Checkpoint;  // checkpoint.hpp

struct TuneJob {
  std::vector<Scenario> scenarios;
  SimOptions simulation;
  Bounds bounds = paper_bounds();
  RunOptions run = paper_run_options();          // budget, seed, initial point, population
  std::vector<std::string> optimizers = {"ea"};  // each gets its own full budget
  int threads = 1;                               // 0: one per core (resolve_thread_count)
  // Stability constraints every optimiser respects (stability_constraints.hpp); none by default.
  StabilityConstraints constraints;
  // Runs the problem's batches (batch_evaluator.hpp; e.g. an MpiEvaluator over MPI ranks), not
  // owned; null: the problem's own OpenMP threads. The result does not depend on it.
  BatchEvaluator* evaluator = nullptr;
  // Watches every run of the job (run_observer.hpp): progress, and stop requests (e.g. Ctrl-C),
  // after which the job stops before its next batch; and a robust job's held-out validation
  // (validation_progress, a stop answered before its next chunk of draws). Not owned; may be null.
  RunObserver* observer = nullptr;
  // Called, on the job's thread, with a one-line warning about something that failed while the
  // job goes on: a checkpoint that could not be written (a full disk). May be empty.
  std::function<void(const std::string&)> warn;
  // Not empty: a checkpoint (checkpoint.hpp) is written to this file after every generation of
  // a resumable run (the EA's) and after every finished run. Not null: the job goes on from
  // this checkpoint, which check_checkpoint_fits must accept (`resume_file` names it in
  // messages). A job none of whose optimisers can resume can do neither (NLopt keeps its state
  // inside the library).
  std::string checkpoint_file;
  const Checkpoint* resume_from = nullptr;
  std::string resume_file;
  // Set: robust tuning (robust_settings.hpp) on the draws of draw_seed(); the costs of the runs,
  // of the initial point and of the paper's gains are then the robust objective, and after the
  // runs the paper's gains, the initial point, every run's optimum and `validate_gains` are
  // scored on robust->validation_draws held-out draws (none if 0 or if the job was interrupted;
  // a stop during the validation keeps the draws scored until then, and the job is interrupted).
  std::optional<RobustSettings> robust;
  // Robust jobs only. A set whose `controller` is another law than the job's is validated under
  // that law, on this process's threads (an MPI worker rebuilds batches of the job's law only).
  std::vector<LabelledGains> validate_gains;
  // The paper's gains are validated under this law (none: the job's), e.g. the paper's own law
  // beside an offset-point job (tune --deployable).
  std::optional<ControllerSettings> paper_controller;
  // Set: a multi-objective job (issue 13, item 5; tracking_effort_problem.hpp): its last
  // optimiser is multi-objective (nsga2) and minimises the tracking cost (simulation.criterion,
  // which must be objectives->criterion) and the control effort together. Single-objective
  // optimisers listed before it (e.g. ea,nsga2) run first on the same problem, minimising the
  // tracking cost alone, and the multi-objective run starts from the best point they found (its
  // RunOptions::initial): their search reaches the box's edges, where the tracking optimum lies,
  // which NSGA-II's operators seldom do. TuneOutcome::pareto holds the front of every candidate
  // of every run, its knee, and the objectives of the paper's gains and of `reference_gains`
  // beside it. Nominal only (no robust), and not checkpointed.
  std::optional<TrackingEffortObjectives> objectives;
  std::vector<LabelledGains> reference_gains;  // multi-objective jobs only
  // The thresholds of the deployability verdict (deployability.hpp) that every run's optimum
  // and, in a robust job, every validated gain set gets once the job is done (not when it was
  // interrupted: a search cut short is not judged).
  DeploymentThresholds deployment;

  // Throws InputError naming the field (TuneJob::bounds, RunOptions::budget, ...): bad bounds,
  // options, optimiser names or thread count, an initial point outside the bounds, a
  // checkpoint asked of a job that cannot resume, bad robust settings, an uncertainty set that
  // does not fit the scenarios, validate_gains without robust, objectives unless the last
  // optimiser is the one multi-objective one, with another criterion, with robust or with a checkpoint, or
  // reference_gains without objectives.
  void validate() const;
  // The seed of a robust job's training and validation draws: robust->draw_seed, else run.seed
  // (robust jobs only).
  std::uint64_t draw_seed() const { return robust->draw_seed_or(run.seed); }
};

struct OptimizerRun {
  RunResult result;
  std::vector<SimResult> scenarios;  // per-scenario results of result.best_point (nominal plant)
  ConstraintCheck constraints;       // of result.best_point, when the job has constraints
  std::optional<Deployability> deployability = std::nullopt;  // of result.best_point; none if interrupted
};

// A gain set beside a multi-objective job's front, with both objectives on the job's problem.
struct FrontReference {
  std::string label;  // "paper (Table 1)", or a --reference-gains file's name
  Gains gains;
  TrackingEffort values;
};

// What a multi-objective job found.
struct ParetoOutcome {
  // The runs' archives (archiving_problem.hpp) together: the non-dominated set of every converged
  // candidate the job evaluated, by increasing first objective; a point's `evaluation` counts
  // through the runs in their order (the second run's first candidate is the first run's
  // evaluations + 1). Empty if none converged.
  std::vector<ParetoPoint> front;
  std::optional<Knee> knee;  // of `front` (pareto_front.hpp); none for an empty front
  std::int64_t evaluated = 0;  // the candidates of all runs
  std::int64_t diverged = 0;   // of them, those left out of the archive
  std::vector<FrontReference> references;  // the paper's gains, then TuneJob::reference_gains
};

struct TuneOutcome {
  double initial_cost = 0.0;               // of job.run.start_point(job.bounds): the objective
  std::vector<SimResult> paper_scenarios;  // the paper's Table-1 optimum, nominal plant
  double paper_cost = 0.0;                 // the paper's gains' objective
  std::vector<OptimizerRun> runs;  // in the order of job.optimizers (fewer if interrupted)
  std::size_t best_run = 0;        // index of the run with the lowest best cost
  bool interrupted = false;
  int threads = 0;                 // the threads the job ran on (job.threads resolved)
  int ranks = 1;                   // the processes that evaluated its batches
  // Robust jobs: the held-out scores of the paper's gains ("paper (Table 1)"), the initial point
  // ("initial"), every run's optimum ("<optimizer> optimum") and job.validate_gains, in this order.
  std::vector<GainSetValidation> validation;
  std::int64_t validation_draws = 0;      // the draws scored (0: not validated)
  std::int64_t validation_requested = 0;  // N asked for: more than validation_draws if interrupted
  // The law each validated set ran under (validation's order), and its verdict with its held-out
  // score (none if the job was interrupted).
  std::vector<ControllerSettings> validation_controllers;
  std::vector<std::optional<Deployability>> validation_deployability;
  std::optional<ParetoOutcome> pareto;  // multi-objective jobs (TuneJob::objectives)
};

// The gain sets a robust job's validation scores, labelled, in the order of TuneOutcome::validation.
std::vector<LabelledGains> validation_gain_sets(const TuneJob& job, const TuneOutcome& outcome);

// Runs every optimiser of the job on a fresh TuningProblem with the job's budget and seed.
TuneOutcome run_tune_job(const TuneJob& job);

}  // namespace fopid
