#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>
#include <unistd.h>

#include "commands.hpp"
#include "fopid/atomic_file.hpp"
#include "fopid/errors.hpp"
#include "fopid/optimizer.hpp"
#include "fopid/results.hpp"
#include "fopid/tuning.hpp"

namespace fopid::cli {

namespace {

std::atomic<bool> stop_requested{false};

extern "C" void request_stop(int /*signal*/) { stop_requested.store(true); }

// "evaluations done / budget, best cost, evaluations per second, time left", redrawn in place
// on a terminal at most 5 times a second, and once a second otherwise.
class ProgressLine {
 public:
  ProgressLine() : terminal_(::isatty(STDERR_FILENO) != 0) {}

  void update(const std::string& optimizer, const Progress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (optimizer != optimizer_) {
      finish();
      optimizer_ = optimizer;
      start_ = now;
      last_ = now - std::chrono::hours(1);
    }
    const bool done = p.evaluations == p.budget;
    if (!done && now - last_ < (terminal_ ? std::chrono::milliseconds(200) : std::chrono::seconds(1))) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(p.evaluations) / elapsed : 0.0;
    const double left = rate > 0 ? static_cast<double>(p.budget - p.evaluations) / rate : 0.0;
    char line[160];
    std::snprintf(line, sizeof line, "[%s] %lld/%lld evaluations  best %.6g  %.0f eval/s  %.1f s left",
                  optimizer.c_str(), static_cast<long long>(p.evaluations),
                  static_cast<long long>(p.budget), p.best_cost, rate, left);
    std::cerr << (terminal_ ? "\r" : "") << line << (terminal_ ? "" : "\n") << std::flush;
    drawn_ = true;
  }

  void finish() {
    if (terminal_ && drawn_) std::cerr << "\n";
    drawn_ = false;
  }

 private:
  bool terminal_;
  bool drawn_ = false;
  std::string optimizer_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace

void add_tune_command(CLI::App& app, TuneCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "tune", "tune (Kp, Ki, Kd, a, b) by evolutionary search (the default command)");
  command.model.add_to(*sub);
  sub->add_option("--budget", command.budget, "evaluations per optimiser run (exactly)")
      ->capture_default_str();
  sub->add_option("--optimizer", command.optimizer, "ea, crs2, isres, esch, or all")
      ->capture_default_str();
  sub->add_option("--seed", command.seed, "random seed of every optimiser")->capture_default_str();
  sub->add_option("--threads", command.threads, "threads for the simulations (0: all cores)")
      ->capture_default_str();
  sub->add_option("--out", command.out_file, "result JSON file")->capture_default_str();
  sub->add_option("--markdown", command.markdown_file, "also write Table 1 as Markdown to this file");
  sub->add_option("--bounds", command.bounds,
                  "change the box, e.g. Kp=0:30,a=0.5:1 (default: the paper's)");
  sub->add_option("--initial", command.initial,
                  "initial gains: initial (the paper's 1,1,1,0.7,0.1), paper, Kp=..,.. or a JSON file")
      ->capture_default_str();
  sub->add_option("--population", command.population, "population size (0: the optimiser's default)")
      ->capture_default_str();
  sub->add_flag("--quiet", command.quiet, "no progress line on stderr");
}

int run_tune(const TuneCommand& command, const std::string& command_line) {
  TuneJob job;
  job.scenarios = command.model.scenarios();
  job.simulation = command.model.sim_options(job.scenarios);
  if (!command.bounds.empty()) job.bounds.apply_overrides(command.bounds);
  job.run.budget = command.budget;
  job.run.seed = command.seed;
  job.run.population = command.population;
  job.run.initial = parse_gains(command.initial, "--initial").to_vector();
  job.optimizers = command.optimizer == "all" ? optimizer_names()
                                               : std::vector<std::string>{command.optimizer};
  if (command.threads < 0) {
    throw InputError("--threads = " + std::to_string(command.threads) + ": must be >= 0 (0: all cores)");
  }
  job.threads = command.threads > 0 ? command.threads
                                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  job.validate();
  // Fail on a bad --out before the long work, not after it.
  write_file_atomically(command.out_file + ".probe", "", "--out");
  std::remove((command.out_file + ".probe").c_str());
  if (!command.markdown_file.empty()) {
    write_file_atomically(command.markdown_file + ".probe", "", "--markdown");
    std::remove((command.markdown_file + ".probe").c_str());
  }

  ProgressLine progress;
  if (!command.quiet) {
    job.progress = [&](const std::string& name, const Progress& p) { progress.update(name, p); };
  }
  stop_requested.store(false);
  job.stop_flag = &stop_requested;
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  const TuneOutcome outcome = run_tune_job(job);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  progress.finish();

  if (outcome.runs.empty()) {
    std::cerr << "fopid_tune: interrupted before any evaluation; nothing written\n";
    return 130;
  }
  const std::string table = table1_markdown(job, outcome);
  write_file_atomically(command.out_file, tune_result_json(job, outcome, command_line).dump(2) + "\n");
  if (!command.markdown_file.empty()) write_file_atomically(command.markdown_file, table, "--markdown");
  std::cout << table;
  if (!command.quiet) {
    for (const OptimizerRun& run : outcome.runs) std::cerr << run.result.brief_report() << "\n";
    std::cerr << "wrote " << command.out_file << "\n";
  }
  return outcome.interrupted ? 130 : 0;
}

}  // namespace fopid::cli
