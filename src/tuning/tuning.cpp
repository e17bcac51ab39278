#include "fopid/tuning/tuning.hpp"

#include <algorithm>
#include <memory>
#include <optional>

#include "fopid/support/errors.hpp"
#include "fopid/tuning/checkpoint.hpp"
#include "fopid/tuning/checkpoint_writer.hpp"
#include "fopid/tuning/optimizer_registry.hpp"
#include "fopid/tuning/tuning_problem.hpp"
#include "support/text.hpp"

namespace fopid {

void TuneJob::validate() const {
  bounds.validate("TuneJob::bounds");
  run.validate();
  if (optimizers.empty()) throw InputError("TuneJob::optimizers: empty (no optimiser to run)");
  std::string names;
  const std::vector<std::unique_ptr<Optimizer>> made = make_optimizers(optimizers, "TuneJob::optimizers");
  for (std::size_t i = 0; i < optimizers.size(); ++i) {
    made[i]->check_options(run, bounds);
    names += (names.empty() ? "" : ",") + optimizers[i];
  }
  if (run.initial) {
    for (std::size_t i = 0; i < kParameterCount; ++i) {
      const double value = (*run.initial)[i];
      if (value < bounds.lower[i] || value > bounds.upper[i]) {
        throw InputError("RunOptions::initial " + std::string(kParameterNames[i]) + " = " +
                         format_double(value) + ": must lie inside the bounds [" +
                         format_double(bounds.lower[i]) + ", " + format_double(bounds.upper[i]) +
                         "]");
      }
    }
  }
  if (objectives) {
    const std::string named = "TuneJob::objectives = " + objectives->to_string();
    for (std::size_t i = 0; i < optimizers.size(); ++i) {
      const bool last = i + 1 == optimizers.size();
      if (made[i]->multi_objective() != last) {
        throw InputError(named + " with TuneJob::optimizers " + names +
                         ": needs one multi-objective optimiser (nsga2), last; single-objective ones "
                         "before it (e.g. ea,nsga2) seed it with their best tracking");
      }
    }
    if (objectives->criterion != simulation.criterion) {
      throw InputError(named + ": its tracking objective must be the job's criterion (SimOptions::criterion = " +
                       std::string(to_string(simulation.criterion)) + ")");
    }
    if (robust) {
      throw InputError(named + " with TuneJob::robust: the front is of the nominal robot (robust tuning has one "
                       "objective, a risk over draws)");
    }
    if (!checkpoint_file.empty() || resume_from != nullptr) {
      throw InputError(std::string(resume_from != nullptr ? "TuneJob::resume_from" : "TuneJob::checkpoint_file") +
                       " with " + named + ": a multi-objective run (" + names +
                       ") cannot be checkpointed or resumed (pagmo's adapted state is not in the checkpoint)");
    }
  } else if (!reference_gains.empty()) {
    throw InputError("TuneJob::reference_gains = " + reference_gains.front().label +
                     ": only used with TuneJob::objectives (it places gains beside the Pareto front)");
  }
  resolve_thread_count(threads, "TuneJob::threads");
  constraints.validate(scenarios);
  deployment.validate();
  if (robust) {
    robust->validate();
    robust->uncertainty.check_for_run(scenarios);
  } else if (!validate_gains.empty()) {
    throw InputError("TuneJob::validate_gains = " + validate_gains.front().label +
                     ": held-out validation needs an uncertainty set (TuneJob::robust)");
  }
  if (!checkpoint_file.empty() || resume_from != nullptr) check_checkpointable(optimizers, resume_from != nullptr);
}

namespace {

TuningProblem make_problem(const TuneJob& job) {
  if (job.robust) {
    return TuningProblem(job.scenarios, job.simulation, job.bounds, job.run.budget, job.threads, *job.robust,
                         job.draw_seed(), job.evaluator);
  }
  return TuningProblem(job.scenarios, job.simulation, job.bounds, job.run.budget, job.threads, job.evaluator);
}

// The first of the runs with the least best cost; 0 for none.
std::size_t best_run_of(const std::vector<OptimizerRun>& runs) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < runs.size(); ++i) {
    if (runs[i].result.best_cost < runs[best].result.best_cost) best = i;
  }
  return best;
}

