#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <unistd.h>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "fopid/outputs/results.hpp"
#include "fopid/support/atomic_file.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/checkpoint.hpp"
#include "fopid/tuning/optimizer_registry.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/run_observer.hpp"
#include "fopid/tuning/tuning.hpp"

namespace fopid::cli {

namespace {

std::atomic<bool> stop_requested{false};

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec_a, ec_b;
  const auto canonical_a = std::filesystem::weakly_canonical(a, ec_a);
  const auto canonical_b = std::filesystem::weakly_canonical(b, ec_b);
  return ec_a || ec_b ? a == b : canonical_a == canonical_b;
}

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

// What `tune` watches its runs for: the progress line (unless --quiet), and Ctrl-C or SIGTERM
// as a stop request.
class TuneObserver final : public RunObserver {
 public:
  explicit TuneObserver(bool quiet) : quiet_(quiet) {}

  void run_started(const RunStart& start) override { optimizer_ = std::string(start.optimizer); }
  void batch_evaluated(const Progress& progress) override {
    if (!quiet_) line_.update(optimizer_, progress);
  }
  bool stop_requested() override { return fopid::cli::stop_requested.load(); }
  void finish() { line_.finish(); }

 private:
  bool quiet_;
  std::string optimizer_;
  ProgressLine line_;
};

}  // namespace

void add_tune_command(CLI::App& app, TuneCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "tune", "tune (Kp, Ki, Kd, a, b) by evolutionary search (the default command)");
  command.model.add_to(*sub);
  sub->add_option("--budget", command.budget, "evaluations per optimiser run (exactly)")
      ->check(whole_number_of<std::int64_t>())
      ->capture_default_str();
  sub->add_option("--optimizer", command.optimizer, "ea, crs2, isres, esch, or all")
      ->capture_default_str();
  sub->add_option("--seed", command.seed, "random seed of every optimiser")
      ->check(unsigned_whole_number())
      ->capture_default_str();
  sub->add_option("--threads", command.threads, "threads for the simulations (0: all cores)")
      ->check(whole_number_of<int>())
      ->capture_default_str();
  sub->add_option("--out", command.out_file, "result JSON file")
      ->check(not_empty())
      ->capture_default_str();
  sub->add_option("--markdown", command.markdown_file, "also write Table 1 as Markdown to this file")
      ->check(not_empty());
  sub->add_option("--bounds", command.bounds,
                  "change the box, e.g. Kp=0:30,a=0.5:1 (default: the paper's)")
      ->check(not_empty());
  sub->add_option("--checkpoint", command.checkpoint_file,
                  "save the job's state to this file after every EA generation (ea and all)")
      ->check(not_empty());
  sub->add_option("--resume", command.resume_file,
                  "go on from this checkpoint; the other flags must describe the same job")
      ->check(not_empty());
  sub->add_option("--initial", command.initial,
                  "initial gains: initial (the paper's 1,1,1,0.7,0.1), paper, Kp=..,.. or a JSON file")
      ->capture_default_str();
  sub->add_option("--population", command.population, "population size (0: the optimiser's default)")
      ->check(whole_number_of<int>())
      ->capture_default_str();
  sub->add_flag("--quiet", command.quiet, "no progress line on stderr");
  add_tune_output_flags(*sub, command);
}

int run_tune(const TuneCommand& command, const std::string& command_line) {
  TuneJob job;
  job.scenarios = command.model.scenarios();
  job.simulation = command.model.sim_options(job.scenarios);
  if (!command.bounds.empty()) job.bounds.apply_overrides(command.bounds, "--bounds");
  job.run.budget = command.budget;
  job.run.seed = command.seed;
  job.run.population = command.population;
  job.run.initial = parse_gains(command.initial, "--initial", paper_gains_names()).to_vector();
  job.optimizers = command.optimizer == "all" ? optimizer_names()
                                               : std::vector<std::string>{command.optimizer};
  job.threads = command.threads;  // 0: all cores
  job.checkpoint_file = command.checkpoint_file;
  Checkpoint resumed;
  if (!command.resume_file.empty()) {
    resumed = load_checkpoint(command.resume_file);
    job.resume_from = &resumed;
    job.resume_file = command.resume_file;
  }
  job.validate();
  if (job.resume_from != nullptr) check_checkpoint_fits(resumed, job, job.resume_file);
  // Fail on a bad --out before the long work, not after it.
  check_writable_file(command.out_file, "--out");
  if (!command.markdown_file.empty()) check_writable_file(command.markdown_file, "--markdown");
  if (!command.checkpoint_file.empty()) {
    if (same_file(command.checkpoint_file, command.out_file)) {
      throw InputError("--checkpoint = " + command.checkpoint_file + ": must differ from --out");
    }
    check_writable_file(command.checkpoint_file, "--checkpoint");
  }
  check_tune_outputs(command, job.scenarios);

  TuneObserver observer(command.quiet);
  job.observer = &observer;
  stop_requested.store(false);
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  const TuneOutcome outcome = run_tune_job(job);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  observer.finish();

  if (outcome.runs.empty()) {
    std::cerr << "fopid_tune: interrupted before any evaluation; nothing written\n";
    return 130;
  }
  const std::string table = table1_markdown(job, outcome);
  const nlohmann::json result = tune_result_json(job, outcome, command_line);
  write_file_atomically(command.out_file, result.dump(2) + "\n", "--out");
  if (!command.markdown_file.empty()) write_file_atomically(command.markdown_file, table, "--markdown");
  std::cout << table;
  if (!command.quiet) {
    for (const OptimizerRun& run : outcome.runs) std::cerr << run.result.brief_report() << "\n";
    std::cerr << "wrote " << command.out_file << "\n";
  }
  write_tune_outputs(command, job.scenarios, result);
  return outcome.interrupted ? 130 : 0;
}

}  // namespace fopid::cli
