#include "outputs/gnuplot_runner.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include "fopid/support/errors.hpp"

extern char** environ;

namespace fopid {

namespace fs = std::filesystem;

namespace {

// What gnuplot said: its first error line ("study.gp" line 20: ...), else its last line that is
// not a warning; "" if it printed nothing.
std::string gnuplot_said(const std::string& log, const std::string& script) {
  std::ifstream in(log);
  std::string line;
  std::string last;
  const std::string located = "\"" + script + "\" line";
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const std::string text = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
    if (text.find("warning:") != std::string::npos) continue;
    if (text.rfind(located, 0) == 0) return text;
    if (text.find_first_not_of(" ^") != std::string::npos) last = text;
  }
  return last.size() > 300 ? last.substr(0, 300) + "..." : last;
}

// posix_spawn reports its own failures as its result, not in errno.
void check(int result, const char* what) {
  if (result != 0) {
    throw std::runtime_error(std::string("cannot start gnuplot: ") + what + ": " + std::strerror(result));
  }
}

bool stop_requested(const PlotOptions& options) {
  return options.stop_flag != nullptr && options.stop_flag->load();
}

// Starts `program script` in `folder` and waits for it, polling the stop flag. Returns its exit
// status (128 + the signal if a signal ended it).
int run(const PlotOptions& options, const std::string& folder, const std::string& script,
        const std::string& log) {
  posix_spawn_file_actions_t actions;
  check(posix_spawn_file_actions_init(&actions), "posix_spawn_file_actions_init");
  struct Cleanup {
    posix_spawn_file_actions_t* actions;
    ~Cleanup() { posix_spawn_file_actions_destroy(actions); }
  } cleanup{&actions};
  check(posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0), "stdin");
  check(posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
        "log");
  check(posix_spawn_file_actions_adddup2(&actions, 1, 2), "stderr");
  // glibc 2.29 and later (Debian 11 and later), macOS 10.15 and later.
  check(posix_spawn_file_actions_addchdir_np(&actions, folder.c_str()), "chdir");
  std::string program_arg = options.gnuplot;
  std::string script_arg = script;
  char* const argv[] = {program_arg.data(), script_arg.data(), nullptr};
  pid_t child = 0;
  // posix_spawnp looks a bare name up on PATH and takes a name with a slash as a path.
  check(posix_spawnp(&child, options.gnuplot.c_str(), &actions, nullptr, argv, environ),
        options.gnuplot.c_str());
  int status = 0;
  while (true) {
    const pid_t done = ::waitpid(child, &status, WNOHANG);
    if (done == child) break;
    if (done < 0 && errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    if (stop_requested(options)) {
      ::kill(child, SIGTERM);
      while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
      }
      throw PlotInterrupted();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // A Ctrl-C on a terminal reaches gnuplot too: its death then is the interruption.
  if (stop_requested(options)) throw PlotInterrupted();
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

void run_gnuplot_script(const PlotOptions& options, const std::string& dir, const std::string& script,
                        const std::vector<std::string>& expected_files) {
  const std::string folder = fs::absolute(dir).string();
  const std::string log = folder + "/gnuplot.log";
  const int status = run(options, folder, script, log);
  const std::string said = gnuplot_said(log, script);
  const std::string head = "PlotOptions::gnuplot = " + options.gnuplot + ": ";
  if (status != 0) {
    throw InputError(head + "failed with status " + std::to_string(status) + " on " + script +
                     (said.empty() ? " and printed nothing" : ": " + said) + "; no figure was written");
  }
  for (const std::string& file : expected_files) {
    std::error_code ec;
    if (fs::file_size(folder + "/" + file, ec) == 0 || ec) {
      throw InputError(head + "exited with status 0 but did not draw " + file +
                       (said.empty() ? "" : ": " + said) + "; no figure was written");
    }
  }
  std::error_code ec;
  fs::remove(log, ec);
}

std::string gnuplot_quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string gnuplot_terminal(const std::string& format, int width, int height) {
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  if (format == "png") return "set terminal png enhanced size " + size + " font 'DejaVuSans,9' background '#ffffff'\n";
  return "set terminal svg enhanced size " + size + " font 'Sans,10' background '#ffffff'\n";
}

}  // namespace fopid
