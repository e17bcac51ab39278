#include "fopid/engine/mpi_evaluator.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <list>
#include <exception>
#include <thread>

#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

// Message tags. Every message goes between rank 0 and one worker; MPI keeps the order of the
// messages between two ranks, so a worker's answers arrive in the order of its chunks.
enum Tag : int {
  kStartTag = 1,    // worker → 0: "<threads>" or "!<why this rank cannot build its problem>"
  kBatchTag = 2,    // 0 → worker: the batch's description (doubles)
  kItemsTag = 3,    // 0 → worker: a chunk of item indices (uint64)
  kResultsTag = 4,  // worker → 0: the chunk's results, item after item, each after its count (doubles)
  kFailedTag = 5,   // worker → 0: why an item of the chunk failed (chars)
  kEndTag = 6,      // 0 → worker: the exit status to end with (int)
};

// Chunks in flight a worker: one to run and one waiting, so that a worker never idles while its
// answer waits for rank 0 (busy with an item of its own). A batch with many items a thread (a
// robust batch: hundreds) keeps four in flight, which bench/mpi_scale.sh measured 5 % faster on
// 2 ranks; a small batch (a nominal one: 25 items) keeps two, since the items queued on a worker
// at a batch's end are its tail (four made the nominal job 20 % slower).
constexpr int kChunksPerWorker = 2;
constexpr int kChunksPerWorkerOfLargeBatches = 4;
constexpr std::size_t kLargeBatchItemsPerThread = 16;
// Waiting for a message: probes with a yield of the core in between for the first kSpinTime (an
// answer is usually that close), then with kPollInterval of sleep, so that a rank waiting for
// long leaves the core to the ranks that compute (an oversubscribed machine, rank 0's optimiser).
constexpr auto kSpinTime = std::chrono::milliseconds(2);
constexpr auto kPollInterval = std::chrono::microseconds(200);

bool start_messages_taken = false;

using Clock = std::chrono::steady_clock;

// Waits for a message from `source` (or any) with `tag` (or any) without spinning a core: MPI's
// blocking receive polls at full speed, which would take the core an oversubscribed rank's
// neighbour computes on.
// Yields the core (while the wait is young) or sleeps: a pause between two probes.
void pause_since(Clock::time_point waiting_since) {
  if (Clock::now() - waiting_since < kSpinTime) {
    std::this_thread::yield();
  } else {
    std::this_thread::sleep_for(kPollInterval);
  }
}

MPI_Status wait_for_message(int source, int tag) {
  MPI_Status status;
  const auto start = Clock::now();
  for (;;) {
    int arrived = 0;
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &arrived, &status);
    if (arrived != 0) return status;
    pause_since(start);
  }
}

std::string receive_text(const MPI_Status& status) {
  int length = 0;
  MPI_Get_count(&status, MPI_CHAR, &length);
  std::string text(static_cast<std::size_t>(length), '\0');
  MPI_Recv(text.data(), length, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}

void send_text(const std::string& text, int destination, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, destination, tag, MPI_COMM_WORLD);
}

// The start-up message of every worker: its thread count, or why it could not build its problem.
std::vector<std::string> take_start_messages() {
  start_messages_taken = true;
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  std::vector<std::string> messages;
  for (int rank = 1; rank < ranks; ++rank) messages.push_back(receive_text(wait_for_message(rank, kStartTag)));
  return messages;
}

}  // namespace

// Rank 0's sends, without blocking: a blocking send to a rank that stopped waits for ever once
// the shared-memory queue to it is full, and the timeout could never be checked. Each message's
// buffer is kept until MPI is done with it.
class PendingSends {
 public:
  PendingSends() = default;
  PendingSends(const PendingSends&) = delete;
  PendingSends& operator=(const PendingSends&) = delete;
  ~PendingSends() {
    // Only after a failure can a send still be pending: the job is being aborted.
    for (Send& s : sends_) {
      int done = 0;
      MPI_Test(&s.request, &done, MPI_STATUS_IGNORE);
      if (done == 0) {
        MPI_Cancel(&s.request);
        MPI_Request_free(&s.request);
      }
    }
  }

  template <typename T>
  void send(const std::vector<T>& values, MPI_Datatype type, int destination, int tag) {
    reap();
    Send& s = sends_.emplace_back();
    s.buffer.resize(values.size() * sizeof(T));
    std::memcpy(s.buffer.data(), values.data(), s.buffer.size());
    MPI_Isend(s.buffer.data(), static_cast<int>(values.size()), type, destination, tag,
              MPI_COMM_WORLD, &s.request);
  }

