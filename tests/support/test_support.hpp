#pragma once
// The helpers shared by the test files: temporary folders, reading and writing files, running
// the CLI (to the end, or in the background), the check of a refused input, case tables as text,
// and short scenarios.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fopid/model/scenario.hpp"
#include "support/build_paths.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

#if defined(__SANITIZE_ADDRESS__)  // g++ -fsanitize=address
#define FOPID_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)  // clang++ -fsanitize=address
#define FOPID_TEST_SANITIZED 1
#endif
#endif

namespace fopid::testing_support {

// Whether a test may skip for a missing program or package: not where the environment says that
// every dependency must be there (FOPID_REQUIRE_DEPENDENCIES=1: .ci/run, after
// scripts/install-deps.sh, where a skip would hide that the script stopped installing one).
inline bool dependencies_required() {
  const char* value = std::getenv("FOPID_REQUIRE_DEPENDENCIES");
  return value != nullptr && std::string(value) == "1";
}

// How much work a test takes (random cases, a budget): `full` in every build but the sanitizer one
// (FOPID_SANITIZE), where the simulator runs 15-20 times slower and `sanitized` of them look for
// memory errors and undefined behaviour on the same code paths; the Release run keeps the reach.
constexpr int sized_for_build(int full, int sanitized) {
#ifdef FOPID_TEST_SANITIZED
  (void)full;
  return sanitized;
#else
  (void)sanitized;
  return full;
#endif
}

// Whether this is the sanitizer build (its arithmetic may round differently: -O1).
inline constexpr bool kSanitizedBuild = sized_for_build(0, 1) == 1;

// A fresh, empty folder removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "fopid-test-XXXXXX").string();
    path_ = ::mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_file(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
}

// The names in a folder, sorted.
inline std::vector<std::string> names_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs `command_line` (a program and its arguments) through the shell, stdin from `stdin_text`,
// capturing both streams.
inline CommandResult run_command(const std::string& command_line, const std::string& stdin_text = "") {
  static std::atomic<int> counter{0};  // atomic: the catalogues run their cases on several threads
  const std::string base = (std::filesystem::temp_directory_path() /
                            ("fopid-cli-" + std::to_string(::getpid()) + "-" + std::to_string(counter++)))
                               .string();
  write_file(base + ".in", stdin_text);
  const std::string command = command_line + " <" + base + ".in >" + base + ".out 2>" + base + ".err";
  const int status = std::system(command.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(base + ".out");
  r.err = read_file(base + ".err");
  for (const char* ext : {".in", ".out", ".err"}) std::filesystem::remove(base + ext);
  return r;
}

// Runs `fopid_tune <arguments>` through the shell, capturing both streams.
inline CommandResult run_cli(const std::string& arguments, const std::string& stdin_text = "") {
  return run_command(std::string(FOPID_TUNE_BINARY) + " " + arguments, stdin_text);
}

// How many lines `text` has (its newlines).
// What a tune run prints (terminal) or writes (--markdown) before the optimum's verdict: Table 1
// and, for a robust job, its held-out validation. The verdict follows in two forms (lines on the
// terminal, a table in Markdown: outputs/deployability_report.hpp); the two outputs share this part
// exactly.
inline std::string before_verdict(const std::string& text) {
  std::string head = text.substr(0, text.find("Deployability of the optimum"));
  if (head.ends_with("**")) head.resize(head.size() - 2);  // the Markdown's bold headline
  return head;
}

inline std::int64_t line_count(const std::string& text) { return std::count(text.begin(), text.end(), '\n'); }

// Whether `r` is the refusal of bad input (docs/bad-input.md): exit status 2, nothing on
// stdout, and on stderr one line, starting "fopid_tune: " and containing `message`. Use as
// EXPECT_TRUE(refused_in_one_line(r, "--budget = 0: must be >= 1")) << arguments.
inline ::testing::AssertionResult refused_in_one_line(const CommandResult& r, const std::string& message) {
  if (r.exit_code != 2) {
    return ::testing::AssertionFailure() << "exit status " << r.exit_code << ", not 2; stderr: " << r.err;
  }
  if (line_count(r.err) != 1 || r.err.back() != '\n') {
    return ::testing::AssertionFailure() << line_count(r.err) << " lines on stderr, not one: " << r.err;
  }
  if (r.err.rfind("fopid_tune: ", 0) != 0) {
    return ::testing::AssertionFailure() << "stderr does not start with \"fopid_tune: \": " << r.err;
  }
  if (r.err.find(message) == std::string::npos) {
    return ::testing::AssertionFailure() << "stderr does not say \"" << message << "\": " << r.err;
  }
  if (!r.out.empty()) return ::testing::AssertionFailure() << "stdout is not empty: " << r.out;
  return ::testing::AssertionSuccess();
}

// `text` as one word for the shell of run_cli (sh): in single quotes, a quote as '\''.
inline std::string shell_word(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out.append(c == '\'' ? std::string("'\\''") : std::string(1, c));
  out.push_back('\'');
  return out;
}

// A result file without what depends on how the run was executed (docs/files.md, "Repeating a run").
inline nlohmann::json repeatable_part(nlohmann::json j) {
  j.erase("command");
  j.erase("threads");
  j.erase("ranks");
  for (auto& run : j["runs"]) run.erase("wall_seconds");
  return j;
}
inline std::string repeatable_result(const std::string& file) {
  return repeatable_part(nlohmann::json::parse(read_file(file))).dump();
}

inline std::string source_path(const std::string& relative) {
  return std::string(FOPID_SOURCE_DIR) + "/" + relative;
}

// The scenarios of `selector` (as --scenario takes it: "all", ids, files) cut to their first
// `horizon_s` seconds. For the tests of mechanisms whose property holds at any horizon (exact
// budgets, checkpoints and resume, thread-count independence, studies): with the exact GL memory
// a run costs the square of its length, so the five paper scenarios cut to 12 s cost about a
// fortieth of the whole ones, which keeps the suite and its sanitizer run in CI short.
inline std::vector<Scenario> shortened_scenarios(const std::string& selector, double horizon_s = 12.0) {
  std::vector<Scenario> scenarios = resolve_scenarios(selector);
  for (Scenario& scenario : scenarios) scenario.horizon_s = std::min(scenario.horizon_s, horizon_s);
  return scenarios;
}

// The live (not zombie) processes whose parent is `parent`, by /proc.
inline std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> children;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc", ec)) {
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

// `root` and every process below it (gnuplot under fopid_tune, the ranks under mpirun), parents
// before their children.
inline std::vector<pid_t> process_tree(pid_t root) {
  std::vector<pid_t> tree = {root};
  for (std::size_t i = 0; i < tree.size(); ++i) {
    for (pid_t child : children_of(tree[i])) tree.push_back(child);
  }
  return tree;
}

// A fopid_tune process (or `program`, e.g. mpirun) running in the background, its stdout and
// stderr going to files. Destroyed while it runs (a check failed), it is killed with everything
// it started, so that no process outlives the test.
class Background {
 public:
  Background(const std::vector<std::string>& arguments, const std::string& out_file,
             const std::string& err_file)
      : Background(FOPID_TUNE_BINARY, arguments, out_file, err_file) {}
  Background(const std::string& program, const std::vector<std::string>& arguments,
             const std::string& out_file, const std::string& err_file) {
    std::vector<std::string> all = {program};
    all.insert(all.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Background() {
    if (pid_ > 0 && !finished_ && running()) {
      // Stopped first, so that none starts another process while the tree is read.
      const std::vector<pid_t> tree = process_tree(pid_);
      for (pid_t p : tree) ::kill(p, SIGSTOP);
      for (pid_t p : process_tree(pid_)) ::kill(p, SIGKILL);
      for (pid_t p : tree) ::kill(p, SIGKILL);
      wait();
    }
  }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;

  bool started() const { return pid_ > 0; }
  bool running() {
    if (finished_) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      finished_ = true;
      status_ = status;
    }
    return !finished_;
  }
  void signal(int number) { ::kill(pid_, number); }
  pid_t pid() const { return pid_; }
  int wait() {
    if (!finished_) {
      ::waitpid(pid_, &status_, 0);
      finished_ = true;
    }
    return status_;
  }

 private:
  pid_t pid_ = -1;
  bool finished_ = false;
  int status_ = 0;
};

// Whether process `pid` catches `signal_number`, i.e. has installed its handler (/proc/PID/status,
// SigCgt): a signal sent before that meets the default action instead of the program.
inline bool catches(pid_t pid, int signal_number) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("SigCgt:", 0) == 0) {
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      return ((mask >> (signal_number - 1)) & 1ULL) != 0;
    }
  }
  return false;
}