// The archives of a multi-objective job's runs together (each run's problem is reset, and its
// archive with it, before the next run).
class JobArchive {
 public:
  explicit JobArchive(std::size_t objective_count) : archive_(objective_count) {}

  // Adds the archive of the run `problem` has just done.
  void add_run(const TrackingEffortProblem& problem) {
    for (ParetoPoint p : problem.archive().points()) {
      p.evaluation += evaluated_;
      archive_.add(p);
    }
    evaluated_ += problem.evaluations();
    diverged_ += problem.inadmissible();
  }

  const ParetoArchive& archive() const { return archive_; }
  std::int64_t evaluated() const { return evaluated_; }
  std::int64_t diverged() const { return diverged_; }

 private:
  ParetoArchive archive_;
  std::int64_t evaluated_ = 0;
  std::int64_t diverged_ = 0;
};

ParetoOutcome pareto_outcome(const TuneJob& job, const TuningProblem& simulator, const JobArchive& archive) {
  ParetoOutcome out;
  out.front = archive.archive().points();
  if (!out.front.empty()) out.knee = knee_of(out.front);
  out.evaluated = archive.evaluated();
  out.diverged = archive.diverged();
  std::vector<LabelledGains> sets = {{"paper (Table 1)", paper_optimal_gains()}};
  sets.insert(sets.end(), job.reference_gains.begin(), job.reference_gains.end());
  std::vector<Gains> gains;
  for (const LabelledGains& set : sets) gains.push_back(set.gains);
  const std::vector<TrackingEffort> values = tracking_effort(simulator, gains);
  for (std::size_t i = 0; i < sets.size(); ++i) out.references.push_back({sets[i].label, sets[i].gains, values[i]});
  return out;
}

// Every set of validation_gain_sets scored on the validation draws, each under its own law: the
// job's on the job's problem (its evaluator: threads or MPI ranks), another on a problem of that
// law on this process's threads.
void validate(const TuneJob& job, const TuningProblem& problem, TuneOutcome& outcome) {
  const std::vector<LabelledGains> sets = validation_gain_sets(job, outcome);
  const std::size_t draws = static_cast<std::size_t>(job.robust->validation_draws);
  outcome.validation.resize(sets.size());
  outcome.validation_controllers.resize(sets.size());
  std::vector<ControllerSettings> laws;  // in the order of their first set
  for (const LabelledGains& set : sets) {
    const ControllerSettings law = set.controller.value_or(job.simulation.controller);
    if (std::find(laws.begin(), laws.end(), law) == laws.end()) laws.push_back(law);
  }
  std::size_t scored_draws = draws;  // the fewest any law's sets were scored on
  for (const ControllerSettings& law : laws) {
    std::vector<std::size_t> indices;
    std::vector<LabelledGains> subset;
    for (std::size_t i = 0; i < sets.size(); ++i) {
      if (sets[i].controller.value_or(job.simulation.controller) != law) continue;
      indices.push_back(i);
      subset.push_back(sets[i]);
    }
    std::size_t law_scored = 0;
    const ValidationProgress progress = [&](std::size_t done, std::size_t total) {
      law_scored = done;
      if (job.observer == nullptr) return true;
      job.observer->validation_progress(done, total);
      return done == total || !job.observer->stop_requested();
    };
    std::vector<GainSetValidation> scored;
    if (law == job.simulation.controller) {
      scored = validate_gain_sets(problem, job.draw_seed(), draws, subset, progress);
    } else {
      SimOptions options = job.simulation;
      options.controller = law;
      const TuningProblem other(job.scenarios, options, job.threads, job.robust->uncertainty);
      scored = validate_gain_sets(other, job.draw_seed(), draws, subset, progress);
    }
    scored_draws = std::min(scored_draws, law_scored);
    for (std::size_t k = 0; k < indices.size(); ++k) {
      outcome.validation[indices[k]] = std::move(scored[k]);
      outcome.validation_controllers[indices[k]] = law;
    }
  }
  outcome.validation_requested = job.robust->validation_draws;
  outcome.validation_draws = static_cast<std::int64_t>(scored_draws);
  outcome.interrupted = scored_draws < draws;
  // A stop keeps the draws scored until then when every set has the same ones (one law); sets
  // under two laws stopped at different draws are not comparable, and none is kept.
  if (scored_draws == 0 || (outcome.interrupted && laws.size() > 1)) {
    outcome.validation.clear();
    outcome.validation_controllers.clear();
    outcome.validation_draws = 0;
  }
}

