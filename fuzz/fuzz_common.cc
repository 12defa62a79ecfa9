#include "fuzz_common.h"

#include <unistd.h>

#include <fstream>

namespace mesoscan::fuzz {
namespace fs = std::filesystem;

const fs::path& ScratchDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() /
                       ("mesoscan_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

fs::path WriteInput(const std::string& name, std::string_view bytes) {
  const fs::path path = ScratchDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

std::vector<std::string_view> SplitInput(const uint8_t* data, std::size_t size,
                                         int parts) {
  constexpr std::string_view kSeparator = "\n----\n";
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  std::vector<std::string_view> out;
  while (static_cast<int>(out.size()) + 1 < parts) {
    const std::size_t at = rest.find(kSeparator);
    if (at == std::string_view::npos) break;
    out.push_back(rest.substr(0, at));
    rest.remove_prefix(at + kSeparator.size());
  }
  out.push_back(rest);
  out.resize(parts);
  return out;
}

}  // namespace mesoscan::fuzz