// Polls `ready` every 2 ms while the process runs, for at most two minutes (sanitizer builds
// are slow). False if the process ended first.
inline bool wait_until(Background& process, const std::function<bool()>& ready) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (std::chrono::steady_clock::now() < deadline) {
    if (ready()) return true;
    if (!process.running()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

// Runs check(cases[i]) for every i, or in the sanitizer build for every `sanitized_stride`-th
// (the checked run looks for memory errors on the same code paths; the Release run checks every
// case), on as many threads as the machine has cores, two at least: each case runs a program and
// waits for it. GoogleTest's assertions are thread-safe; each case's are traced with `name(case)`.
template <typename Case>
void for_each_case_in_parallel(const std::vector<Case>& cases, const std::function<void(const Case&)>& check,
                               const std::function<std::string(const Case&)>& name, int sanitized_stride = 8) {
  const std::size_t stride = static_cast<std::size_t>(sized_for_build(1, sanitized_stride));
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1) * stride;
      if (i >= cases.size()) return;
      SCOPED_TRACE(name(cases[i]));
      check(cases[i]);
    }
  };
  const unsigned threads = std::max(2u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
}

// The cases as plain text tables, turned into structs at run time: a long list of struct
// literals with std::string members takes the compiler (with sanitizers) half a minute.
template <typename Case, std::size_t N, std::size_t M>
std::vector<Case> rows(const char* const (&table)[N][M]) {
  std::vector<Case> out;
  for (const auto& row : table) {
    if constexpr (M == 2) out.push_back(Case{row[0], row[1]});
    if constexpr (M == 3) out.push_back(Case{row[0], row[1], row[2]});
    if constexpr (M == 4) out.push_back(Case{row[0], row[1], row[2], row[3]});
  }
  return out;
}

}  // namespace fopid::testing_support

// Skips the test for want of `what` (a string literal naming it and its Debian package), or fails
// it where dependencies_required(). One statement (no if-else), so `if (...) FOPID_SKIP_FOR_MISSING(...);`
// reads as it should.
#define FOPID_SKIP_FOR_MISSING(what)                                                                  \
  return GTEST_MESSAGE_("missing " what ", which scripts/install-deps.sh installs (a failure under " \
                        "FOPID_REQUIRE_DEPENDENCIES=1)",                                              \
                        ::fopid::testing_support::dependencies_required()                             \
                            ? ::testing::TestPartResult::kFatalFailure                                \
                            : ::testing::TestPartResult::kSkip)