// The verdicts (deployability.hpp): every run's optimum in the job's box, with its held-out score
// in a validated robust job (the best run's first), and every other validated set under its law.
// A stop request (Ctrl-C) between two verdicts leaves the rest unjudged and the job interrupted, so
// that it is answered within a verdict's time (its probes: a fraction of a second).
void judge(const TuneJob& job, int threads, TuneOutcome& outcome) {
  const auto stop = [&] {
    if (job.observer == nullptr || !job.observer->stop_requested()) return false;
    outcome.interrupted = true;
    return true;
  };
  const auto held_out = [&](std::size_t index) -> std::optional<HeldOutScore> {
    if (index >= outcome.validation.size()) return std::nullopt;
    const GainSetValidation& v = outcome.validation[index];
    return HeldOutScore{outcome.validation_draws, v.summary.worst, v.diverged_fraction};
  };
  const std::optional<UncertaintySet> uncertainty =
      job.robust ? std::optional<UncertaintySet>(job.robust->uncertainty) : std::nullopt;
  constexpr std::size_t kFirstRunSet = 2;  // validation_gain_sets: the paper's, the initial point, the runs
  std::vector<std::size_t> order = {outcome.best_run};
  for (std::size_t i = 0; i < outcome.runs.size(); ++i) {
    if (i != outcome.best_run) order.push_back(i);
  }
  outcome.validation_deployability.assign(outcome.validation.size(), std::nullopt);
  for (const std::size_t i : order) {
    if (stop()) return;
    OptimizerRun& run = outcome.runs[i];
    const DeploymentCase judged{job.scenarios, job.simulation, Gains::from_vector(run.result.best_point),
                                job.bounds, uncertainty, held_out(kFirstRunSet + i)};
    run.deployability = judge_deployability(judged, job.deployment, threads);
  }
  for (std::size_t j = 0; j < outcome.validation.size(); ++j) {
    if (j >= kFirstRunSet && j < kFirstRunSet + outcome.runs.size()) {
      outcome.validation_deployability[j] = outcome.runs[j - kFirstRunSet].deployability;
      continue;
    }
    if (stop()) return;
    SimOptions options = job.simulation;
    options.controller = outcome.validation_controllers[j];
    const DeploymentCase judged{job.scenarios, options, outcome.validation[j].gains, std::nullopt, uncertainty,
                                held_out(j)};
    outcome.validation_deployability[j] = judge_deployability(judged, job.deployment, threads);
  }
}

}  // namespace

std::vector<LabelledGains> validation_gain_sets(const TuneJob& job, const TuneOutcome& outcome) {
  std::vector<LabelledGains> sets = {{"paper (Table 1)", paper_optimal_gains(), job.paper_controller},
                                     {"initial", Gains::from_vector(job.run.start_point(job.bounds))}};
  for (const OptimizerRun& run : outcome.runs) {
    sets.push_back({run.result.optimizer + " optimum", Gains::from_vector(run.result.best_point)});
  }
  sets.insert(sets.end(), job.validate_gains.begin(), job.validate_gains.end());
  return sets;
}

