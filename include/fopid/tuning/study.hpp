#pragma once
// An optimiser study: K seeds of every (optimiser, controller variant) on one problem, each run a
// plain tuning run, run several at a time on the threads. The statistics of the runs are
// study_statistics.hpp's; the study file is outputs/study_file.hpp's.
//
// Run (optimiser o, variant v, seed s) is exactly the run `tune --optimizer o --seed s` makes with
// the variant's --fix (same problem, same options, same seed): the same history and best point
// bit for bit. Seeds are seed_base, seed_base + 1, ..., seed_base + seeds - 1.
//
// A robust study (StudyJob::robust) runs every run on the robust objective of the same training
// draws, those of the draw seed D = robust->draw_seed, else seed_base, whatever the run's own
// seed: all runs minimise one objective, so that their costs, the best known cost and the ERT to
// its targets compare. Its run with seed s is `tune --uncertainty ... --seed s --draw-seed D`.
//
// Parallelism: runs are independent, so the job runs P = min(threads, runs) of them at once, each
// on its own TuningProblem with max(1, threads / P) threads for its batches (so about `threads`
// threads work in all). Across runs the parallelism is perfect (NLopt's one-point batches have
// only one work item per scenario; the EA's batches of 40 have 25); within a run, a batch's costs
// are the same bits for any thread count (tuning_problem.hpp), so every run, and the study, is
// the same whatever `threads` is.
//
// On a transfer-function plant (StudyJob::plant, docs/plants.md): every run tunes the
// PlantTuningProblem that `tune --plant` tunes (the same tasks, options, box, constraints and
// training draws), so run (o, s) is `tune --plant ... --optimizer o --seed s` bit for bit; a
// robust plant study's draws are those of its draw seed (PlantRobustSettings::draw_seed, which
// the command sets to --draw-seed, else the seed base), whatever the run's seed.
//
// Over MPI ranks (StudyJob::evaluator, an MpiEvaluator): each planned run is one work item, which
// rank 0 hands out through the evaluator's dynamic scheduler, and every rank runs one run on each
// of its threads (one thread a run); a run's result travels back whole (as a checkpoint's
// finished run: checkpoint.hpp), so the study is again the same, whatever the rank count. The
// other ranks build the same job from the command line and serve it (StudyWorkSource).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fopid/engine/batch_evaluator.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/fixed_parameters.hpp"
#include "fopid/tuning/optimizer.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/plant_problem.hpp"
#include "fopid/tuning/robust_settings.hpp"
#include "fopid/tuning/run_observer.hpp"
#include "fopid/tuning/study_statistics.hpp"

namespace fopid {

inline constexpr int kMaxStudySeeds = 100'000;  // StudyJob::seeds at most

// A controller structure of the FOPID family: a name and the parameters it holds fixed.
struct StudyVariant {
  std::string name;  // lower-case letters, digits and _
  FixedParameters fixed;
};

// The variants known by name alone: fopid (none fixed), pid (a=1,b=1), pd_b (Ki=0,a=1), pi_a
// (Kd=0,b=1).
const std::vector<StudyVariant>& named_variants();

// "NAME:FIXES;NAME:FIXES;..." (e.g. "pid:a=1,b=1;fopid:;pd_b:Ki=0,a=1"), where FIXES is the text
// of parse_fixed_parameters ("" fixes nothing), or NAME alone for one of named_variants(). Throws
// InputError prefixed by `where`: an empty list or item, a bad name, a name given twice, an
// unknown name without FIXES, bad FIXES.
std::vector<StudyVariant> parse_study_variants(const std::string& text, const std::string& where);

// What a study on a plant tunes: PlantTuningProblem's arguments but the box, budget and threads.
struct PlantStudy {
  std::vector<SisoScenario> scenarios;  // the plant's tasks, in the order run
  SisoOptions options;                  // the controller's form, criterion, error cap
  PlantConstraints constraints;
  std::optional<PlantRobustSettings> robust;  // its validation_draws are unused
  std::string fixed;                    // the --fix text already applied to StudyJob::bounds (for the file)
};

struct StudyJob {
  std::vector<Scenario> scenarios;  // the robot's (empty on a plant)
  SimOptions simulation;
  Bounds bounds = paper_bounds();
  RunOptions run = paper_run_options();  // budget, initial point, population; seed is unused
  FixedParameters fixed;                 // held in every run (with each variant's own fixes)
  std::vector<std::string> optimizers = {"ea"};
  std::vector<StudyVariant> variants;    // empty: the job's bounds alone, one variant
  std::uint64_t seed_base = 1;
  int seeds = 1;                         // K in [1, kMaxStudySeeds]
  int threads = 0;                       // 0: one per core
  // Set: every run tunes the robust objective (robust_settings.hpp) on the training draws of
  // draw_seed(); its validation_draws are unused (a study scores runs by their training cost).
  std::optional<RobustSettings> robust;
  // Set: the runs tune a plant's controller (scenarios, simulation and robust are unused; bounds
  // are in the form's names, its --fix applied; variants need the fopid form).
  std::optional<PlantStudy> plant;
  // Told stop_requested() (polled before every batch of every run, from several threads at once,
  // serialised by the job) and run_finished() after each run, also serialised (over ranks: for a
  // run of another rank, when its result arrives). Not owned; may be null.
  RunObserver* observer = nullptr;
  // Not null: the runs go through it, one item each (over MPI ranks); after a stop it hands out
  // no more runs, and the runs other ranks hold finish (they are kept). Null: this process's
  // threads, as above. Not owned.
  BatchEvaluator* evaluator = nullptr;

