// Outputs (src/support/atomic_file.cpp): written through symbolic links, never over a device,
// a FIFO or a folder, permission bits kept, no temporary left behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include "fopid/support/atomic_file.hpp"
#include "fopid/support/errors.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing_support::names_in;
using testing_support::read_file;
using testing_support::TempDir;
using testing_support::write_file;

TEST(AtomicFile, WritesThroughASymbolicLinkToItsTargetAndKeepsTheLink) {
  TempDir dir;
  fs::create_directories(dir.file("real"));
  fs::create_directories(dir.file("links"));
  write_file(dir.file("real/target.json"), "old\n");
  fs::create_symlink("../real/target.json", dir.file("links/link.json"));  // relative to its folder
  write_file_atomically(dir.file("links/link.json"), "new\n", "--out");
  EXPECT_TRUE(fs::is_symlink(dir.file("links/link.json")));
  EXPECT_EQ(read_file(dir.file("real/target.json")), "new\n");
  // The temporary was made beside the target (one file system, an atomic rename) and is gone.
  EXPECT_EQ(names_in(dir.file("real")), std::vector<std::string>{"target.json"});
  EXPECT_EQ(names_in(dir.file("links")), std::vector<std::string>{"link.json"});
}

TEST(AtomicFile, FollowsAChainOfLinksAndCreatesADanglingLinksTarget) {
  TempDir dir;
  fs::create_symlink(dir.file("b.json"), dir.file("a.json"));
  fs::create_symlink("sub/c.json", dir.file("b.json"));  // c.json and sub/ do not exist yet
  write_file_atomically(dir.file("a.json"), "through two links\n", "--out");
  EXPECT_EQ(read_file(dir.file("sub/c.json")), "through two links\n");
  EXPECT_TRUE(fs::is_symlink(dir.file("a.json")));
  EXPECT_TRUE(fs::is_symlink(dir.file("b.json")));
  EXPECT_EQ(resolve_output_path(dir.file("a.json"), "--out"),
            (fs::canonical(dir.path()) / "sub" / "c.json").string());
}

TEST(AtomicFile, RefusesALinkLoop) {
  TempDir dir;
  fs::create_symlink(dir.file("b"), dir.file("a"));
  fs::create_symlink(dir.file("a"), dir.file("b"));
  EXPECT_THAT([&] { write_file_atomically(dir.file("a"), "x", "--export"); },
              ThrowsMessage<InputError>(HasSubstr("--export = " + dir.file("a") +
                                                  ": cannot write: too many levels of symbolic links")));
}

TEST(AtomicFile, RefusesAFifoAndLeavesItAsItWas) {
  TempDir dir;
  ASSERT_EQ(::mkfifo(dir.file("pipe").c_str(), 0644), 0);
  fs::create_symlink(dir.file("pipe"), dir.file("link_to_pipe"));
  for (const std::string& path : {dir.file("pipe"), dir.file("link_to_pipe")}) {
    EXPECT_THAT([&] { write_file_atomically(path, "x", "--out"); },
                ThrowsMessage<InputError>(HasSubstr("--out = " + path +
                                                    ": cannot write: is a FIFO (named pipe), not a regular file")));
    EXPECT_THAT([&] { check_writable_file(path, "--markdown"); },
                ThrowsMessage<InputError>(HasSubstr("--markdown = " + path + ": cannot write: is a FIFO")));
  }
  EXPECT_EQ(fs::status(dir.file("pipe")).type(), fs::file_type::fifo);
  EXPECT_EQ(names_in(dir.path()), (std::vector<std::string>{"link_to_pipe", "pipe"}));
}

