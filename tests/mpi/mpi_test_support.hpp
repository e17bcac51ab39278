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

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace fopid::mpi_testing {

using testing_support::read_file;
using testing_support::TempDir;

// `mpirun -q --oversubscribe -np <ranks> fopid_tune <arguments>` through the shell.
inline testing_support::CommandResult run_mpi(int ranks, const std::string& arguments,
                                       const std::string& stdin_text = "") {
  TempDir dir;
  testing_support::write_file(dir.file("in"), stdin_text);
  const std::string command = std::string(FOPID_MPIEXEC) + " -q --oversubscribe -np " +
                              std::to_string(ranks) + " " + FOPID_TUNE_BINARY + " " + arguments +
                              " <" + dir.file("in") + " >" + dir.file("out") + " 2>" + dir.file("err");
  const int status = std::system(command.c_str());
  testing_support::CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(dir.file("out"));
  r.err = read_file(dir.file("err"));
  return r;
}

inline std::vector<std::string> mpi_words(int ranks, const std::vector<std::string>& arguments) {
  std::vector<std::string> all = {"-q", "--oversubscribe", "-np", std::to_string(ranks),
                                  FOPID_TUNE_BINARY};
  all.insert(all.end(), arguments.begin(), arguments.end());
  return all;
}

inline int line_count(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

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

inline std::int64_t checkpoint_generation(const std::string& file) {
  if (!std::filesystem::exists(file)) return 0;
  const auto j = nlohmann::json::parse(read_file(file), nullptr, false);
  if (j.is_discarded() || !j.contains("current") || j["current"].is_null()) return 0;
  return j["current"]["generation"].get<std::int64_t>();
}

}  // namespace fopid::mpi_testing
