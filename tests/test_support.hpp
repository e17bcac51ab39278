#pragma once
// Helpers shared by the test files: temporary folders, running the CLI, reading files.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace fopid::testing_support {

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

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs `fopid_tune <arguments>` through the shell, capturing both streams.
inline CommandResult run_cli(const std::string& arguments, const std::string& stdin_text = "") {
  static int counter = 0;
  const std::string base = (std::filesystem::temp_directory_path() /
                            ("fopid-cli-" + std::to_string(::getpid()) + "-" + std::to_string(counter++)))
                               .string();
  write_file(base + ".in", stdin_text);
  const std::string command = std::string(FOPID_TUNE_BINARY) + " " + arguments + " <" + base +
                              ".in >" + base + ".out 2>" + base + ".err";
  const int status = std::system(command.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(base + ".out");
  r.err = read_file(base + ".err");
  for (const char* ext : {".in", ".out", ".err"}) std::filesystem::remove(base + ext);
  return r;
}

inline std::string source_path(const std::string& relative) {
  return std::string(FOPID_SOURCE_DIR) + "/" + relative;
}

}  // namespace fopid::testing_support
