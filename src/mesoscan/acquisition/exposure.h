// Exposure for a scan: an auto-exposure step that brings the white frame's
// highlights just below saturation, and exposure bracketing merged into one
// linear photo for highlights that saturate at any single exposure.
#pragma once

#include <string>
#include <vector>

#include "mesoscan/acquisition/devices.h"

namespace mesoscan {

// A pixel at or above this fraction of full scale counts as saturated (the
// sensor's clipping is not sharp at the top).
constexpr double kSaturatedLevel = 0.98;

struct AutoExposureOptions {
  double percentile = 0.999;  // of the white frame's pixels: the highlights
  double target = 0.8;        // that percentile's aim, fraction of full scale
  double low = 0.6, high = 0.9;  // accepted band around the target
  int max_steps = 8;             // photos before giving up
  void Check() const;            // throws InputError
};

struct AutoExposureResult {
  double relative = 1;  // exposure set, relative to the camera's start
  double level = 0;     // the percentile's level at it, fraction of full scale
  int steps = 0;        // photos taken
  bool converged = false;
};

// `white` shows on the display (all screens white); the camera's exposure is
// stepped until the highlights sit in [low, high]. Throws InputError when
// the camera's exposure cannot be set.
AutoExposureResult AutoExpose(Display* display,
                              const std::vector<Plane<uint8_t>>& white,
                              Camera16* camera,
                              const AutoExposureOptions& options);

// The share of the pixels at or above kSaturatedLevel.
double SaturatedShare(const Plane<uint16_t>& image);
// Pixel counts of `bins` equal bands of levels over 0..65535 (an exposure
// histogram).
std::vector<long> LevelHistogram(const Plane<uint16_t>& image, int bins);

// The level (0..65535) below which `fraction` of the pixels lie.
uint16_t Percentile(const Plane<uint16_t>& image, double fraction);

// Linear merge of photos of one scene at relative exposures `exposures`
// (any order): per pixel the exposure-weighted mean over the photos where it
// is below `saturation`, on the scale of the shortest exposure (so the
// result fits 16 bits); pixels saturated in every photo keep the shortest's
// value. The camera must be linear (RAW, a linear TIFF, the simulator).
Plane<uint16_t> MergeBracket(const std::vector<Plane<uint16_t>>& photos,
                             const std::vector<double>& exposures,
                             uint16_t saturation = 62258);  // 95 %

}  // namespace mesoscan
