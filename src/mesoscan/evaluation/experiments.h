// The thesis's chapter-6 experiments, run in memory on the simulator: tables
// laid out like its 6.2 (decoded vs original), 6.3 (original vs coded) and
// 6.4/6.5 (4096 lights, with and without complements, filtered or not), plus
// Gray codes and the light grid's own floor.
#pragma once

#include <string>
#include <vector>

#include "mesoscan/decoding/codify.h"
#include "mesoscan/decoding/threshold.h"
#include "mesoscan/evaluation/metrics.h"
#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/recovery/bilateral_filter.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/recovery/spill_rejection.h"
#include "mesoscan/simulation/renderer.h"

namespace mesoscan {

struct ExperimentOptions {
  TwoScreenOptions setup;      // camera size etc. (default 640x480 in the
                               // thesis's two-screen setup)
  RenderOptions render;        // n = 200, 16 bit, no noise by default
  ThresholdOptions threshold;  // single-source and decoded recovery
  CodifyOptions codify;        // one-pass codification
  BilateralOptions bilateral;  // the "filtered" columns
  SpillOptions spill;          // glossy-spill rejection (coded models)
  std::vector<std::string> samples = {"wall", "bumps"};
  std::vector<int> small_grids = {2, 4, 8,
                                  16};  // sqrt of 4, 16, 64, 256 lights
  int large_grid = 64;                  // 4096 lights
  bool run_decoded = true;              // table 6.2
  bool run_single_large = true;  // 4096 single-source images in table 6.3
  void Check() const;
};

// One simulated scan: the model, the method, filtered or not -> metrics.
struct ExperimentCase {
  ModelType type = ModelType::kGrayComplements;
  int horizontal = 64, vertical = 64;
  RecoveryMethod method = RecoveryMethod::kCodify;
  bool filtered = false;
  bool reject_spill = true;
  // A calibration error: recovery believes every screen sits at
  // camera_from_screen * screen_error, applied about the screen's centre
  // (screen frame), while the images are rendered with the true pose.
  Eigen::Isometry3d screen_error = Eigen::Isometry3d::Identity();
};
struct ExperimentResult {
  Metrics metrics;
  int images = 0;
  double seconds = 0;
};
ExperimentResult RunExperiment(const std::string& sample,
                               const ExperimentCase& c,
                               const ExperimentOptions& options);
// The light-grid floor for a sample and grid.
Metrics FloorMetrics(const std::string& sample, int horizontal, int vertical,
                     const ExperimentOptions& options);

// Normal error caused by a screen-pose error: Gray code +
// complements, 64 x 64 lights, for rotations about each screen's vertical
// axis and shifts along its rows, as a Markdown table.
std::string ScreenPoseSensitivity(const std::string& sample,
                                  const ExperimentOptions& options);

// All tables as Markdown; `progress` (may be null) gets one line per run.
std::string RunThesisExperiments(const ExperimentOptions& options,
                                 std::FILE* progress = nullptr);

}  // namespace mesoscan
