#pragma once
// Batches spread over the ranks of MPI_COMM_WORLD (built when the library has MPI:
// FOPID_HAVE_MPI is 1). Rank 0 runs the optimisers and owns an MpiEvaluator; every other rank
// builds the same problem from the same command line and runs serve_mpi_batches.
//
// Per batch, rank 0 sends the batch's description (WorkBatch::description: e.g. the batch's kind
// and 5 numbers a candidate, or a study's run count) to every worker, then hands out item
// indices longest first through a dynamic scheduler: each worker holds up to two chunks (one
// item per thread of that worker; four when the batch has many items a thread) so that it never
// waits for the next, and rank 0 runs chunks of
// its own between answers; once the batch is cancelled (WorkBatch::cancelled) no more are handed
// out. A worker runs a chunk on its OpenMP threads and answers with the items' results
// (WorkBatch::write_result), each after its count of numbers, which rank 0 reads into the same
// items: results land by index, so the batch's results are the same bit for bit for any number
// of ranks and threads.
//
// A worker that holds work and sends nothing for `answer_timeout_s` ends the job: run() throws
// EvaluatorFailure naming the rank, and the program ends every rank (MPI_Abort). A rank that dies is
// seen by mpirun, which ends every rank at once.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fopid/engine/batch_evaluator.hpp"

namespace fopid {

// The evaluator lost a rank (no answer within the timeout, or an item failed there).
class EvaluatorFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What rank 0 sent and received, counted over every batch (bench/README.md quotes them).
struct MpiTraffic {
  std::int64_t batches = 0;
  std::int64_t messages = 0;  // sent and received by rank 0, the start-up's excluded
  std::int64_t bytes = 0;     // their payloads
};

class PendingSends;  // mpi_evaluator.cpp

class MpiEvaluator final : public BatchEvaluator {
 public:
  // On rank 0, after MPI_Init. `threads` as resolve_thread_count takes it; `answer_timeout_s`
  // > 0. Receives every worker's start-up message (its thread count); throws InputError
  // "rank R: <message>" if a worker could not build its problem, and InputError for a bad
  // thread count or timeout.
  MpiEvaluator(int threads, double answer_timeout_s);
  ~MpiEvaluator() override;

  // Throws EvaluatorFailure if a worker gives no answer within the timeout or an item failed on
  // it; items that fail on rank 0 throw what they threw, once the batch is done.
  void run(WorkBatch& batch) override;
  int threads() const override { return threads_; }
  int ranks() const override { return static_cast<int>(worker_threads_.size()) + 1; }
  const MpiTraffic& traffic() const { return traffic_; }

 private:
  int threads_;
  double answer_timeout_s_;
  std::vector<int> worker_threads_;  // of rank r at r − 1
  MpiTraffic traffic_;
  std::unique_ptr<PendingSends> sends_;  // rank 0 never blocks in a send
};

// On a rank > 0: sends rank 0 this rank's thread count, or `setup_error` if it is not empty
// (this rank could not build its problem; `source` may then be null), then runs the batches
// rank 0 sends, on `source` with `threads` threads, until rank 0 ends the workers. Returns the
// exit status rank 0 ended with (end_mpi_workers).
int serve_mpi_batches(const WorkSource* source, int threads, const std::string& setup_error);

// On rank 0, once: tells every worker to end with exit status `status` (after taking their
// start-up messages, if no MpiEvaluator did).
void end_mpi_workers(int status);

}  // namespace fopid