  // Forgets the sends that MPI has finished.
  void reap() {
    for (auto it = sends_.begin(); it != sends_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done != 0 ? sends_.erase(it) : std::next(it);
    }
  }

 private:
  struct Send {
    MPI_Request request = MPI_REQUEST_NULL;
    std::vector<unsigned char> buffer;
  };
  std::list<Send> sends_;
};

MpiEvaluator::MpiEvaluator(int threads, double answer_timeout_s)
    : threads_(resolve_thread_count(threads, "MpiEvaluator::threads")),
      answer_timeout_s_(answer_timeout_s),
      sends_(std::make_unique<PendingSends>()) {
  if (!(answer_timeout_s > 0.0) || !std::isfinite(answer_timeout_s)) {
    throw InputError("MpiEvaluator::answer_timeout_s = " + format_double(answer_timeout_s) +
                     ": must be a finite number of seconds > 0");
  }
  if (start_messages_taken) throw std::logic_error("MpiEvaluator: one a process");
  const std::vector<std::string> messages = take_start_messages();
  for (std::size_t w = 0; w < messages.size(); ++w) {
    if (!messages[w].empty() && messages[w][0] == '!') {
      throw InputError("rank " + std::to_string(w + 1) + ": " + messages[w].substr(1));
    }
    worker_threads_.push_back(std::stoi(messages[w]));
  }
}

MpiEvaluator::~MpiEvaluator() = default;  // here, where PendingSends is a complete type

