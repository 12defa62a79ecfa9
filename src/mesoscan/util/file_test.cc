#include "mesoscan/util/file.h"

#include <gtest/gtest.h>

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

TEST(FileTest, MissingFileNamesThePath) {
  try {
    ReadTextFile("/nonexistent/x.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.txt"),
              std::string::npos);
  }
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
