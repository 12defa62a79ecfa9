#include "mesoscan/acquisition/video_camera.h"

#include <algorithm>
#include <cctype>
#include <opencv2/videoio.hpp>

#include "mesoscan/io/image_io.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/sanitizer.h"

namespace mesoscan {
namespace {

bool IsDeviceIndex(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isdigit(c);
  });
}

}  // namespace

void VideoCameraOptions::Check() const {
  Require(width >= 0 && height >= 0, "--camera-size", "must be >= 0");
  Require(drop_frames >= 0 && drop_frames <= 30, "--drop-frames",
          "must be 0 to 30");
}

VideoCamera::VideoCamera(const std::string& source,
                         const VideoCameraOptions& options)
    : source_(source),
      options_(options),
      capture_(std::make_unique<cv::VideoCapture>()) {
  options_.Check();
  device_ = IsDeviceIndex(source);
  const std::string where = "camera " + source;
  try {
    const ThirdPartyInit third_party;  // OpenCV keeps its video backends
    if (device_)
      capture_->open(std::stoi(source), cv::CAP_V4L2);
    else
      capture_->open(source, cv::CAP_ANY);
  } catch (const cv::Exception&) {
  }
  Require(capture_->isOpened(), where,
          device_ ? "cannot open the webcam (is it plugged in, and not in "
                    "use by another program? v4l2-ctl --list-devices lists "
                    "them)"
                  : "cannot open this video file or image sequence");
  if (!device_) {
    settings_ = "frames read from " + source;
    return;
  }
  auto set = [&](int prop, double value, const std::string& what) {
    if (!capture_->set(prop, value)) warnings_.push_back(what);
  };
  if (options_.width > 0) {
    set(cv::CAP_PROP_FRAME_WIDTH, options_.width,
        "the driver refused the frame width");
    set(cv::CAP_PROP_FRAME_HEIGHT, options_.height,
        "the driver refused the frame height");
  }
  // V4L2 exposure_auto: 1 is manual; some drivers only accept the legacy 0.25.
  if (!capture_->set(cv::CAP_PROP_AUTO_EXPOSURE, 1) &&
      !capture_->set(cv::CAP_PROP_AUTO_EXPOSURE, 0.25))
    warnings_.push_back(
        "auto exposure stays on (the driver refused to switch it off): "
        "patterns may be exposed differently");
  if (options_.exposure >= 0)
    set(cv::CAP_PROP_EXPOSURE, options_.exposure,
        "the driver refused exposure " + std::to_string(options_.exposure));
  set(cv::CAP_PROP_AUTO_WB, 0,
      "auto white balance stays on (the driver refused to switch it off)");
  if (options_.gain >= 0)
    set(cv::CAP_PROP_GAIN, options_.gain,
        "the driver refused gain " + std::to_string(options_.gain));
  base_exposure_ = capture_->get(cv::CAP_PROP_EXPOSURE);
  settings_ = "webcam " + source + " (" + capture_->getBackendName() + "), " +
              std::to_string(
                  static_cast<int>(capture_->get(cv::CAP_PROP_FRAME_WIDTH))) +
              "x" +
              std::to_string(
                  static_cast<int>(capture_->get(cv::CAP_PROP_FRAME_HEIGHT))) +
              ", exposure " + std::to_string(base_exposure_) + ", gain " +
              std::to_string(capture_->get(cv::CAP_PROP_GAIN)) +
              ", auto exposure " +
              std::to_string(capture_->get(cv::CAP_PROP_AUTO_EXPOSURE)) +
              ", auto white balance " +
              std::to_string(capture_->get(cv::CAP_PROP_AUTO_WB));
}

VideoCamera::~VideoCamera() = default;

Plane<uint16_t> VideoCamera::Grab() {
  cv::Mat frame;
  bool ok = true;
  if (device_)
    for (int i = 0; i < options_.drop_frames && ok; ++i) ok = capture_->grab();
  ok = ok && capture_->read(frame) && !frame.empty();
  Require(ok, "camera " + source_,
          device_ ? "no frame (unplugged?)"
                  : "no more frames in this video or image sequence");
  Require(frame.depth() == CV_8U || frame.depth() == CV_16U,
          "camera " + source_, "frames are neither 8- nor 16-bit");
  return IntensityFromPixels(frame.data, frame.cols, frame.rows, frame.step,
                             frame.channels(), frame.depth() == CV_8U ? 1 : 2);
}

double VideoCamera::SetExposure(double relative) {
  if (!device_ || base_exposure_ <= 0) return 0;
  const double want = base_exposure_ * relative;
  if (!capture_->set(cv::CAP_PROP_EXPOSURE, want)) return 0;
  const double got = capture_->get(cv::CAP_PROP_EXPOSURE);
  return got > 0 ? got / base_exposure_ : 0;
}

std::string VideoCamera::Describe() const {
  std::string out = settings_;
  for (const std::string& w : warnings_) out += "; " + w;
  return out;
}

}  // namespace mesoscan