void MpiEvaluator::run(WorkBatch& batch) {
  ++traffic_.batches;
  const std::size_t workers = worker_threads_.size();
  const std::vector<double> description = batch.description();
  for (std::size_t w = 0; w < workers; ++w) {
    sends_->send(description, MPI_DOUBLE, static_cast<int>(w + 1), kBatchTag);
  }
  traffic_.messages += static_cast<std::int64_t>(workers);
  traffic_.bytes += static_cast<std::int64_t>(workers * description.size() * sizeof(double));

  const std::vector<std::size_t> order = longest_first(batch);
  std::size_t next = 0;  // the next item of `order` to hand out
  auto take = [&](int count) {
    const std::size_t end = std::min(order.size(), next + static_cast<std::size_t>(count));
    std::vector<std::size_t> chunk(order.begin() + static_cast<std::ptrdiff_t>(next),
                                   order.begin() + static_cast<std::ptrdiff_t>(end));
    next = end;
    return chunk;
  };
  std::vector<std::deque<std::vector<std::size_t>>> in_flight(workers);
  std::vector<Clock::time_point> waiting_since(workers);
  auto hand_out = [&](std::size_t w) {
    if (batch.cancelled()) next = order.size();
    if (next == order.size()) return;
    std::vector<std::size_t> chunk = take(worker_threads_[w]);
    const std::vector<std::uint64_t> indices(chunk.begin(), chunk.end());
    sends_->send(indices, MPI_UINT64_T, static_cast<int>(w + 1), kItemsTag);
    ++traffic_.messages;
    traffic_.bytes += static_cast<std::int64_t>(indices.size() * sizeof(std::uint64_t));
    if (in_flight[w].empty()) waiting_since[w] = Clock::now();
    in_flight[w].push_back(std::move(chunk));
  };
  int all_threads = threads_;
  for (int t : worker_threads_) all_threads += t;
  const int depth = order.size() >= kLargeBatchItemsPerThread * static_cast<std::size_t>(all_threads)
                        ? kChunksPerWorkerOfLargeBatches
                        : kChunksPerWorker;
  for (int round = 0; round < depth; ++round) {
    for (std::size_t w = 0; w < workers; ++w) hand_out(w);
  }

  std::vector<double> numbers;
  auto receive_answer = [&](const MPI_Status& status) {
    const auto w = static_cast<std::size_t>(status.MPI_SOURCE - 1);
    if (status.MPI_TAG == kFailedTag) {
      throw EvaluatorFailure("rank " + std::to_string(w + 1) + ": " + receive_text(status));
    }
    int count = 0;
    MPI_Get_count(&status, MPI_DOUBLE, &count);
    numbers.resize(static_cast<std::size_t>(count));
    MPI_Recv(numbers.data(), count, MPI_DOUBLE, status.MPI_SOURCE, kResultsTag, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    ++traffic_.messages;
    traffic_.bytes += static_cast<std::int64_t>(numbers.size() * sizeof(double));
    const std::vector<std::size_t> chunk = std::move(in_flight[w].front());
    in_flight[w].pop_front();
    std::size_t offset = 0;
    for (std::size_t item : chunk) {
      // Each item's numbers follow their count: a batch may not know the size of an item's
      // results before it ran (a study's run has a history of its own length).
      const double count_read = offset < numbers.size() ? numbers[offset] : -1.0;
      const bool counted = count_read >= 0.0 && count_read <= static_cast<double>(numbers.size());
      const std::size_t size = counted ? static_cast<std::size_t>(count_read) : 0;
      if (!counted || offset + 1 + size > numbers.size()) {
        throw EvaluatorFailure("rank " + std::to_string(w + 1) + " answered " +
                               std::to_string(numbers.size()) + " numbers, fewer than its items need");
      }
      batch.read_result(item, std::span<const double>(numbers).subspan(offset + 1, size));
      offset += 1 + size;
    }
    waiting_since[w] = Clock::now();
    hand_out(w);
  };
  auto answers_pending = [&] {
    return std::any_of(in_flight.begin(), in_flight.end(), [](const auto& q) { return !q.empty(); });
  };

  std::exception_ptr local_error;
  Clock::time_point idle_since = Clock::now();
  for (;;) {
    MPI_Status status;
    int arrived = 0;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
    if (arrived != 0) {
      receive_answer(status);
      idle_since = Clock::now();
      continue;
    }
    if (batch.cancelled()) next = order.size();
    if (next < order.size()) {
      // Rank 0 computes too, a chunk at a time, while the workers run the chunks they hold.
      const std::vector<std::size_t> chunk = take(threads_);
      try {
        run_items(batch, chunk, threads_);
      } catch (...) {
        if (!local_error) local_error = std::current_exception();
      }
      idle_since = Clock::now();
      continue;
    }
    if (!answers_pending()) break;
    sends_->reap();
    const auto now = Clock::now();
    for (std::size_t w = 0; w < workers; ++w) {
      const double silent_s = std::chrono::duration<double>(now - waiting_since[w]).count();
      if (!in_flight[w].empty() && silent_s > answer_timeout_s_) {
        throw EvaluatorFailure("rank " + std::to_string(w + 1) + " has not answered for " +
                               format_double(answer_timeout_s_) +
                               " s (stopped, hung or unreachable): ending the job");
      }
    }
    pause_since(idle_since);
  }
  if (local_error) std::rethrow_exception(local_error);
}

int serve_mpi_batches(const WorkSource* source, int threads, const std::string& setup_error) {
  send_text(setup_error.empty() ? std::to_string(threads) : "!" + setup_error, 0, kStartTag);
  std::unique_ptr<WorkBatch> batch;
  std::vector<double> numbers;
  std::vector<std::uint64_t> indices;
  for (;;) {
    const MPI_Status status = wait_for_message(0, MPI_ANY_TAG);
    int count = 0;
    if (status.MPI_TAG == kEndTag) {
      int exit_status = 0;
      MPI_Recv(&exit_status, 1, MPI_INT, 0, kEndTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      return exit_status;
    }
    if (status.MPI_TAG == kBatchTag) {
      MPI_Get_count(&status, MPI_DOUBLE, &count);
      numbers.resize(static_cast<std::size_t>(count));
      MPI_Recv(numbers.data(), count, MPI_DOUBLE, 0, kBatchTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      batch = source->rebuild(numbers);
      continue;
    }
    // A chunk of items of the current batch.
    MPI_Get_count(&status, MPI_UINT64_T, &count);
    indices.resize(static_cast<std::size_t>(count));
    MPI_Recv(indices.data(), count, MPI_UINT64_T, 0, kItemsTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    const std::vector<std::size_t> chunk(indices.begin(), indices.end());
    try {
      run_items(*batch, chunk, threads);
    } catch (const std::exception& e) {
      send_text(e.what(), 0, kFailedTag);
      continue;
    }
    std::size_t total = 0;
    for (std::size_t item : chunk) total += 1 + batch->result_size(item);
    numbers.resize(total);
    std::size_t offset = 0;
    for (std::size_t item : chunk) {
      const std::size_t size = batch->result_size(item);
      numbers[offset] = static_cast<double>(size);  // exact: a count below 2^53
      batch->write_result(item, std::span<double>(numbers).subspan(offset + 1, size));
      offset += 1 + size;
    }
    MPI_Send(numbers.data(), static_cast<int>(numbers.size()), MPI_DOUBLE, 0, kResultsTag,
             MPI_COMM_WORLD);
  }
}

void end_mpi_workers(int status) {
  if (!start_messages_taken) take_start_messages();
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  for (int rank = 1; rank < ranks; ++rank) {
    MPI_Send(&status, 1, MPI_INT, rank, kEndTag, MPI_COMM_WORLD);
  }
}

}  // namespace fopid
