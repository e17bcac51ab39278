#include <iostream>
#include <string>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "mpi_startup.hpp"
#include "program.hpp"
#include "fopid/tuning/eval_protocol.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace fopid::cli {

namespace {

// The next line of `in` without its newline, of at most kMaxEvalLineBytes + 1 bytes: the rest of a
// longer line is read and dropped (EvalSession answers it with an error), so that no line can
// take the memory. False at the end of the input (a last line without a newline counts).
bool read_line(std::istream& in, std::string& line) {
  line.clear();
  std::streambuf& buffer = *in.rdbuf();
  bool any = false;
  for (int c = buffer.sbumpc(); c != std::char_traits<char>::eof(); c = buffer.sbumpc()) {
    any = true;
    if (c == '\n') return true;
    if (line.size() <= kMaxEvalLineBytes) line.push_back(static_cast<char>(c));
  }
  return any;
}

}  // namespace

void add_eval_command(CLI::App& app, EvalCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "eval",
      "evaluate candidate gains given as JSON lines on stdin (a gains object, or an array of them "
      "for a batch); answer one JSON line per candidate, flushed after each input line; with --plant, a plant "
      "controller's gains in its form's names");
  command.model.add_to(*sub);
  command.plant.add_to(*sub);
  sub->add_option("--gains", command.gains,
                  "a result of tune, a gains file or a metrics file of simulate: evaluate the candidates with the "
                  "controller it records (law, operator, loop elements, limits, weights, uncertainty set); the "
                  "model flags given override its values")
      ->check(not_empty());
  sub->add_option("--threads", command.threads, "threads for the simulations (0: all cores)")
      ->check(whole_number_of<int>(threads_rule()))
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

// The JSON lines of stdin answered by `session` on stdout, each line flushed.
template <typename Session>
int answer_lines(Session& session) {
  std::string line;
  std::int64_t line_number = 0;
  while (read_line(std::cin, line)) {
    ++line_number;
    for (const std::string& answer : session.answer(line, line_number)) std::cout << answer << '\n';
    std::cout.flush();
    if (!std::cout) return 1;  // the reader went away
  }
  return 0;
}

int run_eval(const EvalCommand& command) {
  std::vector<std::string> robot_only = robot_model_flags();
  robot_only.insert(robot_only.end(), {"--gains", "--samples", "--risk", "--seed"});
  command.plant.check_mode(command.model, robot_only);
  if (command.plant.given()) {
    // The batches go to the job's evaluator (MPI ranks under mpirun), as the robot's.
    PlantEvalSession session(command.plant.scenarios(), command.plant.options(command.model), command.threads,
                             job_evaluator(command.threads, command.rank_timeout_s));
    if (checks_only()) return 0;
    return answer_lines(session);
  }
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
  if (checks_only()) return 0;
  return answer_lines(session);
}

}  // namespace fopid::cli
