// Input files (src/support/input_file.cpp): regular files and pipes are read, devices, folders and
// sockets refused, a size cap, and a pipe that stays silent refused after the wait instead of
// hanging.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "fopid/support/errors.hpp"
#include "fopid/support/input_file.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing_support::TempDir;
using testing_support::write_file;

constexpr double kShortWait_s = 0.2;

TEST(InputFile, ReadsARegularFileAndALinkToIt) {
  TempDir dir;
  write_file(dir.file("a.json"), "{\"x\": 1}\n");
  std::filesystem::create_symlink(dir.file("a.json"), dir.file("link.json"));
  EXPECT_EQ(read_input_file(dir.file("a.json")), "{\"x\": 1}\n");
  EXPECT_EQ(read_input_file(dir.file("link.json")), "{\"x\": 1}\n");
  EXPECT_EQ(read_json_file(dir.file("a.json"))["x"], 1);
}

TEST(InputFile, RefusesWhatIsNoFile) {
  TempDir dir;
  EXPECT_THAT([&] { read_input_file(dir.file("missing.json")); },
              ThrowsMessage<InputError>(dir.file("missing.json") + ": file not found"));
  EXPECT_THAT([&] { read_input_file(dir.path().string()); },
              ThrowsMessage<InputError>(dir.path().string() + ": is a directory, not a JSON file"));
  for (const char* device : {"/dev/zero", "/dev/urandom", "/dev/null"}) {
    EXPECT_THAT([&] { read_input_file(device); },
                ThrowsMessage<InputError>(std::string(device) +
                                          ": is a character device, not a JSON file (an input must be a regular "
                                          "file or a pipe such as <(cat x.json))"));
  }
  const std::string socket_path = dir.file("s");
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  socket_path.copy(address.sun_path, sizeof address.sun_path - 1);
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  EXPECT_THAT([&] { read_input_file(socket_path); }, ThrowsMessage<InputError>(HasSubstr(": is a socket, not a")));
  ::close(fd);
}

TEST(InputFile, RefusesAFileAboveTheCapBeforeReadingIt) {
  TempDir dir;
  {
    // Sparse: the size without the bytes.
    std::ofstream out(dir.file("huge.json"), std::ios::binary);
    out.seekp(static_cast<std::streamoff>(kMaxInputFileBytes));
    out.put('}');
  }
  EXPECT_THAT([&] { read_input_file(dir.file("huge.json")); },
              ThrowsMessage<InputError>(dir.file("huge.json") + ": " + std::to_string(kMaxInputFileBytes + 1) +
                                        " bytes, more than an input file may have (268435456 bytes, 256 MiB)"));
  // Exactly at the cap is read.
  std::filesystem::resize_file(dir.file("huge.json"), kMaxInputFileBytes);
  EXPECT_EQ(read_input_file(dir.file("huge.json")).size(), kMaxInputFileBytes);
}

TEST(InputFile, ReadsAPipeToItsEnd) {
  // As bash's <(...) hands one over: /dev/fd/N of a pipe whose writer may be done already.
  int ends[2];
  ASSERT_EQ(::pipe(ends), 0);
  std::thread writer([&] {
    for (int i = 0; i < 3; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      ASSERT_EQ(::write(ends[1], "abc", 3), 3);
    }
    ::close(ends[1]);
  });
  const std::string text = read_input_file("/dev/fd/" + std::to_string(ends[0]), "JSON file", 30.0);
  writer.join();
  ::close(ends[0]);
  EXPECT_EQ(text, "abcabcabc");
}

TEST(InputFile, AFifoNobodyWritesToIsRefusedAfterTheWait) {
  TempDir dir;
  ASSERT_EQ(::mkfifo(dir.file("fifo").c_str(), 0644), 0);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THAT([&] { read_input_file(dir.file("fifo"), "JSON file", kShortWait_s); },
              ThrowsMessage<InputError>(dir.file("fifo") +
                                        ": a pipe or FIFO that nothing was written to within 0.2 s (start its "
                                        "writer first, or give a regular file)"));
  // It waited: the refusal is not of an empty file read at once (poll's own clock may end the
  // wait a fraction of a millisecond before this one has seen 200 ms pass).
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(190));
}

TEST(InputFile, AFifoIsReadOnceAWriterComesAndAWriterThatFallsSilentIsRefused) {
  TempDir dir;
  const std::string fifo = dir.file("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  std::thread late([&] {
    const int fd = ::open(fifo.c_str(), O_WRONLY);  // waits for the reader
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::write(fd, "{}", 2), 2);
    ::close(fd);
  });
  EXPECT_EQ(read_input_file(fifo, "JSON file", 30.0), "{}");
  late.join();
  // A writer that keeps the pipe open and sends nothing more.
  std::atomic<bool> done{false};
  std::thread silent([&] {
    const int fd = ::open(fifo.c_str(), O_WRONLY);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::write(fd, "{", 1), 1);
    while (!done.load()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ::close(fd);
  });
  EXPECT_THAT([&] { read_input_file(fifo, "JSON file", kShortWait_s); },
              ThrowsMessage<InputError>(HasSubstr("a pipe or FIFO that nothing more was written to within 0.2 s")));
  done.store(true);
  silent.join();
}

}  // namespace
}  // namespace fopid
