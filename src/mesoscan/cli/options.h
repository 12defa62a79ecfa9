// Command-line options shared by several commands (private to the CLI).
#pragma once

#include <CLI/CLI.hpp>

#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/simulation/renderer.h"

namespace mesoscan {

void AddRenderOptions(CLI::App* app, RenderOptions* o);

// Options of `recover`; `method` and `rule` are parsed by FinishRecoverOptions.
struct RecoverFlags {
  std::string method = "auto";
  std::string rule = "half";
  bool no_spill_rejection = false;
  bool no_black = false;
};
void AddRecoverOptions(CLI::App* app, RecoverOptions* o, RecoverFlags* flags);
void FinishRecoverOptions(const RecoverFlags& flags, RecoverOptions* o);

}  // namespace mesoscan
