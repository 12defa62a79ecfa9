// Accuracy of a recovered normal map against ground truth: the thesis's
// measures (6.1: black pixels, average and highest vector distance, eq. 6.1)
// and angular errors.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mesoscan/geometry/light_grid.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct Metrics {
  long pixels = 0;       // all pixels of the image
  long recovered = 0;    // pixels with a recovered normal
  long scored = 0;       // recovered pixels that have a true normal
  long sees_screen = 0;  // pixels whose true reflection reaches a screen
  long recovered_on_screen = 0;
  double black_percent = 0;  // thesis: pixels without a normal / all pixels
  double mean_distance = 0;  // thesis "average error", eq. 6.1
  double max_distance = 0;   // thesis "highest error"
  double mean_deg = 0, median_deg = 0, max_deg = 0;
  double within_1deg_percent = 0, within_5deg_percent = 0;
  double coverage_percent = 0;  // recovered_on_screen / sees_screen
  long off_screen = 0;          // recovered although the true reflection
                                // reaches no screen (glossy spill, noise)
  double mean_deg_on_screen =
      0;           // mean over recovered pixels that see a screen
  long wrong = 0;  // scored pixels with an error above wrong_deg
  double wrong_deg = 5;
};

// The angle (degrees) between two vectors of any positive length: atan2 of
// |cross| and dot, accurate for tiny angles, unlike acos.
double AngleBetweenDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b);

// `sees_screen` may be empty (then coverage is not computed).
Metrics Evaluate(const NormalMap& recovered, const NormalMap& truth,
                 const Plane<uint8_t>& sees_screen, double wrong_deg = 5.0);

// How well a per-pixel confidence (0-255, as in confidence.png) ranks the
// errors: for each threshold, the scored pixels (a recovered and a true
// normal) whose confidence is at least it, the share of them within 1
// degree and their mean error. A calibrated confidence would state that
// share; one that ranks errors makes it grow with the threshold.
struct ConfidenceBin {
  int threshold = 0;
  long pixels = 0;
  double stated_percent = 0;       // mean confidence / 255, as a percentage
                                   // (within_1deg.png states the share
                                   // within 1 degree); NaN for no pixels
  double within_1deg_percent = 0;  // NaN for no pixels
  double mean_deg = 0;             // NaN for no pixels
};
std::vector<ConfidenceBin> ErrorsByConfidence(
    const NormalMap& recovered, const NormalMap& truth,
    const Plane<uint8_t>& confidence, const std::vector<int>& thresholds);
// A Markdown table of the bins.
std::string ConfidenceTable(const std::vector<ConfidenceBin>& bins);

// The light grid's own limit: each pixel's true mirror reflection snapped to
// the centre of the light block it lands in, turned into a normal as recovery
// would. NaN where the reflection reaches no screen.
NormalMap LightGridFloor(const Setup& setup, const LightGrid& grid,
                         const NormalMap& truth);

// A Markdown table row / header for Metrics, for reports.
std::string MetricsHeader();
std::string MetricsRow(const std::string& label, const Metrics& m);

}  // namespace mesoscan
