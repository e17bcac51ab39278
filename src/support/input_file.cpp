#include "fopid/support/input_file.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fopid/support/errors.hpp"
#include "fopid/support/utf8.hpp"
#include "support/json_reader.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

[[noreturn]] void refuse(const std::string& path, const std::string& rule) { throw InputError(path + ": " + rule); }

// Throws unless `mode` is a regular file or a pipe: what an input may be.
void check_kind(const std::string& path, mode_t mode, std::string_view expected) {
  const std::string not_expected = ", not a " + std::string(expected);
  if (S_ISREG(mode) || S_ISFIFO(mode)) return;
  if (S_ISDIR(mode)) refuse(path, "is a directory" + not_expected);
  const std::string rule = " (an input must be a regular file or a pipe such as <(cat x.json))";
  if (S_ISCHR(mode)) refuse(path, "is a character device" + not_expected + rule);
  if (S_ISBLK(mode)) refuse(path, "is a block device" + not_expected + rule);
  if (S_ISSOCK(mode)) refuse(path, "is a socket" + not_expected + rule);
  refuse(path, "is a special file" + not_expected + rule);
}

[[noreturn]] void too_large(const std::string& path, const std::string& size) {
  refuse(path, size + "more than an input file may have (" + std::to_string(kMaxInputFileBytes) + " bytes, " +
                   std::to_string(kMaxInputFileBytes >> 20) + " MiB)");
}

class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// Waits until `fd` has data or its writer hung up, for at most `timeout_ms`. True if the writer
// hung up.
bool wait_for_writer(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeout_ms);
  return ready > 0 && (p.revents & POLLHUP) != 0 && (p.revents & POLLIN) == 0;
}

}  // namespace

std::string read_input_file(const std::string& path, std::string_view expected, double wait_s) {
  struct stat named {};
  if (::stat(path.c_str(), &named) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) refuse(path, "file not found");
    refuse(path, std::string("cannot be read: ") + std::strerror(errno));
  }
  check_kind(path, named.st_mode, expected);
  if (S_ISREG(named.st_mode) && static_cast<std::size_t>(named.st_size) > kMaxInputFileBytes) {
    too_large(path, std::to_string(named.st_size) + " bytes, ");
  }
  // Non-blocking, so that opening a FIFO without a writer returns at once instead of waiting.
  const Descriptor fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  if (fd.get() < 0) refuse(path, std::string("cannot be read: ") + std::strerror(errno));
  struct stat opened {};
  if (::fstat(fd.get(), &opened) != 0) refuse(path, std::string("cannot be read: ") + std::strerror(errno));
  check_kind(path, opened.st_mode, expected);  // what was opened, in case the path changed since
  const bool pipe = S_ISFIFO(opened.st_mode);

  std::string content;
  if (!pipe) content.reserve(static_cast<std::size_t>(opened.st_size));
  const auto silence = std::chrono::duration<double>(wait_s);
  auto deadline = std::chrono::steady_clock::now() + silence;
  bool writer_seen = !pipe;  // a regular file's end is its end
  char buffer[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd.get(), buffer, sizeof buffer);
    if (n > 0) {
      writer_seen = true;
      content.append(buffer, static_cast<std::size_t>(n));
      if (content.size() > kMaxInputFileBytes) too_large(path, "");
      deadline = std::chrono::steady_clock::now() + silence;
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    const bool waiting = n < 0 && errno == EAGAIN;  // a writer has the pipe open: data to come
    if (n < 0 && !waiting) refuse(path, std::string("cannot be read: ") + std::strerror(errno));
    writer_seen = writer_seen || waiting;
    if (n == 0 && writer_seen) break;  // the end of the file, or the writer closed the pipe
    // A pipe that no writer has opened yet, or whose writer is silent: wait, but not for ever.
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      refuse(path, std::string(content.empty() ? "a pipe or FIFO that nothing was written to"
                                               : "a pipe or FIFO that nothing more was written to") +
                       " within " + format_double(wait_s) +
                       " s (start its writer first, or give a regular file)");
    }
    if (wait_for_writer(fd.get(), static_cast<int>(left.count()))) writer_seen = true;  // came and went
  }
  return content;
}

nlohmann::json read_json_file(const std::string& path) {
  const std::string text = read_input_file(path, "JSON file");
  if (trim(text).empty()) throw InputError(path + ": file is empty (expected JSON)");
  try {
    return parse_json_text(text, path);
  } catch (const nlohmann::json::out_of_range& e) {
    // A number too large for a double ("1e999"): nlohmann names the number but not where it is.
    std::string what = e.what();
    const auto quote = what.find('\'');
    const std::string number =
        quote == std::string::npos ? "" : what.substr(quote + 1, what.rfind('\'') - quote - 1);
    const auto at = number.empty() ? std::string::npos : text.find(number);
    std::string place;
    if (at != std::string::npos) {
      const auto line_start = text.rfind('\n', at);
      const auto line =
          1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
      const auto column = at - (line_start == std::string::npos ? 0 : line_start + 1) + 1;
      place = " at line " + std::to_string(line) + ", column " + std::to_string(column);
    }
    throw InputError(path + ": not valid JSON: number " + number + place +
                     " is out of range (numbers must be finite)");
  } catch (const nlohmann::json::exception& e) {
    // nlohmann's message says where ("parse error at line 3, column 5: ...") after an id in
    // brackets that means nothing to a user.
    std::string what = e.what();
    const auto pos = what.find("] ");
    // Its "last read" excerpt quotes the bytes as they are, which need not be UTF-8.
    throw InputError(path + ": not valid JSON: " +
                     escape_invalid_utf8(pos == std::string::npos ? what : what.substr(pos + 2)));
  }
}

}  // namespace fopid
