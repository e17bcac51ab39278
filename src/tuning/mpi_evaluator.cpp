#include "fopid/tuning/mpi_evaluator.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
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
  kResultsTag = 4,  // worker → 0: the chunk's results, item after item (doubles)
  kFailedTag = 5,   // worker → 0: why an item of the chunk failed (chars)
  kEndTag = 6,      // 0 → worker: the exit status to end with (int)
};

constexpr int kChunksPerWorker = 2;  // in flight: one to run, one waiting, so a worker never idles
constexpr auto kPollInterval = std::chrono::microseconds(100);  // between probes while waiting

bool start_messages_taken = false;

using Clock = std::chrono::steady_clock;

// Waits for a message from `source` (or any) with `tag` (or any) without spinning a core: MPI's
// blocking receive polls at full speed, which would take the core an oversubscribed rank's
// neighbour computes on.
MPI_Status wait_for_message(int source, int tag) {
  MPI_Status status;
  for (;;) {
    int arrived = 0;
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &arrived, &status);
    if (arrived != 0) return status;
    std::this_thread::sleep_for(kPollInterval);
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

MpiEvaluator::MpiEvaluator(int threads, double answer_timeout_s)
    : threads_(resolve_thread_count(threads, "MpiEvaluator::threads")),
      answer_timeout_s_(answer_timeout_s) {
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

MpiEvaluator::~MpiEvaluator() = default;

void MpiEvaluator::run(WorkBatch& batch) {
  ++traffic_.batches;
  const std::size_t workers = worker_threads_.size();
  const std::vector<double> description = batch.description();
  for (std::size_t w = 0; w < workers; ++w) {
    MPI_Send(description.data(), static_cast<int>(description.size()), MPI_DOUBLE,
             static_cast<int>(w + 1), kBatchTag, MPI_COMM_WORLD);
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
    if (next == order.size()) return;
    std::vector<std::size_t> chunk = take(worker_threads_[w]);
    const std::vector<std::uint64_t> indices(chunk.begin(), chunk.end());
    MPI_Send(indices.data(), static_cast<int>(indices.size()), MPI_UINT64_T, static_cast<int>(w + 1),
             kItemsTag, MPI_COMM_WORLD);
    ++traffic_.messages;
    traffic_.bytes += static_cast<std::int64_t>(indices.size() * sizeof(std::uint64_t));
    if (in_flight[w].empty()) waiting_since[w] = Clock::now();
    in_flight[w].push_back(std::move(chunk));
  };
  for (int round = 0; round < kChunksPerWorker; ++round) {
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
      const std::size_t size = batch.result_size(item);
      if (offset + size > numbers.size()) {
        throw EvaluatorFailure("rank " + std::to_string(w + 1) + " answered " +
                               std::to_string(numbers.size()) + " numbers, fewer than its items need");
      }
      batch.read_result(item, std::span<const double>(numbers).subspan(offset, size));
      offset += size;
    }
    waiting_since[w] = Clock::now();
    hand_out(w);
  };
  auto answers_pending = [&] {
    return std::any_of(in_flight.begin(), in_flight.end(), [](const auto& q) { return !q.empty(); });
  };

  std::exception_ptr local_error;
  for (;;) {
    MPI_Status status;
    int arrived = 0;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
    if (arrived != 0) {
      receive_answer(status);
      continue;
    }
    if (next < order.size()) {
      // Rank 0 computes too, a chunk at a time, while the workers run the chunks they hold.
      const std::vector<std::size_t> chunk = take(threads_);
      try {
        run_items(batch, chunk, threads_);
      } catch (...) {
        if (!local_error) local_error = std::current_exception();
      }
      continue;
    }
    if (!answers_pending()) break;
    const auto now = Clock::now();
    for (std::size_t w = 0; w < workers; ++w) {
      const double silent_s = std::chrono::duration<double>(now - waiting_since[w]).count();
      if (!in_flight[w].empty() && silent_s > answer_timeout_s_) {
        throw EvaluatorFailure("rank " + std::to_string(w + 1) + " has not answered for " +
                               format_double(answer_timeout_s_) +
                               " s (stopped, hung or unreachable): ending the job");
      }
    }
    std::this_thread::sleep_for(kPollInterval);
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
    for (std::size_t item : chunk) total += batch->result_size(item);
    numbers.resize(total);
    std::size_t offset = 0;
    for (std::size_t item : chunk) {
      const std::size_t size = batch->result_size(item);
      batch->write_result(item, std::span<double>(numbers).subspan(offset, size));
      offset += size;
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
