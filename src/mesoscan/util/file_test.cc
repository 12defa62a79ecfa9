#include "mesoscan/util/file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>

#include "mesoscan/util/error.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

TEST(FileTest, TextRoundTrip) {
  const fs::path dir = FreshTempDir("roundtrip");
  WriteTextFile(dir / "a.txt", "hello\nworld");
  EXPECT_EQ(ReadTextFile(dir / "a.txt"), "hello\nworld");
}

TEST(FileTest, FailedWriteLeavesOldFileAndNoTemporary) {
  const fs::path dir = FreshTempDir("failed");
  WriteTextFile(dir / "a.txt", "old");
  EXPECT_THROW(WriteAtomically(dir / "a.txt",
                               [](const fs::path& temp) {
                                 WriteTextFile(temp, "half");
                                 throw std::runtime_error("interrupted");
                               }),
               std::runtime_error);
  EXPECT_EQ(ReadTextFile(dir / "a.txt"), "old");
  int files = 0;
  for (auto& entry : fs::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

// A temporary of a killed writer goes; this process's own, a live
// process's and files that only look alike stay.
TEST(FileTest, StaleTemporariesOfDeadProcessesAreRemoved) {
  const fs::path dir = FreshTempDir("stale");
  // Pid 2^22 + 1 is above Linux's pid_max limit, so no process has it.
  const std::string dead = ".tmp4194305_0_pattern_0003.png";
  const std::string mine =
      ".tmp" + std::to_string(::getpid()) + "_7_pattern_0004.png";
  const std::string live = ".tmp1_0_white.png";  // init lives
  for (const std::string& name :
       {dead, mine, live, std::string(".tmpx_0_a.png"),
        std::string("pattern_0001.png")})
    WriteTextFile(dir / name, "x");
  RemoveStaleTemporaries(dir);
  EXPECT_FALSE(fs::exists(dir / dead));
  for (const std::string& name : {mine, live, std::string(".tmpx_0_a.png"),
                                  std::string("pattern_0001.png")})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
}

TEST(FileTest, MissingFileNamesThePath) {
  try {
    ReadTextFile("/nonexistent/x.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.txt"),
              std::string::npos);
  }
}

TEST(FileTest, AFolderOrAnEmptyFileIsReadAsSuch) {
  const fs::path dir = FreshTempDir("read_folder");
  try {
    ReadTextFile(dir);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos);
  }
  { std::ofstream(dir / "empty.txt"); }
  EXPECT_EQ(ReadTextFile(dir / "empty.txt"), "");
  // A large file is read whole.
  const std::string big(3 << 20, 'x');
  WriteTextFile(dir / "big.txt", big);
  EXPECT_EQ(ReadTextFile(dir / "big.txt"), big);
}

TEST(FileTest, EnsureDirectoryRejectsFile) {
  const fs::path dir = FreshTempDir("ensure");
  WriteTextFile(dir / "f", "x");
  EXPECT_THROW(EnsureDirectory(dir / "f"), InputError);
  EnsureDirectory(dir / "sub" / "deeper");
  EXPECT_TRUE(fs::is_directory(dir / "sub" / "deeper"));
}

}  // namespace
}  // namespace mesoscan
