// The one reader of JSON files (setup.json, manifest.json, display.json,
// facet files): parse errors become a one-line InputError naming the file.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

namespace mesoscan {

// The document in `path`. Throws InputError "<path>: not valid JSON (...)"
// for a syntax error, and ReadTextFile's errors for a missing or unreadable
// file.
nlohmann::json ReadJsonFile(const std::filesystem::path& path);

}  // namespace mesoscan
