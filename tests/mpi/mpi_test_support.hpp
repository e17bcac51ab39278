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

// The processes whose parent is `parent` (mpirun's ranks), by /proc.
inline std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> children;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const auto close = text.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(text.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && state != 'Z') children.push_back(static_cast<pid_t>(std::stoi(name)));
  }
  return children;
}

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

// Checks that no process of `ranks` outlives mpirun by more than a few seconds. mpirun may
// return while a rank it has signalled is still in its exit (MPI_Finalize, the runtime's
// teardown): on a loaded machine that takes a moment, so each rank gets until the deadline.
inline void expect_no_rank_outlives_mpirun(const std::vector<pid_t>& ranks) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (pid_t p : ranks) {
    while (alive(p) && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_FALSE(alive(p)) << "rank process " << p << " outlived mpirun by more than 5 s";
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

// `mpirun -np 3 fopid_tune JOB --out dir/killed.json --checkpoint CHECKPOINT` with rank 2 killed
// (SIGKILL) once the checkpoint holds generation 3 of the EA's run of BUDGET evaluations. Checks
// that mpirun ends within 10 s with a failure, that no rank outlives it, that no result was
// written and that the checkpoint stopped mid-way. `err` gets mpirun's stderr.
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
    EXPECT_LT(std::chrono::steady_clock::now() - killed_at, std::chrono::seconds(10));
    EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the job went on without a rank";
  }
  expect_no_rank_outlives_mpirun(ranks);
  EXPECT_FALSE(std::filesystem::exists(dir.file("killed.json")));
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
