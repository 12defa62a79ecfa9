// Command-line options shared by several commands (private to the CLI).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "mesoscan/acquisition/rig.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/simulation/renderer.h"

namespace mesoscan {

// Parses argv into `app`. On --help, or a parse error, prints as CLI11 does
// and returns the exit code; returns -1 when the command should run.
inline int ParseArgs(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return -1;
}

void AddRenderOptions(CLI::App* app, RenderOptions* o);

// Options of `recover`; `method` and `rule` are parsed by FinishRecoverOptions.
struct RecoverFlags {
  std::string method = "auto";
  std::string rule = "half";
  bool no_spill_rejection = false;
  bool no_black = false;
  bool no_lobe_correction = false;
  std::string mask = "lit";          // lit, largest, all, or a mask image
  std::vector<double> mask_polygon;  // x0,y0,x1,y1,... image pixels
};
void AddRecoverOptions(CLI::App* app, RecoverOptions* o, RecoverFlags* flags);
void FinishRecoverOptions(const RecoverFlags& flags, RecoverOptions* o);

// Camera and display options of `capture`, `display` and `measure-display`;
// FinishRigOptions parses --monitors and the time-out.
struct RigFlags {
  std::string monitors;    // "1,0": SDL monitor per setup screen
  double timeout_s = 120;  // folder camera: wait per photo
};
void AddRigOptions(CLI::App* app, RigOptions* o, RigFlags* flags,
                   bool with_camera);
void FinishRigOptions(const RigFlags& flags, RigOptions* o);

}  // namespace mesoscan