TEST(AtomicFile, RefusesACharacterDeviceAndLeavesIt) {
  if (::geteuid() != 0) GTEST_SKIP() << "making a device (mknod) needs root";
  TempDir dir;
  ASSERT_EQ(::mknod(dir.file("mynull").c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);  // as /dev/null
  EXPECT_THAT([&] { write_file_atomically(dir.file("mynull"), "x", "--out"); },
              ThrowsMessage<InputError>(HasSubstr("is a character device, not a regular file")));
  EXPECT_THAT([&] { ensure_writable_directory(dir.file("mynull"), "--plot"); },
              ThrowsMessage<InputError>(HasSubstr("--plot = " + dir.file("mynull") +
                                                  ": cannot write: is a character device, not a folder")));
  EXPECT_EQ(fs::status(dir.file("mynull")).type(), fs::file_type::character);
}

TEST(AtomicFile, AReplacedFileKeepsItsPermissionBits) {
  TempDir dir;
  write_file(dir.file("private.json"), "old\n");
  fs::permissions(dir.file("private.json"), fs::perms::owner_read | fs::perms::owner_write);
  write_file_atomically(dir.file("private.json"), "new\n", "--out");
  EXPECT_EQ(fs::status(dir.file("private.json")).permissions() & fs::perms::mask,
            fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(read_file(dir.file("private.json")), "new\n");
}

TEST(AtomicFile, FoldersAndFolderNamesAreRefusedAsFiles) {
  TempDir dir;
  fs::create_directories(dir.file("folder"));
  EXPECT_THAT([&] { write_file_atomically(dir.file("folder"), "x", "--out"); },
              ThrowsMessage<InputError>(HasSubstr("cannot write: is a folder")));
  for (const std::string& name : {dir.file("new/"), dir.file("new/."), dir.file("new/..")}) {
    EXPECT_THAT([&] { check_writable_file(name, "--out"); },
                ThrowsMessage<InputError>(HasSubstr("cannot write: names a folder, not a file"))) << name;
  }
}

TEST(AtomicFile, AnOutputFolderMayBeALinkToAFolderButNotAFile) {
  TempDir dir;
  fs::create_directories(dir.file("real_folder"));
  fs::create_directory_symlink(dir.file("real_folder"), dir.file("folder_link"));
  ensure_writable_directory(dir.file("folder_link/"), "--out");
  EXPECT_TRUE(fs::is_symlink(dir.file("folder_link")));
  EXPECT_TRUE(fs::is_empty(dir.file("real_folder")));  // the probe file is gone
  fs::create_symlink(dir.file("made_by_link"), dir.file("dangling_folder_link"));
  ensure_writable_directory(dir.file("dangling_folder_link"), "--out");
  EXPECT_TRUE(fs::is_directory(dir.file("made_by_link")));
  write_file(dir.file("a_file"), "x");
  fs::create_symlink(dir.file("a_file"), dir.file("file_link"));
  EXPECT_THAT([&] { ensure_writable_directory(dir.file("file_link"), "--out"); },
              ThrowsMessage<InputError>(HasSubstr("cannot write: is a regular file, not a folder")));
  EXPECT_EQ(read_file(dir.file("a_file")), "x");
}

TEST(AtomicFile, OnePathHasOneIdentityWhateverTheLinksDotsAndSlashes) {
  TempDir dir;
  fs::create_directories(dir.file("d/e"));
  fs::create_directory_symlink(dir.file("d"), dir.file("d_link"));
  fs::create_symlink(dir.file("d/x.json"), dir.file("x_link.json"));  // dangling until written
  const std::string x = resolve_output_path(dir.file("d/x.json"), "--out");
  EXPECT_EQ(resolve_output_path(dir.file("d/e/../x.json"), "--out"), x);
  EXPECT_EQ(resolve_output_path(dir.file("d_link/x.json"), "--out"), x);
  EXPECT_EQ(resolve_output_path(dir.file("d/./x.json"), "--out"), x);
  EXPECT_EQ(resolve_output_path(dir.file("x_link.json"), "--out"), x);
  EXPECT_NE(resolve_output_path(dir.file("d/y.json"), "--out"), x);
}

}  // namespace
}  // namespace fopid
