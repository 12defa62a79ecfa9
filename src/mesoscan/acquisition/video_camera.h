// Webcams and other V4L2 cameras through OpenCV's VideoCapture, and, through
// the same code, video files and image sequences ("frames/%04d.png"), which
// is how the path is tested without a camera. For a device, automatic
// exposure, gain and white balance are switched off so that every pattern is
// photographed alike; what the driver refuses is said, not hidden.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mesoscan/acquisition/devices.h"

namespace cv {
class VideoCapture;
}

namespace mesoscan {

struct VideoCameraOptions {
  int width = 0;  // frame size to ask the device for (0: its default)
  int height = 0;
  double exposure = -1;  // driver units (V4L2: 100 us); < 0: keep the value
                         // auto exposure had settled on
  double gain = -1;      // driver units; < 0: keep the current gain
  int drop_frames = 2;   // device frames thrown away before each photo: the
                         // driver's buffer still holds the previous pattern
  void Check() const;    // throws InputError
};

class VideoCamera : public Camera16 {
 public:
  // `source`: a device index ("0") or a video file / image-sequence pattern.
  // Throws InputError when it cannot be opened.
  VideoCamera(const std::string& source, const VideoCameraOptions& options);
  ~VideoCamera() override;

  // Grey, 16-bit scale (8-bit frames times 257). Throws InputError when the
  // device stops delivering (unplugged) or a file has no more frames.
  Plane<uint16_t> Grab() override;
  std::string Describe() const override;
  double SetExposure(double relative) override;
  // What the driver would not do (e.g. "auto exposure stays on"), one line
  // each; empty for files.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  std::string source_;
  VideoCameraOptions options_;
  std::unique_ptr<cv::VideoCapture> capture_;
  bool device_ = false;
  double base_exposure_ = 0;  // driver units, for SetExposure
  std::vector<std::string> warnings_;
  std::string settings_;
};

}  // namespace mesoscan
