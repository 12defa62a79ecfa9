// Command-line options shared by several commands (private to the CLI).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "mesoscan/acquisition/rig.h"
#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/simulation/renderer.h"

namespace mesoscan {

// A subcommand of `app` whose options `flags` declares (flags->Add(sub)).
template <typename Flags>
CLI::App* AddSubcommand(CLI::App* app, const std::string& name,
                        const std::string& help, Flags* flags) {
  CLI::App* sub = app->add_subcommand(name, help);
  flags->Add(sub);
  return sub;
}

void AddRenderOptions(CLI::App* app, RenderOptions* o);

// A number of degrees; throws InputError naming `option` otherwise.
double ParseDegrees(const std::string& text, const std::string& option);

// --sample-tilt-deg of a setup form's options: "auto" (CentringSampleTilt)
// or degrees.
template <typename SetupOptions>
double SampleTiltOf(const std::string& text, const SetupOptions& options) {
  return text == "auto" ? CentringSampleTilt(options)
                        : ParseDegrees(text, "--sample-tilt-deg");
}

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
