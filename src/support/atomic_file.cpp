#include "fopid/support/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fopid/support/errors.hpp"

namespace fopid {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path, const std::string& reason) {
  throw InputError(what + " = " + path + ": cannot write: " + reason);
}

std::string kind_of(fs::file_type type) {
  switch (type) {
    case fs::file_type::regular: return "a regular file";
    case fs::file_type::directory: return "a folder";
    case fs::file_type::character: return "a character device";
    case fs::file_type::block: return "a block device";
    case fs::file_type::fifo: return "a FIFO (named pipe)";
    case fs::file_type::socket: return "a socket";
    default: return "a special file";
  }
}

void create_parent(const fs::path& target, const std::string& what, const std::string& path) {
  const fs::path parent = target.parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) fail(what, path, "cannot create folder " + parent.string() + ": " + ec.message());
  if (!fs::is_directory(parent, ec)) fail(what, path, parent.string() + " is not a folder");
}

// The resolved target of a file output, after every check that needs no writing; its folders
// are created.
fs::path checked_target(const std::string& path, const std::string& what) {
  if (path.empty()) fail(what, "\"\"", "no file name");
  std::error_code ec;
  if (fs::is_directory(path, ec)) fail(what, path, "is a folder");
  const fs::path name = fs::path(path).filename();
  if (name.empty() || name == "." || name == "..") fail(what, path, "names a folder, not a file");
  check_replaceable_file(path, what);
  const fs::path target(resolve_output_path(path, what));
  create_parent(target, what, path);
  return target;
}

// Creates `file` anew (a stale one of the same name is removed first), open for writing.
int create_exclusively(const fs::path& file, mode_t mode) {
  int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0 && errno == EEXIST) {
    ::unlink(file.c_str());
    fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  }
  return fd;
}

bool write_all(int fd, std::string_view content) {
  errno = 0;
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    content.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

}  // namespace

std::string resolve_output_path(const std::string& path, const std::string& what) {
  fs::path p(path);
  for (int links = 0;; ++links) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) break;
    if (links == 40) fail(what, path, "too many levels of symbolic links");
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) fail(what, path, "cannot read the link: " + ec.message());
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  // The folders: absolute, with their links, "." and ".." resolved as far as they exist.
  std::error_code ec;
  const fs::path parent = fs::weakly_canonical(fs::absolute(p, ec).parent_path(), ec);
  if (ec) return fs::absolute(p).lexically_normal().string();
  return (parent / p.filename()).string();
}

void check_replaceable_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  const fs::file_status status = fs::status(resolve_output_path(path, what), ec);
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    fail(what, path, "is " + kind_of(status.type()) + ", not a regular file (it is not replaced)");
  }
}

void write_file_atomically(const std::string& path, std::string_view content, const std::string& what) {
  const fs::path target = checked_target(path, what);
  // The temporary is in the target's folder, so that the rename is atomic (one file system);
  // the process id keeps concurrent runs that write the same file from sharing one.
  const fs::path temporary = target.string() + ".tmp." + std::to_string(::getpid());
  struct stat existing {};
  const bool replaces = ::stat(target.c_str(), &existing) == 0;
  const int fd = create_exclusively(temporary, 0666);  // the umask applies, as for a new file
  if (fd < 0) fail(what, path, std::strerror(errno));
  int error = 0;
  if (replaces && ::fchmod(fd, existing.st_mode & 07777) != 0) error = errno;
  if (error == 0 && !write_all(fd, content)) error = errno != 0 ? errno : EIO;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(temporary.c_str());
    fail(what, path, std::string("write failed: ") + std::strerror(error));
  }
  if (::rename(temporary.c_str(), target.c_str()) != 0) {
    const int rename_error = errno;
    ::unlink(temporary.c_str());
    fail(what, path, std::strerror(rename_error));
  }
}

void check_writable_file(const std::string& path, const std::string& what) {
  const fs::path target = checked_target(path, what);
  const fs::path probe = target.string() + ".probe." + std::to_string(::getpid());
  const int fd = create_exclusively(probe, 0600);
  if (fd < 0) fail(what, path, std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

namespace {

// "out/" is the folder "out"; its links are looked at without the '/'.
std::string without_final_slashes(std::string dir) {
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  return dir;
}

}  // namespace

void check_folder_path(const std::string& dir, const std::string& what) {
  if (dir.empty()) fail(what, "\"\"", "no folder name");
  std::error_code ec;
  const fs::file_status status = fs::status(resolve_output_path(without_final_slashes(dir), what), ec);
  if (fs::exists(status) && !fs::is_directory(status)) {
    fail(what, dir, "is " + kind_of(status.type()) + ", not a folder");
  }
}

void ensure_writable_directory(const std::string& dir, const std::string& what) {
  check_folder_path(dir, what);
  const fs::path folder(resolve_output_path(without_final_slashes(dir), what));
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) fail(what, dir, ec.message());
  if (!fs::is_directory(folder, ec)) fail(what, dir, "not a folder");
  const fs::path probe = folder / (".fopid-write-test." + std::to_string(::getpid()));
  const int fd = create_exclusively(probe, 0600);
  if (fd < 0) fail(what, dir, std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace fopid
