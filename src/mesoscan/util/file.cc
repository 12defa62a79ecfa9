#include "mesoscan/util/file.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <sstream>

#include "mesoscan/util/error.h"

namespace mesoscan {
namespace fs = std::filesystem;

void WriteAtomically(const fs::path& path,
                     const std::function<void(const fs::path&)>& write) {
  static std::atomic<int> counter{0};
  // Keep the extension last: image writers pick the format from it.
  fs::path temp = path.parent_path() /
                  (".tmp" + std::to_string(::getpid()) + "_" +
                   std::to_string(counter++) + "_" + path.filename().string());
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
  std::ifstream in(path, std::ios::binary);
  Require(static_cast<bool>(in), path.string(), "cannot open for reading");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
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
