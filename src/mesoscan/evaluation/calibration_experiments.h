// How well the screen calibrations recover a known screen pose against
// noise (proof without hardware): the planar mirror on corner
// positions with Gaussian noise (exact projections of the rig plus noise,
// many seeds), and the chrome ball on rendered photos with image noise.
#pragma once

#include <string>
#include <vector>

namespace mesoscan {

struct CalibrationNoiseOptions {
  std::vector<double> corner_noise_px = {0.1, 0.3, 0.5, 1.0};
  int trials = 20;  // seeds per mirror configuration and noise level
  std::vector<double> image_noise = {1.0, 4.0};  // ball photos, 8-bit levels
  int ball_trials = 2;
  double ball_radius_mm = 40;
  void Check() const;
};

// Markdown tables: mean and largest rotation (deg) and translation (mm)
// error of the screen pose per configuration and noise level.
std::string RunCalibrationNoiseExperiments(const CalibrationNoiseOptions& o);

}  // namespace mesoscan
