#include "mpi_startup.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <optional>
#include <unistd.h>

#include "flag_checks.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/plant_problem.hpp"
#include "fopid/tuning/study.hpp"
#include "fopid/tuning/tuning_problem.hpp"

#if FOPID_HAVE_MPI
#include <mpi.h>

#include "fopid/engine/mpi_evaluator.hpp"
#endif

namespace fopid::cli {

namespace {

// Whether an MPI launcher started this process: OpenMPI's mpirun sets OMPI_COMM_WORLD_SIZE,
// PMIx launchers (srun --mpi=pmix) PMIX_RANK, the older PMI ones PMI_RANK.
bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

bool under_mpi = false;
// Set once rank 0 has said why the job ends (the SIGTERM line, or the lost rank's line before
// MPI_Abort, after which mpirun's SIGTERM needs no line of its own).
volatile std::sig_atomic_t stop_said = 0;
#if FOPID_HAVE_MPI
std::unique_ptr<MpiEvaluator> rank0_evaluator;
#endif

}  // namespace

MpiStartup::MpiStartup([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
#if FOPID_HAVE_MPI
  if (!launched_by_mpi()) return;
  // Only the main thread calls MPI; the OpenMP threads compute.
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  initialized_ = true;
  under_mpi = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks_);
  if (rank_ > 0) {
    // mpirun turns Ctrl-C into SIGTERM to every rank: rank 0 stops after its batch and writes
    // the interrupted result, for which the workers must still answer that batch.
    std::signal(SIGINT, SIG_IGN);
    std::signal(SIGTERM, SIG_IGN);
    std::signal(SIGUSR1, SIG_IGN);  // `kill -USR1 <mpirun>`: rank 0 stops the job
  }
#endif
}

MpiStartup::~MpiStartup() {
#if FOPID_HAVE_MPI
  if (!initialized_) return;
  rank0_evaluator.reset();
  MPI_Finalize();
#endif
}

int MpiStartup::run_worker([[maybe_unused]] const CLI::App& app,
                           [[maybe_unused]] const TuneCommand& tune,
                           [[maybe_unused]] const EvalCommand& eval,
                           [[maybe_unused]] const SimulateCommand& simulate,
                           [[maybe_unused]] const StudyCommand& study,
                           [[maybe_unused]] const std::string& parse_error) {
#if FOPID_HAVE_MPI
  // What this rank evaluates: the problem of the command, built as rank 0 builds it, with the
  // command's uncertainty set if it has one (the batches name their draws by their keys, and
  // this rank makes them again). Rank 0 checks the same flags and reports what is wrong; this
  // rank only says that it cannot serve. A study's ranks run whole runs instead (study.hpp).
  std::unique_ptr<WorkSource> source;
  int threads = 1;
  std::string setup_error = parse_error;
  if (setup_error.empty()) {
    try {
      const ModelFlags* model = nullptr;
      std::string gains;  // --gains of eval and simulate: the controller they restore
      // A transfer-function plant (--plant): tune and eval build the plant's problem, whose batches
      // rank 0 sends; rank 0 runs a plant's simulate, plot, analyze and export alone, as the robot's.
      const std::vector<CLI::App*> parsed = app.get_subcommands();
      const CLI::App* command = parsed.empty() ? nullptr : parsed.front();
      const CLI::Option* plant_flag = command == nullptr ? nullptr : command->get_option_no_throw("--plant");
      const bool on_plant = plant_flag != nullptr && plant_flag->count() > 0 && !app.got_subcommand("study");
      if (on_plant && app.got_subcommand("eval")) {
        auto problem = std::make_unique<PlantTuningProblem>(
            eval.plant.scenarios(), eval.plant.options(eval.model), Bounds{}, 0,
            resolve_thread_count(eval.threads, "--threads"), PlantConstraints{});
        threads = problem->threads();
        source = std::move(problem);
      } else if (on_plant && app.got_subcommand("tune")) {
        auto problem = plant_tune_problem(tune, nullptr);
        threads = problem->threads();
        source = std::move(problem);
      } else if (on_plant) {
        threads = 1;  // this rank waits for the end
      } else if (app.got_subcommand("eval")) {
        model = &eval.model;
        gains = eval.gains;
        threads = eval.threads;
      } else if (app.got_subcommand("simulate")) {
        // Only simulate with draws (--uncertainty, or a robust tuning's --gains) has batches; one
        // nominal run has none.
        model = &simulate.model;
        gains = simulate.gains;
        threads = simulate.threads;
      } else if (app.got_subcommand("study")) {
        threads = resolve_thread_count(study.threads, "--threads");
        source = std::make_unique<StudyWorkSource>(study_job(study));
      } else if (!app.got_subcommand("plot") && !app.got_subcommand("report")) {
        model = &tune.model;
        threads = tune.threads;
      }
      const ModelRun run =
          model == nullptr ? ModelRun{}
          : gains.empty()  ? model->run(RecordedController{})
                           : model->run(read_recorded_controller(gains, "--gains", paper_gains_names()));
      if (model == &simulate.model && !run.uncertainty) model = nullptr;
      if (model != nullptr) {
        const std::vector<Scenario>& scenarios = run.scenarios;
        const SimOptions& options = run.options;
        const std::optional<UncertaintySet>& set = run.uncertainty;
        auto problem = set ? std::make_unique<TuningProblem>(scenarios, options, threads, *set)
                           : std::make_unique<TuningProblem>(scenarios, options, Bounds{}, 0, threads);
        threads = problem->threads();
        source = std::move(problem);
      } else if (source == nullptr) {
        threads = 1;  // a command with no batches over ranks: this rank waits for the end
      }
    } catch (const std::exception& e) {
      setup_error = e.what();
    }
  }
  return serve_mpi_batches(source.get(), threads, setup_error);
#else
  return 0;
#endif
}

void MpiStartup::finish([[maybe_unused]] int status) {
#if FOPID_HAVE_MPI
  if (!initialized_ || rank_ > 0 || finished_) return;
  finished_ = true;
  end_mpi_workers(status);
#endif
}

void MpiStartup::abort(int status) {
  stop_said = 1;
#if FOPID_HAVE_MPI
  if (initialized_) MPI_Abort(MPI_COMM_WORLD, status);
#endif
  std::exit(status);
}

BatchEvaluator* job_evaluator([[maybe_unused]] int threads, double rank_timeout_s) {
  // Checked in a single process too: a command that is wrong under mpirun is wrong without it.
  if (!(rank_timeout_s > 0.0)) {
    char value[32];
    std::snprintf(value, sizeof value, "%g", rank_timeout_s);
    throw InputError("MpiEvaluator::answer_timeout_s = " + std::string(value) +
                     ": must be a number of seconds > 0");
  }
#if FOPID_HAVE_MPI
  if (!under_mpi) return nullptr;
  if (!rank0_evaluator) rank0_evaluator = std::make_unique<MpiEvaluator>(threads, rank_timeout_s);
  return rank0_evaluator.get();
#else
  return nullptr;
#endif
}

bool running_under_mpi() { return under_mpi; }

void note_stop_signal(int signal_number) {
  if (!under_mpi || signal_number != SIGTERM || stop_said != 0) return;
  stop_said = 1;
  static const char line[] =
      "fopid_tune: SIGTERM from mpirun (a rank ended, or Ctrl-C to mpirun): stopping; the last "
      "checkpoint stays\n";
  [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, line, sizeof line - 1);
}

std::string mpi_traffic_summary() {
#if FOPID_HAVE_MPI
  if (!rank0_evaluator || rank0_evaluator->traffic().batches == 0) return "";
  const MpiTraffic& t = rank0_evaluator->traffic();
  const auto batches = static_cast<double>(t.batches);
  char line[160];
  std::snprintf(line, sizeof line, "mpi: %d ranks, %lld batches, %.1f messages and %.1f kB a batch (rank 0's)",
                rank0_evaluator->ranks(), static_cast<long long>(t.batches),
                static_cast<double>(t.messages) / batches, static_cast<double>(t.bytes) / batches / 1e3);
  return line;
#else
  return "";
#endif
}

CLI::Option* add_rank_timeout_flag(CLI::App& command, double& rank_timeout_s) {
  return command
      .add_option("--rank-timeout", rank_timeout_s,
                  "under mpirun: end the job if a rank holding work sends nothing for this many "
                  "seconds")
      ->check(finite_number())
      ->capture_default_str();
}

}  // namespace fopid::cli
