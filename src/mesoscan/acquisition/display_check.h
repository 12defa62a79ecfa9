// The display measured through the camera, with a mirror (or the sample) in
// place: how long after a pattern is shown a photo of it can be taken (LCD
// response, compositor and camera buffering together), and the response
// curve: camera level against pattern value, with its black level (the
// screen's black plus the room's light) and a fitted gamma for the phase
// patterns (`mesoscan model create --display-profile`).
#pragma once

#include <chrono>
#include <filesystem>
#include <vector>

#include "mesoscan/acquisition/devices.h"
#include "mesoscan/geometry/setup.h"

namespace mesoscan {

struct DisplayProfile {
  std::vector<int> levels;       // pattern values shown, 0 ... 255
  std::vector<double> response;  // (m(v) - m(0)) / (m(255) - m(0))
  double gamma = 2.2;            // response ~ (v / 255)^gamma
  double black_to_white = 0;     // m(0) / m(255)
  long pixels = 0;               // camera pixels that saw the screens
  int settle_ms = -1;            // -1: not measured
};

struct DisplayCheckOptions {
  int levels = 17;  // grey levels for the response, evenly from 0 to 255
  int average = 2;  // photos averaged per level
  std::chrono::milliseconds steady{1000};   // wait for a settled reference
  std::chrono::milliseconds timeout{3000};  // longest settle measured
  double min_signal = 0.05;  // white - black, fraction of full scale, for a
                             // pixel to count as seeing the screens
  void Check() const;        // throws InputError
};

// Time from Show returning until a photo shows the new pattern (95 % of
// the step, the slower of black->white and white->black), times 1.25.
// Throws InputError when no pixel sees the screens change in time.
std::chrono::milliseconds MeasureSettle(Display* display, Camera16* camera,
                                        const Setup& setup,
                                        const DisplayCheckOptions& options);

// The response curve at `settle` after each level is shown.
DisplayProfile MeasureResponse(Display* display, Camera16* camera,
                               const Setup& setup,
                               std::chrono::milliseconds settle,
                               const DisplayCheckOptions& options);

void WriteDisplayProfile(const std::filesystem::path& path,
                         const DisplayProfile& profile);
// Throws InputError naming `path` for a missing or malformed file.
DisplayProfile ReadDisplayProfile(const std::filesystem::path& path);

}  // namespace mesoscan