  // Throws InputError naming the field (StudyJob::seeds, StudyJob::optimizers, TuneJob::bounds,
  // RunOptions::..., --fix values outside the bounds, ...) before any work.
  void validate() const;
  // The number of runs: optimizers x max(1, variants) x seeds.
  std::int64_t run_count() const;
  // The seed of a robust study's training draws: robust->draw_seed, else seed_base (robust only).
  std::uint64_t draw_seed() const { return robust->draw_seed_or(seed_base); }

 private:
  void validate_plant_study() const;  // validate()'s checks of a plant study
};

// One planned run of the job.
struct StudyRunSpec {
  std::string optimizer;
  std::string variant;  // "" without variants
  std::string group;    // the name the statistics group it by (see study_group_name)
  std::uint64_t seed = 0;
  Bounds bounds;        // with the fixes applied
  RunOptions run;       // with the seed and the initial point's fixes
};

// The name under which a run is counted: the optimiser without variants, the variant with one
// optimiser, "variant/optimizer" otherwise.
std::string study_group_name(const StudyJob& job, const std::string& optimizer,
                             const std::string& variant);
// The runs in their order: optimiser, then variant, then seed.
std::vector<StudyRunSpec> plan_study(const StudyJob& job);

struct StudyRunOutcome {
  StudyRunSpec spec;
  RunResult result;
};

struct StudyOutcome {
  std::vector<StudyRunOutcome> runs;  // the finished runs, in plan_study's order
  std::int64_t planned_runs = 0;
  bool interrupted = false;           // a stop was requested: some runs are missing
  int threads = 0;                    // job.threads resolved
  int parallel_runs = 0;              // P above (over ranks: threads × ranks, at most the runs)
  int threads_per_run = 0;            // over ranks: 1
  int ranks = 1;                      // the processes that ran the runs
};

// Runs the study. A run that a stop cut short is left out (its statistics would count a shorter
// run), as are the runs not started. What Problem::evaluate throws passes through.
StudyOutcome run_study_job(const StudyJob& job);

// On an MPI worker: the runs of the study rank 0 hands out (the job as rank 0 built it from the
// same command line), each on one thread.
class StudyWorkSource final : public WorkSource {
 public:
  explicit StudyWorkSource(StudyJob job);
  // Throws std::invalid_argument unless `description` is this job's (its planned run count).
  std::unique_ptr<WorkBatch> rebuild(std::span<const double> description) const override;

 private:
  StudyJob job_;
  std::vector<StudyRunSpec> plan_;
};

// The runs as the statistics take them (StudyRun::optimizer = the group name).
std::vector<StudyRun> study_runs(const StudyOutcome& outcome);
// The reference of the rank-sum tests: the variant "fopid" (or the first variant) with one
// optimiser, otherwise the group of "ea" (of the "fopid" or first variant), otherwise the first
// group.
std::string study_reference(const StudyJob& job);

}  // namespace fopid
