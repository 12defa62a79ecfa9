// What a capture talks to: a display that shows one image per screen, and a
// camera that takes a photo. Hardware-free implementations live here (a
// display that only records what it was asked to show, the simulator as a
// camera, a folder a camera or phone saves into); hardware ones (SDL2,
// VideoCapture, gphoto2) implement the same interfaces.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mesoscan/geometry/setup.h"
#include "mesoscan/simulation/renderer.h"
#include "mesoscan/simulation/samples.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

class Display {
 public:
  virtual ~Display() = default;
  // One 8-bit image per screen, each of that screen's size.
  virtual void Show(const std::vector<Plane<uint8_t>>& per_screen) = 0;
  // True once the user asked to stop (a key, a closed window).
  virtual bool StopRequested() { return false; }
  // A line for camera.json: which monitors showed the patterns.
  virtual std::string Describe() const { return "no display"; }
};

// Keeps a copy of the last images (for the simulated camera and for tests)
// and passes them on to `also` (a real display, so the user sees the
// simulated scan) when given.
class RecordingDisplay : public Display {
 public:
  explicit RecordingDisplay(Display* also = nullptr) : also_(also) {}
  void Show(const std::vector<Plane<uint8_t>>& per_screen) override;
  bool StopRequested() override { return also_ && also_->StopRequested(); }
  std::string Describe() const override {
    return also_ ? also_->Describe() : "no display (simulated)";
  }
  const std::vector<Plane<uint8_t>>& shown() const { return shown_; }
  int count() const { return count_; }

 private:
  Display* also_;
  std::vector<Plane<uint8_t>> shown_;
  int count_ = 0;
};

class Camera16 {
 public:
  virtual ~Camera16() = default;
  // One photo, 16-bit scale. Throws InputError when the camera is gone.
  virtual Plane<uint16_t> Grab() = 0;
  // A line for the capture's camera.json: what it is and its settings.
  virtual std::string Describe() const = 0;
  // Sets the exposure relative to the one the camera started with (1) and
  // returns the relative exposure it really set (the nearest step it has),
  // or 0 when it cannot change it (auto-exposure and bracketing need it).
  virtual double SetExposure(double relative) { return 0; }
};

// The mean of `photos` photos (sensor noise / sqrt(n)), rounded; all must
// have the first one's size (else InputError naming `what`).
Plane<uint16_t> GrabMean(Camera16* camera, int photos, const std::string& what);

// The simulator as a camera: renders what `display` shows on a built-in or
// loaded sample, with fixed exposure (white at 90 % at the brightest
// highlights, chosen on the first photo), seeded noise per photo.
class SimulatedCamera : public Camera16 {
 public:
  // Traces each pixel's screen samples once (ScreenSampleCache) and renders
  // every photo from them, unless they would take more than cache_bytes:
  // then each photo is traced again (the same photos, slower).
  SimulatedCamera(const Setup& setup, std::unique_ptr<Sample> sample,
                  const RenderOptions& options, const RecordingDisplay& display,
                  std::size_t cache_bytes = kDefaultCacheBytes);
  static constexpr std::size_t kDefaultCacheBytes = std::size_t{4} << 30;
  // Memory the traced samples take (0: not cached).
  std::size_t cache_bytes() const { return cache_ ? cache_->bytes : 0; }
  Plane<uint16_t> Grab() override;
  std::string Describe() const override;
  double SetExposure(double relative) override;
  const Renderer& renderer() const { return renderer_; }

 private:
  Setup setup_;
  std::unique_ptr<Sample> sample_;
  RenderOptions options_;
  const RecordingDisplay& display_;
  Renderer renderer_;
  std::optional<ScreenSampleCache> cache_;
  Plane<float> Render(const std::vector<Plane<uint8_t>>& per_screen) const;
  double exposure_ = 0;  // the starting exposure
  double relative_ = 1;
  uint64_t frames_ = 0;
};

// Any camera with a remote, a phone, a tethering tool: the k-th new image
// file (png, tif, tiff, jpg, jpeg) that appears in `folder`, in name order,
// counted from the files there when the capture starts. Waits up to
// `timeout` for each, or until `stop` (may be null) is set. `prompt` (may be
// null) gets "take photo k" with a bell when a photo is wanted: the pattern
// is on screen and the user presses the shutter.
class FolderCamera : public Camera16 {
 public:
  FolderCamera(const std::filesystem::path& folder,
               std::chrono::milliseconds timeout,
               const std::atomic<bool>* stop = nullptr,
               std::FILE* prompt = nullptr);
  Plane<uint16_t> Grab() override;
  std::string Describe() const override;

 private:
  std::vector<std::filesystem::path> Images() const;
  std::filesystem::path folder_;
  std::chrono::milliseconds timeout_;
  const std::atomic<bool>* stop_;
  std::FILE* prompt_;
  std::vector<std::filesystem::path> seen_;
  std::size_t initial_ = 0;  // files there before the capture
};

}  // namespace mesoscan
