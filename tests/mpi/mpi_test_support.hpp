#pragma once
// What the tests under mpirun share: running `mpirun -q --oversubscribe -np N fopid_tune ...`,
// finding mpirun's rank processes and their ranks (/proc), and reading a checkpoint's progress.
#include <sys/types.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <thread>

#include "support/test_support.hpp"

namespace fopid::mpi_testing {

using testing_support::read_file;
using testing_support::TempDir;

// A study file's text without what depends on how the runs were spread (over ranks, threads).
inline std::string repeatable_study(const std::string& file) {
  nlohmann::json j = nlohmann::json::parse(read_file(file));
  for (const char* key : {"command", "threads", "ranks", "parallel_runs", "threads_per_run", "wall_seconds"}) {
    j.erase(key);
  }
  return j.dump();
}

// `mpirun -q --oversubscribe -np <ranks> fopid_tune <arguments>` through the shell.
inline testing_support::CommandResult run_mpi(int ranks, const std::string& arguments,
                                              const std::string& stdin_text = "") {
  return testing_support::run_command(std::string(FOPID_MPIEXEC) + " -q --oversubscribe -np " +
                                          std::to_string(ranks) + " " + FOPID_TUNE_BINARY + " " + arguments,
                                      stdin_text);
}

inline std::vector<std::string> mpi_words(int ranks, const std::vector<std::string>& arguments) {
  std::vector<std::string> all = {"-q", "--oversubscribe", "-np", std::to_string(ranks),
                                  FOPID_TUNE_BINARY};
  all.insert(all.end(), arguments.begin(), arguments.end());
  return all;
}

using testing_support::line_count;

using testing_support::children_of;

// The rank of a process started by mpirun, from its environment; -1 if unknown.
inline int rank_of(pid_t pid) {
  const std::string env = read_file("/proc/" + std::to_string(pid) + "/environ");
  const std::string key = std::string("OMPI_COMM_WORLD_RANK=");
  const auto at = env.find(key);
  return at == std::string::npos ? -1 : std::stoi(env.substr(at + key.size()));
}

// The process among `processes` that is rank `rank`; -1 if none.
inline pid_t process_of_rank(const std::vector<pid_t>& processes, int rank) {
  for (pid_t p : processes) {
    if (rank_of(p) == rank) return p;
  }
  return -1;
}

// Alive and not a zombie.
inline bool alive(pid_t pid) {
  const std::string stat = read_file("/proc/" + std::to_string(pid) + "/stat");
  if (stat.empty()) return false;
  const auto close = stat.rfind(')');
  return close != std::string::npos && stat.size() > close + 2 && stat[close + 2] != 'Z';
}

// Checks that no process of `ranks` outlives mpirun. mpirun may return while a rank it has
// signalled is still in its exit (MPI_Finalize, the runtime's teardown): on a loaded machine that
// takes a moment, so each rank gets until a deadline far beyond it (an orphan never ends).
inline void expect_no_rank_outlives_mpirun(const std::vector<pid_t>& ranks) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  for (pid_t p : ranks) {
    while (alive(p) && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_FALSE(alive(p)) << "rank process " << p << " outlived mpirun by more than 30 s";
    if (alive(p)) ::kill(p, SIGKILL);
  }
}

inline std::int64_t checkpoint_generation(const std::string& file) {
  if (!std::filesystem::exists(file)) return 0;
  const auto j = nlohmann::json::parse(read_file(file), nullptr, false);
  if (j.is_discarded() || !j.contains("current") || j["current"].is_null()) return 0;
  return j["current"]["generation"].get<std::int64_t>();
}

// The words of a command line without quotes ("--scenario circle,line --budget 10").
inline std::vector<std::string> words_of(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// Whether `file` is a whole result of a run that stopped before its budget of `budget`
// evaluations: "interrupted", fewer evaluations. Empty if so, else what is wrong.
inline std::string not_an_interrupted_result(const std::string& file, std::int64_t budget) {
  const auto j = nlohmann::json::parse(read_file(file), nullptr, false);
  if (j.is_discarded() || !j.contains("runs") || j["runs"].empty()) return "not a whole result file";
  for (const auto& run : j["runs"]) {
    if (run["stop_reason"] != "interrupted") return "a run stopped by " + run["stop_reason"].dump();
    if (run["evaluations"].get<std::int64_t>() >= budget) return "a run spent its whole budget";
  }
  return "";
}

// `mpirun -np 3 fopid_tune JOB --out dir/killed.json --checkpoint CHECKPOINT` with rank 2 killed
// (SIGKILL) once the checkpoint holds generation 3 of the EA's run of BUDGET evaluations. Checks
// that mpirun ends within 30 s with a failure, that no rank outlives it, and that the checkpoint
// stopped mid-way. Two outcomes are correct, and which one comes depends on when the kill lands:
// if rank 2 held items, rank 0 waits for them until mpirun (seeing a rank die) ends the job, and
// no result is written; if rank 2 had answered its last items of the batch, rank 0 may finish the
// batch and write the interrupted result on mpirun's SIGTERM before mpirun kills it. So the
// result is either absent or a whole interrupted result, never a finished or half-written one.
// `err` gets mpirun's stderr.
inline void kill_a_worker_midway(const TempDir& dir, const std::string& job, const std::string& checkpoint,
                                 std::int64_t budget, std::string& err) {
  std::vector<std::string> words = words_of(job);
  for (const std::string& w : {std::string("--out"), dir.file("killed.json"), std::string("--checkpoint"), checkpoint}) {
    words.push_back(w);
  }
  std::vector<pid_t> ranks;
  {
    testing_support::Background mpirun(FOPID_MPIEXEC, mpi_words(3, words), dir.file("killed.out"),
                                       dir.file("killed.err"));
    ASSERT_TRUE(mpirun.started());
    ASSERT_TRUE(testing_support::wait_until(mpirun, [&] { return checkpoint_generation(checkpoint) >= 3; }))
        << read_file(dir.file("killed.err"));
    ranks = children_of(mpirun.pid());
    ASSERT_EQ(ranks.size(), 3u);
    const pid_t worker = process_of_rank(ranks, 2);
    ASSERT_GT(worker, 0);
    ::kill(worker, SIGKILL);
    const auto killed_at = std::chrono::steady_clock::now();
    const int status = mpirun.wait();
    EXPECT_LT(std::chrono::steady_clock::now() - killed_at, std::chrono::seconds(30));
    EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the job went on without a rank";
  }
  expect_no_rank_outlives_mpirun(ranks);
  if (std::filesystem::exists(dir.file("killed.json"))) {
    EXPECT_EQ(not_an_interrupted_result(dir.file("killed.json"), budget), "") << read_file(dir.file("killed.json"));
  }
  const auto saved = nlohmann::json::parse(read_file(checkpoint));
  EXPECT_LT(saved["current"]["problem"]["evaluations"].get<std::int64_t>(), budget) << "killed mid-way";
  err = read_file(dir.file("killed.err"));
}

// JOB resumed from CHECKPOINT in one process and on 2 ranks gives the result of WHOLE (the
// uninterrupted run) bit for bit, but for command, threads, ranks and wall_seconds.
inline void expect_resumes_on_other_rank_counts(const TempDir& dir, const std::string& job,
                                                const std::string& checkpoint, const std::string& whole) {
  const std::string resume = " --resume " + checkpoint;
  const auto on_one = testing_support::run_cli(job + " --out " + dir.file("one.json") + resume);
  ASSERT_EQ(on_one.exit_code, 0) << on_one.err;
  EXPECT_EQ(testing_support::repeatable_result(dir.file("one.json")), testing_support::repeatable_result(whole));
  const auto on_two = run_mpi(2, job + " --out " + dir.file("two.json") + resume);
  ASSERT_EQ(on_two.exit_code, 0) << on_two.err;
  EXPECT_EQ(testing_support::repeatable_result(dir.file("two.json")), testing_support::repeatable_result(whole));
  EXPECT_EQ(nlohmann::json::parse(read_file(dir.file("two.json")))["ranks"], 2);
}

}  // namespace fopid::mpi_testing
