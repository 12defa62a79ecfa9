// Fresh per-test temporary folders.
#pragma once

#include <filesystem>
#include <string>

namespace mesoscan {

inline std::filesystem::path FreshTempDir(const std::string& name) {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mesoscan_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace mesoscan
