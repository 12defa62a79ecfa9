// What every fuzz target shares: the readers take paths, so an input becomes
// a file in a folder of this process's own; bad bytes may only end in an
// InputError (the one-line message the user sees), anything else (a crash,
// another exception, a sanitizer report, a hang, memory beyond libFuzzer's
// limit) is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "mesoscan/util/error.h"

namespace mesoscan::fuzz {

// This process's scratch folder, made on first use.
const std::filesystem::path& ScratchDir();

// Writes `bytes` to ScratchDir() / name (replacing it) and returns the path.
std::filesystem::path WriteInput(const std::string& name,
                                 std::string_view bytes);

// The input cut at each "\n----\n" into at most `parts` pieces (the last
// keeps the rest); missing pieces are empty. Multi-file readers (a model and
// its matrix files) take one piece per file.
std::vector<std::string_view> SplitInput(const uint8_t* data, std::size_t size,
                                         int parts);

// Runs `read`; InputError is the expected answer to bad input.
template <class F>
void ExpectOnlyInputErrors(F&& read) {
  try {
    read();
  } catch (const InputError&) {
  }
}

}  // namespace mesoscan::fuzz
