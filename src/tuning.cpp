#include "fopid/tuning.hpp"

#include "fopid/errors.hpp"
#include "fopid/tuning_problem.hpp"
#include "text.hpp"

namespace fopid {

void TuneJob::validate() const {
  bounds.validate("--bounds");
  run.validate();
  if (optimizers.empty()) throw InputError("--optimizer: no optimiser selected");
  for (const std::string& name : optimizers) make_optimizer(name);
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (run.initial[i] < bounds.lower[i] || run.initial[i] > bounds.upper[i]) {
      throw InputError("--initial " + std::string(kParameterNames[i]) + " = " +
                       format_double(run.initial[i]) + ": must lie inside the bounds [" +
                       format_double(bounds.lower[i]) + ", " + format_double(bounds.upper[i]) + "]");
    }
  }
}

namespace {

double total_cost(const std::vector<SimResult>& results) {
  double total = 0.0;
  for (const SimResult& r : results) total += r.cost;
  return total;
}

}  // namespace

TuneOutcome run_tune_job(const TuneJob& job) {
  job.validate();
  TuningProblem problem(job.scenarios, job.simulation, job.bounds, job.run.budget, job.threads);
  problem.set_stop_flag(job.stop_flag);
  TuneOutcome outcome;
  outcome.initial_cost = total_cost(problem.simulate_all(Gains::from_vector(job.run.initial)));
  outcome.paper_scenarios = problem.simulate_all(paper_optimal_gains());
  outcome.paper_cost = total_cost(outcome.paper_scenarios);
  for (const std::string& name : job.optimizers) {
    if (problem.stop_requested()) {
      outcome.interrupted = true;
      break;
    }
    problem.reset(job.run.budget);
    if (job.progress) {
      problem.set_observer([&](const Progress& p) { job.progress(name, p); });
    }
    OptimizerRun run;
    run.result = make_optimizer(name)->run(problem, job.run);
    run.scenarios = problem.simulate_all(Gains::from_vector(run.result.best_point));
    outcome.interrupted = outcome.interrupted || run.result.stop_reason == "interrupted";
    outcome.runs.push_back(std::move(run));
  }
  for (std::size_t i = 1; i < outcome.runs.size(); ++i) {
    if (outcome.runs[i].result.best_cost < outcome.runs[outcome.best_run].result.best_cost) {
      outcome.best_run = i;
    }
  }
  return outcome;
}

}  // namespace fopid
