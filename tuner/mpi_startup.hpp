#pragma once
// The program under mpirun (or srun): MPI_Init at start-up, the worker loop of ranks > 0, and
// MPI_Finalize or MPI_Abort at the end. Started without a launcher, the program never calls MPI
// and runs exactly as a build without MPI does.
//
// Every rank parses the same command line. Rank 0 runs the command as one process would, with
// an MpiEvaluator behind its TuningProblem or study (job_evaluator), and writes every file; the
// other ranks build the same problem (with the command's uncertainty set, if any) or study from
// the flags and evaluate the items rank 0 hands them, and end with rank 0's exit status. Only
// rank 0 prints.
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "fopid/engine/batch_evaluator.hpp"

namespace fopid::cli {

class MpiStartup {
 public:
  // MPI_Init if the program was started by an MPI launcher (its environment says so).
  MpiStartup(int& argc, char**& argv);
  // MPI_Finalize, if MPI_Init was called.
  ~MpiStartup();
  MpiStartup(const MpiStartup&) = delete;
  MpiStartup& operator=(const MpiStartup&) = delete;

  bool is_worker() const { return rank_ > 0; }
  int ranks() const { return ranks_; }

  // On a worker: the rank's part of the command (`tune`, `eval`, `simulate --uncertainty`, ...)
  // that `app` parsed, or `parse_error` if the parse failed; returns the exit status rank 0
  // ended with.
  int run_worker(const CLI::App& app, const TuneCommand& tune, const EvalCommand& eval,
                 const SimulateCommand& simulate, const StudyCommand& study,
                 const std::string& parse_error);
  // On rank 0 at the end, with the command's exit status: the workers end with it too.
  void finish(int status);
  // On rank 0 when a rank was lost (EvaluatorFailure): every rank ends now with `status`.
  [[noreturn]] void abort(int status);

 private:
  int rank_ = 0;
  int ranks_ = 1;
  bool initialized_ = false;
  bool finished_ = false;
};

// The evaluator for a command's problem on `threads` threads: null in a single process (the
// problem's own threads), the one MpiEvaluator of rank 0 under mpirun (made at the first call,
// which takes the workers' start-up messages). Throws InputError as MpiEvaluator does.
BatchEvaluator* job_evaluator(int threads, double rank_timeout_s);

// Under mpirun, after the work: "mpi: 3 ranks, 101 batches, 6.2 messages and
// 9.8 kB a batch (rank 0's, sent and received)"; "" in a single process or before any batch.
std::string mpi_traffic_summary();

// Whether this process is a rank of an MPI job (MpiStartup called MPI_Init).
bool running_under_mpi();

// For the stop handlers of rank 0 (async-signal-safe): under mpirun, the first SIGTERM writes
// one line to stderr. mpirun sends SIGTERM to every rank when a rank died (and SIGKILL a second
// later), and when it got Ctrl-C: without this line a job that lost a rank would end in
// silence, since `mpirun -q` prints nothing then. Does nothing in a single process or for
// other signals, and after MpiStartup::abort (whose cause rank 0 has printed already).
void note_stop_signal(int signal_number);

// --rank-timeout, for the commands that evaluate batches (tune, eval, simulate --draws, study).
CLI::Option* add_rank_timeout_flag(CLI::App& command, double& rank_timeout_s);
inline constexpr double kDefaultRankTimeoutS = 60.0;

}  // namespace fopid::cli
