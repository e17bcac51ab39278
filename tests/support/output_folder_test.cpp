// OutputFolder (support/output_folder.hpp): a set of files appears in its folder at once or not
// at all, and a reused folder loses exactly the files an earlier run of the same kind wrote
// there and this one did not.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>

#include <sys/stat.h>

#include "fopid/support/errors.hpp"
#include "fopid/support/output_folder.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing_support::read_file;
using testing_support::TempDir;
using testing_support::write_file;

// The names in `dir` (recursively, relative), hidden ones included.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) names.push_back(fs::relative(entry.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(OutputFolder, NothingIsInTheFolderBeforeTheCommitAndEverythingAfterIt) {
  TempDir tmp;
  const std::string dir = tmp.file("out");
  OutputFolder folder(dir, "plot");
  folder.write("a.csv", "1\n");
  folder.write("data/b.csv", "2\n");
  write_file(folder.staging() + "/c.png", "png");  // made by another program
  folder.add("c.png");
  // Only the staging folder is there so far.
  std::vector<std::string> top;
  for (const auto& entry : fs::directory_iterator(dir)) top.push_back(entry.path().filename().string());
  ASSERT_EQ(top.size(), 1u);
  EXPECT_EQ(top[0].rfind(".fopid_tune-staging-", 0), 0u) << top[0];
  EXPECT_EQ(fs::path(folder.staging()).filename().string(), top[0]);
  folder.commit();
  EXPECT_EQ(listing(dir), (std::vector<std::string>{".fopid_tune-plot-files", "a.csv", "c.png", "data", "data/b.csv"}));
  EXPECT_EQ(read_file(dir + "/data/b.csv"), "2\n");
  const std::string manifest = read_file(OutputFolder::manifest_path(dir, "plot"));
  EXPECT_THAT(manifest, HasSubstr("\na.csv\ndata/b.csv\nc.png\n"));
}

TEST(OutputFolder, WithoutACommitTheFolderIsLeftAsItWas) {
  TempDir tmp;
  {
    OutputFolder folder(tmp.file("new/deeper"), "plot");
    folder.write("a.csv", "1\n");
  }
  EXPECT_FALSE(fs::exists(tmp.file("new"))) << "the folders it made are removed again";
  write_file(tmp.file("mine.txt"), "user");
  {
    OutputFolder folder(tmp.path().string(), "plot");
    folder.write("mine.txt", "replaced");
  }
  EXPECT_EQ(listing(tmp.path()), std::vector<std::string>{"mine.txt"});
  EXPECT_EQ(read_file(tmp.file("mine.txt")), "user");
}

TEST(OutputFolder, ASecondCommitRemovesOnlyTheStaleFilesOfItsKind) {
  TempDir tmp;
  const std::string dir = tmp.file("out");
  {
    OutputFolder first(dir, "simulate");
    first.write("circle.csv", "c1");
    first.write("line.csv", "l1");
    first.write("data/old.csv", "o");
    first.commit();
  }
  {
    OutputFolder other(dir, "plot");
    other.write("circle_path.png", "p");
    other.commit();
  }
  write_file(dir + "/notes.txt", "the user's");
  {
    OutputFolder second(dir, "simulate");
    second.write("circle.csv", "c2");
    second.commit();
  }
  EXPECT_EQ(listing(dir), (std::vector<std::string>{".fopid_tune-plot-files", ".fopid_tune-simulate-files",
                                                    "circle.csv", "circle_path.png", "notes.txt"}));
  EXPECT_EQ(read_file(dir + "/circle.csv"), "c2");
}

TEST(OutputFolder, AManifestCannotMakeItDeleteOutsideTheFolder) {
  TempDir tmp;
  const std::string dir = tmp.file("out");
  fs::create_directories(dir);
  write_file(tmp.file("precious.txt"), "keep");
  write_file(dir + "/.fopid_tune-plot-files", "../precious.txt\n" + tmp.file("precious.txt") + "\n./x\n");
  OutputFolder folder(dir, "plot");
  folder.write("a.png", "a");
  folder.commit();
  EXPECT_EQ(read_file(tmp.file("precious.txt")), "keep");
}

TEST(OutputFolder, ATargetThatIsAFolderIsRefusedBeforeAnyFileMoves) {
  TempDir tmp;
  const std::string dir = tmp.file("out");
  fs::create_directories(dir + "/b.csv");
  OutputFolder folder(dir, "plot");
  folder.write("a.csv", "1");
  folder.write("b.csv", "2");
  EXPECT_THAT([&] { folder.commit(); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("output folder = " + dir + ": cannot write: " + dir + "/b.csv is a folder")));
  EXPECT_FALSE(fs::exists(dir + "/a.csv"));
}

TEST(OutputFolder, AFolderThatCannotBeMadeIsAnInputError) {
  TempDir tmp;
  write_file(tmp.file("file"), "x");
  EXPECT_THAT([&] { OutputFolder folder(tmp.file("file"), "plot", "--plot"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("--plot = " + tmp.file("file") + ": cannot write")));
  EXPECT_THAT([&] { OutputFolder folder(tmp.file("file/sub"), "plot"); }, ::testing::Throws<InputError>());
  EXPECT_EQ(read_file(tmp.file("file")), "x");
}

// Links and what is not a regular file (issue 9, defect 1): a folder that is a link, and a file
// of it that is a link, are written through; a FIFO is refused, not replaced, and nothing moves.
TEST(OutputFolder, WritesThroughLinksAndRefusesAFifo) {
  TempDir tmp;
  fs::create_directories(tmp.file("real"));
  fs::create_directory_symlink(tmp.file("real"), tmp.file("out"));
  fs::create_directories(tmp.file("elsewhere"));
  fs::create_symlink(tmp.file("elsewhere/a.csv"), tmp.file("real/a.csv"));  // dangling until written
  {
    OutputFolder folder(tmp.file("out"), "simulate");
    folder.write("a.csv", "1\n");
    folder.write("b.csv", "2\n");
    folder.commit();
  }
  EXPECT_TRUE(fs::is_symlink(tmp.file("out")));
  EXPECT_TRUE(fs::is_symlink(tmp.file("real/a.csv")));
  EXPECT_EQ(read_file(tmp.file("elsewhere/a.csv")), "1\n");
  EXPECT_EQ(read_file(tmp.file("real/b.csv")), "2\n");

  ASSERT_EQ(::mkfifo(tmp.file("real/c.csv").c_str(), 0644), 0);
  OutputFolder folder(tmp.file("out"), "simulate");
  folder.write("b.csv", "changed\n");
  folder.write("c.csv", "3\n");
  EXPECT_THAT([&] { folder.commit(); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("is a FIFO (named pipe), not a regular file")));
  EXPECT_EQ(fs::status(tmp.file("real/c.csv")).type(), fs::file_type::fifo);
  EXPECT_EQ(read_file(tmp.file("real/b.csv")), "2\n");  // refused before the first file moved
}

TEST(OutputFolder, AFolderThatIsAFifoOrAFileIsRefused) {
  TempDir tmp;
  ASSERT_EQ(::mkfifo(tmp.file("pipe").c_str(), 0644), 0);
  write_file(tmp.file("file"), "x");
  EXPECT_THAT([&] { OutputFolder folder(tmp.file("pipe"), "plot"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("output folder = " + tmp.file("pipe") + ": cannot write: is a FIFO (named pipe), not a folder")));
  EXPECT_THAT([&] { OutputFolder folder(tmp.file("file"), "plot"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("is a regular file, not a folder")));
  EXPECT_EQ(read_file(tmp.file("file")), "x");
}

}  // namespace
}  // namespace fopid
