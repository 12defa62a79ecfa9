// File helpers: outputs are written to a temporary beside the target and
// renamed, so a failed run never leaves a half-written file.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace mesoscan {

// Calls write(temp_path), then renames temp_path onto `path`. If write throws,
// the temporary is removed and the exception propagates.
void WriteAtomically(
    const std::filesystem::path& path,
    const std::function<void(const std::filesystem::path&)>& write);

// Writes `text` to `path` atomically; throws InputError naming `path`.
void WriteTextFile(const std::filesystem::path& path, const std::string& text);

// Reads the whole file; throws InputError naming `path` when it can't.
std::string ReadTextFile(const std::filesystem::path& path);

// Creates `dir` (and parents); throws InputError when it exists as a file.
void EnsureDirectory(const std::filesystem::path& dir);

}  // namespace mesoscan
