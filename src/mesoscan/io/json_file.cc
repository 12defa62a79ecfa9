#include "mesoscan/io/json_file.h"

#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  const std::string text = ReadTextFile(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
}

}  // namespace mesoscan
