#include <iostream>
#include <string>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "mpi_startup.hpp"
#include "program.hpp"
#include "fopid/tuning/eval_protocol.hpp"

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
      "for a batch); answer one JSON line per candidate, flushed after each input line");
  command.model.add_to(*sub);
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

int run_eval(const EvalCommand& command) {
  const std::vector<Scenario> scenarios = command.model.scenarios();
  const SimOptions options = command.model.sim_options(scenarios);
  const std::optional<RobustSettings> robust = command.robust.settings(command.model.uncertainty_set(scenarios));
  // Every batch, nominal or of draws, goes to the job's evaluator (MPI ranks under mpirun).
  BatchEvaluator* evaluator = job_evaluator(command.threads, command.rank_timeout_s);
  EvalSession session = robust ? EvalSession(scenarios, options, command.threads, *robust, command.seed, evaluator)
                               : EvalSession(scenarios, options, command.threads, evaluator);
  if (checks_only()) return 0;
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

}  // namespace fopid::cli
