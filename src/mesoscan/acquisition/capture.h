// A scan: the black frame (the screen is never black and the room has light:
// thesis 4.1), the white frame, then every pattern of the model, each shown
// on the display and photographed, into a capture folder that
// `mesoscan recover` reads. Each photo is written atomically and recorded in
// progress.json as it is taken, so an interrupted capture (Ctrl-C, a camera
// that disconnects, a full disk) resumes where it stopped; manifest.json is
// written last, so a folder without it is never taken for a finished scan.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mesoscan/acquisition/devices.h"
#include "mesoscan/acquisition/exposure.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/illumination/model.h"

namespace mesoscan {

struct CaptureOptions {
  int average = 1;  // photos averaged per pattern (sensor noise / sqrt(n))
  std::chrono::milliseconds settle{200};  // wait after showing, before the
                                          // photo (LCD response; 0 in tests)
  bool auto_exposure = false;  // step the exposure on the white frame first
  AutoExposureOptions auto_exposure_options;
  // A photo that fails (timeout, disconnect, wrong size, black or all
  // saturated) is taken again up to `retries` times, `retry_wait` apart (a
  // camera that reconnects), before the capture stops, keeping what it took.
  int retries = 2;
  std::chrono::milliseconds retry_wait{1000};
  int bracket = 1;           // exposures per frame, merged (1: no bracket)
  double bracket_stops = 2;  // between bracketed exposures (2: 4x shorter)
  // Set from another thread or a signal handler (Ctrl-C): the capture stops
  // before its next photo, keeping what it took. May be null.
  const std::atomic<bool>* stop = nullptr;
  // Called on the capturing thread after each photo is written (a GUI's
  // progress bar and thumbnails); may be empty.
  std::function<void(const struct CaptureStep&)> on_frame;
  void Check() const;  // throws InputError
};

// One frame just taken: its place among all of the capture's frames, the
// file, the photo and the time the rest will take at the pace so far.
struct CaptureStep {
  int frame = 0;   // 0-based, in the order taken (black, white, patterns)
  int frames = 0;  // all of them
  std::string file;
  const Plane<uint16_t>* photo = nullptr;
  double seconds_left = 0;
};

struct CaptureReport {
  int taken = 0;         // frames taken now (black, white, patterns)
  int resumed = 0;       // frames already in the folder from an earlier run
  int retaken = 0;       // photos taken again after a failure
  double exposure = 1;   // relative exposure used (auto-exposure's result)
  double saturated = 0;  // share of the white frame's pixels at >= 98 %
};

// progress.json: the frames a capture of `model` has taken, their times and
// the exposure they were taken at.
struct CaptureProgress {
  std::vector<std::string> done;             // frame files, in order taken
  std::map<std::string, std::string> times;  // frame file -> UTC time
  std::optional<double> exposure;            // relative; unset: not chosen
};

// An absent or torn (unparseable) file is a capture not yet begun. Throws
// InputError naming `path` for another model's progress or for JSON that is
// not a progress file.
CaptureProgress ReadCaptureProgress(const std::filesystem::path& path,
                                    const Model& model);
void WriteCaptureProgress(const std::filesystem::path& path, const Model& model,
                          const CaptureProgress& progress);

// What is wrong with a frame's photo, or "" for nothing: every pixel
// saturated, or (given the black frame) darker than the black frame where
// it has light of its own, which no photo of a lit screen can be (a dropped
// or black frame). A black frame that is itself about 0 leaves the second
// test without pixels to judge.
std::string FrameProblem(const Plane<uint16_t>& photo,
                         const Plane<uint16_t>& black);

// Writes setup.json, the model, black.png, white.png, pattern_NNNN.png,
// camera.json (the camera's and display's settings, each frame's time),
// progress.json and, when all are there, manifest.json into `dir`.
// `progress` (may be null) gets a line per frame with the time left. Throws
// InputError for a camera or disk failure or a stop request, after
// everything taken so far is kept.
CaptureReport CaptureScan(const std::filesystem::path& dir, const Model& model,
                          const Setup& setup, Display* display,
                          Camera16* camera, const CaptureOptions& options,
                          std::FILE* progress = nullptr);

}  // namespace mesoscan
