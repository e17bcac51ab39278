#include "fopid/support/output_folder.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "fopid/support/atomic_file.hpp"
#include "fopid/support/errors.hpp"

namespace fopid {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& dir, const std::string& reason) {
  throw InputError(what + " = " + dir + ": cannot write: " + reason);
}

// A path inside the folder: relative, without "..", ".", empty parts or a line break (the
// manifest holds one path a line).
bool is_inside(const std::string& relative) {
  if (relative.empty() || relative.find('\n') != std::string::npos) return false;
  const fs::path p(relative);
  if (p.is_absolute()) return false;
  for (const fs::path& part : p) {
    if (part == ".." || part == "." || part.empty()) return false;
  }
  return true;
}

// SIGINT and SIGTERM held back while it lives: a Ctrl-C during commit() arrives after it.
class SignalsHeld {
 public:
  SignalsHeld() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    ::sigprocmask(SIG_BLOCK, &set, &previous_);
  }
  ~SignalsHeld() { ::sigprocmask(SIG_SETMASK, &previous_, nullptr); }
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;

 private:
  sigset_t previous_;
};

constexpr const char* kStagingPrefix = ".fopid_tune-staging-";
constexpr const char* kLockName = ".lock";

// Removes the staging folders in `dir` that no living process holds (output_folder.hpp).
void remove_stale_staging(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path staging = it->path();
    if (staging.filename().string().rfind(kStagingPrefix, 0) != 0) continue;
    if (!fs::is_directory(fs::symlink_status(staging, ec))) continue;
    const int fd = ::open((staging / kLockName).c_str(), O_RDWR | O_CLOEXEC);
    bool stale = false;
    if (fd >= 0) {
      stale = ::flock(fd, LOCK_EX | LOCK_NB) == 0;  // nobody holds it: its process is gone
      ::close(fd);
    } else {
      // No lock file: an earlier version's folder, or one a process is setting up this instant.
      const auto age = fs::file_time_type::clock::now() - fs::last_write_time(staging, ec);
      stale = !ec && age > std::chrono::minutes(1);
    }
    if (stale) fs::remove_all(staging, ec);
    ec.clear();
  }
}

std::vector<std::string> read_manifest(const std::string& path) {
  std::vector<std::string> entries;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') entries.push_back(line);
  }
  return entries;
}

}  // namespace

std::string OutputFolder::manifest_path(const std::string& dir, const std::string& kind) {
  return (fs::path(dir) / (".fopid_tune-" + kind + "-files")).string();
}

OutputFolder::OutputFolder(std::string dir, std::string kind, std::string what)
    : dir_(std::move(dir)), kind_(std::move(kind)), what_(std::move(what)) {
  if (dir_.empty()) fail(what_, "\"\"", "no folder name");
  // A link to a folder is followed (a dangling one's target is made); a device, a FIFO or a file
  // is refused (atomic_file.hpp).
  check_folder_path(dir_, what_);
  shown_ = dir_;
  std::string trimmed = dir_;
  while (trimmed.size() > 1 && trimmed.back() == '/') trimmed.pop_back();
  dir_ = resolve_output_path(trimmed, what_);
  std::error_code ec;
  // The folders that do not exist yet, to remove them again if nothing is committed.
  fs::path absolute = fs::absolute(dir_, ec).lexically_normal();
  if (!absolute.has_filename()) absolute = absolute.parent_path();  // "out/" is "out"
  for (fs::path p = absolute; !p.empty() && !fs::exists(fs::symlink_status(p, ec)); p = p.parent_path()) {
    created_.push_back(p.string());
    if (p == p.parent_path()) break;
  }
  fs::create_directories(dir_, ec);
  if (ec) fail(what_, shown_, ec.message());
  if (!fs::is_directory(dir_, ec)) fail(what_, shown_, "not a folder");
  remove_stale_staging(dir_);
  std::string pattern = (fs::absolute(dir_) / (std::string(kStagingPrefix) + "XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    const std::string reason = std::strerror(errno);
    discard();
    fail(what_, shown_, reason);
  }
  staging_ = pattern;
  lock_fd_ = ::open((fs::path(staging_) / kLockName).c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX) != 0) {
    const std::string reason = std::strerror(errno);
    discard();
    fail(what_, shown_, reason);
  }
}

