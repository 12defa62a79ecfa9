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

// Calls write(stage) on an empty folder beside `dir`, then moves what it
// wrote into `dir` (renaming the folder when `dir` does not exist; else
// file by file, replacing files of the same name and keeping the others).
// If write throws, the stage is removed and `dir` is as it was.
void WriteFolderAtomically(
    const std::filesystem::path& dir,
    const std::function<void(const std::filesystem::path& stage)>& write);

// Removes the temporaries WriteAtomically leaves in `dir` when the process
// is killed mid-write (".tmp<pid>_<n>_<name>" of a process that is gone).
void RemoveStaleTemporaries(const std::filesystem::path& dir);

// Writes `text` to `path` atomically; throws InputError naming `path`.
void WriteTextFile(const std::filesystem::path& path, const std::string& text);

// Reads the whole file; throws InputError naming `path` when it can't.
std::string ReadTextFile(const std::filesystem::path& path);

// Creates `dir` (and parents); throws InputError when it exists as a file.
void EnsureDirectory(const std::filesystem::path& dir);

}  // namespace mesoscan
