// The model comparison: binary, Gray, Gray + complements and phase-shift
// models at about equal image counts (at most 28 with black and white), on
// mirror-like and glossy built-in samples, all rendered from the pattern
// images as the screens show them (so no model gets the point-light
// renderer's block centres for free).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/simulation/renderer.h"

namespace mesoscan {

struct ModelComparisonOptions {
  TwoScreenOptions setup;  // camera 320x240 by default (set in the .cc)
  RenderOptions render;    // noise 0.2 %, 16 bit (set in the .cc)
  RecoverOptions recover;  // codify and phase options
  std::vector<std::string> mirror_samples = {"wall", "bumps", "coin"};
  std::vector<std::string> glossy_samples = {"bumps"};
  double glossy_phong = 200;
  // Plastic-like: albedo 0.25 under a Phong 200 lobe of reflectance 0.04.
  std::vector<std::string> plastic_samples = {"bumps"};
  ModelComparisonOptions();
  void Check() const;
};

// One Markdown table; `progress` (may be null) gets one line per run.
std::string RunModelComparison(const ModelComparisonOptions& options,
                               std::FILE* progress = nullptr);

}  // namespace mesoscan