OutputFolder::~OutputFolder() {
  if (!committed_) discard();
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void OutputFolder::discard() noexcept {
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);
  // Innermost first; a folder that is not empty (someone else wrote into it) stays.
  for (const std::string& folder : created_) fs::remove(folder, ec);
}

void OutputFolder::write(const std::string& relative, std::string_view content) {
  if (!is_inside(relative)) throw std::logic_error("OutputFolder::write: bad path \"" + relative + "\"");
  write_file_atomically((fs::path(staging_) / relative).string(), content, what_);
  files_.push_back(relative);
}

void OutputFolder::add(const std::string& relative) {
  std::error_code ec;
  if (!is_inside(relative) || !fs::is_regular_file(fs::path(staging_) / relative, ec)) {
    throw std::logic_error("OutputFolder::add: no file \"" + relative + "\" in the staging folder");
  }
  files_.push_back(relative);
}

void OutputFolder::commit() {
  const SignalsHeld held;
  const fs::path dir(dir_);
  std::error_code ec;
  // Every target is checked before the first file moves, so that a refusal moves none. A target
  // that is a link is written through (the link stays); one that is not a regular file (a
  // folder, a device, a FIFO) is refused rather than replaced.
  std::vector<fs::path> targets;
  for (const std::string& file : files_) {
    const fs::path target = resolve_output_path((dir / file).string(), what_);
    if (fs::is_directory(target, ec)) fail(what_, shown_, (dir / file).string() + " is a folder");
    check_replaceable_file(target.string(), what_);
    targets.push_back(target);
    for (fs::path part = fs::path(file).parent_path(); !part.empty(); part = part.parent_path()) {
      if (fs::exists(dir / part, ec) && !fs::is_directory(dir / part, ec)) {
        fail(what_, shown_, (dir / part).string() + " is not a folder");
      }
    }
  }
  const std::string manifest = manifest_path(dir_, kind_);
  const std::vector<std::string> old_files = read_manifest(manifest);
  for (std::size_t i = 0; i < files_.size(); ++i) {
    const fs::path& target = targets[i];
    const fs::path staged = fs::path(staging_) / files_[i];
    fs::create_directories(target.parent_path(), ec);
    if (ec) fail(what_, shown_, "cannot create folder " + target.parent_path().string() + ": " + ec.message());
    fs::rename(staged, target, ec);
    if (ec == std::errc::cross_device_link) {  // a link to another file system: copied there
      std::ifstream in(staged, std::ios::binary);
      const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      write_file_atomically(target.string(), content, what_);
      ec.clear();
    }
    if (ec) fail(what_, shown_, target.string() + ": " + ec.message());
  }
  std::string text = "# The files fopid_tune " + kind_ +
                     " wrote into this folder. The next fopid_tune " + kind_ +
                     " into it replaces them\n# and removes those it does not write again; "
                     "files not listed here are never touched.\n";
  for (const std::string& file : files_) text += file + "\n";
  write_file_atomically(manifest, text, what_);

  const std::set<std::string> written(files_.begin(), files_.end());
  for (const std::string& old : old_files) {
    if (!is_inside(old) || written.count(old) > 0) continue;
    const fs::path stale = dir / old;
    if (fs::is_directory(fs::symlink_status(stale, ec))) continue;
    if (!fs::remove(stale, ec)) continue;
    // Folders left empty by the removal (data/), up to DIR.
    for (fs::path part = fs::path(old).parent_path(); !part.empty(); part = part.parent_path()) {
      if (!fs::is_empty(dir / part, ec) || ec) break;
      fs::remove(dir / part, ec);
    }
  }
  fs::remove_all(staging_, ec);
  committed_ = true;
}

}  // namespace fopid
