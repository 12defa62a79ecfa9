// Fresh temporary folders, unique per process so that tests run in parallel
// (ctest -j) never share one.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace mesoscan {

inline std::filesystem::path FreshTempDir(const std::string& name) {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("mesoscan_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace mesoscan
