#include "mesoscan/util/file.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <fstream>
#include <sstream>

#include "mesoscan/util/error.h"

namespace mesoscan {
namespace fs = std::filesystem;

namespace {

// A fresh temporary beside `path`: ".tmp<pid>_<n>_<name>" (what
// RemoveStaleTemporaries recognises), the extension kept last because image
// writers pick the format from it.
fs::path TemporaryBeside(const fs::path& path, const fs::path& parent) {
  static std::atomic<int> counter{0};
  return parent / (".tmp" + std::to_string(::getpid()) + "_" +
                   std::to_string(counter++) + "_" + path.filename().string());
}

}  // namespace

void WriteAtomically(const fs::path& path,
                     const std::function<void(const fs::path&)>& write) {
  const fs::path temp = TemporaryBeside(path, path.parent_path());
  try {
    write(temp);
    std::error_code ec;
    fs::rename(temp, path, ec);
    Require(!ec, path.string(), "cannot write: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw;
  }
}

void WriteFolderAtomically(const fs::path& dir,
                           const std::function<void(const fs::path&)>& write) {
  fs::path parent = dir.parent_path();
  if (parent.empty()) parent = ".";
  EnsureDirectory(parent);
  const fs::path stage = TemporaryBeside(dir, parent);
  std::error_code ec;
  try {
    fs::remove_all(stage, ec);
    EnsureDirectory(stage);
    write(stage);
    if (!fs::exists(dir)) {
      fs::rename(stage, dir, ec);
      Require(!ec, dir.string(), "cannot write: " + ec.message());
      return;
    }
    Require(fs::is_directory(dir), dir.string(),
            "exists and is not a directory");
    // Renames within a filesystem need no room; only a folder in the way
    // can stop one, so look before moving anything.
    for (const auto& e : fs::directory_iterator(stage)) {
      const fs::path target = dir / e.path().filename();
      Require(!fs::is_directory(target), target.string(),
              "is a folder; cannot replace it with a file");
    }
    for (const auto& e : fs::directory_iterator(stage)) {
      fs::rename(e.path(), dir / e.path().filename(), ec);
      Require(!ec, (dir / e.path().filename()).string(),
              "cannot write: " + ec.message());
    }
    fs::remove(stage, ec);
  } catch (...) {
    fs::remove_all(stage, ec);
    throw;
  }
}

namespace {

// The pid in a temporary's name ".tmp<pid>_<n>_<name>", or -1.
long TemporaryPid(const std::string& name) {
  if (name.rfind(".tmp", 0) != 0) return -1;
  std::size_t i = 4;
  long pid = 0;
  while (i < name.size() && name[i] >= '0' && name[i] <= '9' && i < 14)
    pid = pid * 10 + (name[i++] - '0');
  if (i == 4 || i >= name.size() || name[i] != '_') return -1;
  std::size_t j = i + 1;
  while (j < name.size() && name[j] >= '0' && name[j] <= '9') ++j;
  if (j == i + 1 || j >= name.size() || name[j] != '_') return -1;
  return pid;
}

}  // namespace

void RemoveStaleTemporaries(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const long pid = TemporaryPid(e.path().filename().string());
    // Only a dead process's: a live one may be writing it now.
    if (pid > 0 && pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH)
      fs::remove(e.path(), ec);
  }
}

void WriteTextFile(const fs::path& path, const std::string& text) {
  WriteAtomically(path, [&](const fs::path& temp) {
    std::ofstream out(temp, std::ios::binary);
    Require(static_cast<bool>(out), path.string(), "cannot open for writing");
    out << text;
    out.close();
    Require(static_cast<bool>(out), path.string(), "write failed");
  });
}

std::string ReadTextFile(const fs::path& path) {
  std::error_code ec;
  Require(!fs::is_directory(path, ec), path.string(),
          "is a folder, not a file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  Require(static_cast<bool>(in), path.string(), "cannot open for reading");
  // One allocation of the file's size (a 160 MB array is read whole).
  const std::streamoff size = in.tellg();
  Require(size >= 0, path.string(), "cannot be read");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  in.read(bytes.data(), size);
  Require(in.gcount() == size, path.string(), "could not be read whole");
  return bytes;
}

void EnsureDirectory(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    Require(fs::is_directory(dir, ec), dir.string(),
            "exists and is not a directory");
    return;
  }
  fs::create_directories(dir, ec);
  Require(!ec, dir.string(), "cannot create directory: " + ec.message());
}

}  // namespace mesoscan
