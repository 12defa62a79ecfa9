// A scan: the black frame (the screen is never black and the room has light:
// thesis 4.1), the white frame, then every pattern of the model, each shown
// on the display and photographed, into a capture folder that
// `mesoscan recover` reads. Each photo is written atomically and recorded in
// progress.json as it is taken, so an interrupted capture (Ctrl-C, a camera
// that disconnects, a full disk) resumes where it stopped; manifest.json is
// written last, so a folder without it is never taken for a finished scan.
#pragma once

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "mesoscan/acquisition/devices.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/illumination/model.h"

namespace mesoscan {

struct CaptureOptions {
  int average = 1;  // photos averaged per pattern (sensor noise / sqrt(n))
  std::chrono::milliseconds settle{200};  // wait after showing, before the
                                          // photo (LCD response; 0 in tests)
  void Check() const;                     // throws InputError
};

struct CaptureReport {
  int taken = 0;    // photos taken now (patterns and frames, not averages)
  int resumed = 0;  // frames already in the folder from an earlier run
};

// Writes setup.json, the model, black.png, white.png, pattern_NNNN.png,
// camera.json, progress.json and, when all are there, manifest.json into
// `dir`. `progress` (may be null) gets a line per photo. Throws InputError
// for a camera or disk failure, after everything taken so far is kept.
CaptureReport CaptureScan(const std::filesystem::path& dir, const Model& model,
                          const Setup& setup, Display* display,
                          Camera16* camera, const CaptureOptions& options,
                          std::FILE* progress = nullptr);

}  // namespace mesoscan