TuneOutcome run_tune_job(const TuneJob& job) {
  job.validate();
  if (job.resume_from != nullptr) check_checkpoint_fits(*job.resume_from, job, job.resume_file);
  TuningProblem problem = make_problem(job);
  if (job.constraints.any()) problem.set_constraints(job.constraints);
  // A multi-objective job searches the tracking-effort problem, which simulates through `problem`.
  std::optional<TrackingEffortProblem> multi;
  std::optional<JobArchive> job_archive;
  if (job.objectives) {
    multi.emplace(problem, job.run.budget);
    job_archive.emplace(multi->objective_count());
  }
  Problem& searched = multi ? static_cast<Problem&>(*multi) : problem;
  TuneOutcome outcome;
  outcome.threads = problem.threads();
  outcome.ranks = problem.ranks();
  outcome.initial_cost = problem.objective(Gains::from_vector(job.run.start_point(job.bounds)));
  outcome.paper_scenarios = problem.simulate_all(paper_optimal_gains());
  outcome.paper_cost = problem.objective(paper_optimal_gains());

  std::vector<RunResult> completed;
  if (job.resume_from != nullptr) completed = job.resume_from->completed;
  for (RunResult& result : completed) {
    // A checkpoint of schema /1 does not record the population: the job's options fix it.
    if (result.population == 0) {
      result.population = make_optimizer(result.optimizer)->population(job.run, job.bounds);
    }
    const Gains best = Gains::from_vector(result.best_point);
    outcome.runs.push_back({result, problem.simulate_all(best), problem.check(best)});
  }
  // Checkpointing is one more observer of the runs, beside the caller's.
  std::optional<CheckpointWriter> checkpoints;
  if (!job.checkpoint_file.empty()) {
    checkpoints.emplace(job.checkpoint_file, job_identity_json(job), completed, job.warn);
  }
  ObserverList observers{job.observer, checkpoints ? &*checkpoints : nullptr};

  for (std::size_t index = completed.size(); index < job.optimizers.size(); ++index) {
    if (observers.stop_requested()) {
      outcome.interrupted = true;
      break;
    }
    searched.reset(job.run.budget);
    const std::unique_ptr<Optimizer> optimizer = make_optimizer(job.optimizers[index]);
    const bool resumes = index == completed.size() && job.resume_from != nullptr &&
                         job.resume_from->current.has_value();
    OptimizerRun run;
    if (resumes) {
      const EaCheckpoint& saved = *job.resume_from->current;
      run.result = optimizer->resume(searched, job.run, saved.state,
                                     {saved.problem, saved.generations, saved.wall_seconds},
                                     &observers);
    } else if (multi && optimizer->multi_objective() && !outcome.runs.empty()) {
      // After single-objective runs: start from the best tracking they found.
      RunOptions seeded = job.run;
      seeded.initial = outcome.runs[best_run_of(outcome.runs)].result.best_point;
      run.result = optimizer->run(searched, seeded, &observers);
    } else {
      run.result = optimizer->run(searched, job.run, &observers);
    }
    if (job_archive) job_archive->add_run(*multi);
    run.scenarios = problem.simulate_all(Gains::from_vector(run.result.best_point));
    run.constraints = problem.check(Gains::from_vector(run.result.best_point));
    outcome.interrupted = outcome.interrupted || run.result.stop_reason == StopReason::interrupted;
    outcome.runs.push_back(std::move(run));
  }
  outcome.best_run = best_run_of(outcome.runs);
  if (multi) outcome.pareto = pareto_outcome(job, problem, *job_archive);
  if (job.robust && job.robust->validation_draws > 0 && !outcome.interrupted) validate(job, problem, outcome);
  if (!outcome.interrupted && !outcome.runs.empty()) judge(job, problem.threads(), outcome);
  return outcome;
}

}  // namespace fopid
