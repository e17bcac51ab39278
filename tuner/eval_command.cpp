#include <iostream>
#include <string>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "mpi_startup.hpp"
#include "fopid/tuning/eval_protocol.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace fopid::cli {

void add_eval_command(CLI::App& app, EvalCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "eval",
      "evaluate candidate gains given as JSON lines on stdin (a gains object, or an array of them "
      "for a batch); answer one JSON line per candidate, flushed after each input line");
  command.model.add_to(*sub);
  sub->add_option("--gains", command.gains,
                  "a result of tune, a gains file or a metrics file of simulate: evaluate the candidates with the "
                  "controller it records (law, operator, loop elements, limits, weights, uncertainty set); the "
                  "model flags given override its values")
      ->check(not_empty());
  sub->add_option("--threads", command.threads, "threads for the simulations (0: all cores)")
      ->check(whole_number_of<int>())
      ->capture_default_str();
  add_rank_timeout_flag(*sub, command.rank_timeout_s);
  command.robust.add_to(*sub, /*validation=*/false, /*draw_seed=*/false);
  command.robust.options.push_back(
      sub->add_option("--seed", command.seed, "seed of the training draws (with --uncertainty)")
          ->check(unsigned_whole_number())
          ->capture_default_str());
}

namespace {

// The robust objective: the flags', or the recorded one of --gains with every flag given in place
// of its value (one warning each).
// (A flag that overrides a recorded value adds its line to run.warnings.)
std::optional<RobustSettings> eval_robust(const EvalCommand& command, ModelRun& run, const std::string& source) {
  std::optional<RobustSettings> robust = command.robust.settings(run.uncertainty);
  if (!robust || !run.robust) return robust;
  const auto stands = [&](const char* flag) { return command.robust.options_given(flag) == nullptr; };
  const auto note = [&](const char* flag, const std::string& given, const std::string& recorded) {
    if (given != recorded) {
      run.warnings.push_back("fopid_tune: warning: " + std::string(flag) + " = " + given + " overrides " + recorded +
                             " recorded in " + source);
    }
  };
  if (stands("--samples")) {
    robust->samples = run.robust->samples;
  } else {
    note("--samples", std::to_string(robust->samples), std::to_string(run.robust->samples));
  }
  if (stands("--risk")) {
    robust->risk = run.robust->risk;
  } else {
    note("--risk", robust->risk.to_string(), run.robust->risk.to_string());
  }
  robust->validate();
  return robust;
}

std::uint64_t eval_seed(const EvalCommand& command, ModelRun& run, const std::string& source) {
  if (!run.robust) return command.seed;
  if (command.robust.options_given("--seed") == nullptr) return run.robust->draw_seed;
  if (command.seed != run.robust->draw_seed) {
    run.warnings.push_back("fopid_tune: warning: --seed = " + std::to_string(command.seed) + " overrides the draw seed " +
                           std::to_string(run.robust->draw_seed) + " recorded in " + source);
  }
  return command.seed;
}

}  // namespace

int run_eval(const EvalCommand& command) {
  const RecordedController recorded = command.gains.empty()
                                          ? RecordedController{}
                                          : read_recorded_controller(command.gains, "--gains", paper_gains_names());
  ModelRun run = command.model.run(recorded);
  const std::vector<Scenario>& scenarios = run.scenarios;
  const SimOptions& options = run.options;
  const std::optional<RobustSettings> robust = eval_robust(command, run, recorded.source);
  // Every batch, nominal or of draws, goes to the job's evaluator (MPI ranks under mpirun).
  BatchEvaluator* evaluator = job_evaluator(command.threads, command.rank_timeout_s);
  const std::uint64_t seed = eval_seed(command, run, recorded.source);
  EvalSession session = robust ? EvalSession(scenarios, options, command.threads, *robust, seed, evaluator)
                               : EvalSession(scenarios, options, command.threads, evaluator);
  print_warnings(run);
  std::string line;
  std::int64_t line_number = 0;
  while (std::getline(std::cin, line)) {
    ++line_number;
    for (const std::string& answer : session.answer(line, line_number)) std::cout << answer << '\n';
    std::cout.flush();
    if (!std::cout) return 1;  // the reader went away
  }
  return 0;
}

}  // namespace fopid::cli
