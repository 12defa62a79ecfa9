#include "mesoscan/acquisition/rig.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "mesoscan/acquisition/gphoto2_camera.h"
#include "mesoscan/simulation/samples.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

// Shows nothing: for cameras that need no screen (sim, video).
class NoDisplay : public Display {
 public:
  void Show(const std::vector<Plane<uint8_t>>&) override {}
};

}  // namespace

void RigOptions::Check() const {
  Require(display == "auto" || display == "sdl" || display == "none",
          "--display", "'" + display + "': use auto, sdl or none");
  const bool known =
      camera == "sim" || camera == "gphoto2" || StartsWith(camera, "webcam:") ||
      StartsWith(camera, "video:") || StartsWith(camera, "gphoto2:") ||
      StartsWith(camera, "folder:");
  Require(known, "--camera",
          "'" + camera +
              "': use sim, webcam:N, video:PATH, gphoto2, gphoto2:MODEL@PORT "
              "or folder:DIR");
  Require(folder_timeout.count() > 0, "--timeout-s", "must be > 0");
  Require(sim_cache_mb >= 0 && sim_cache_mb <= 1 << 24, "--sim-cache-mb",
          "must be between 0 and 16777216 (MiB)");
  Require(sim_faults.empty() || camera == "sim", "--sim-faults",
          "is for --camera sim");
  ParseFaults(sim_faults);
  sdl.Check();
  video.Check();
}

Rig::Rig(const Setup& setup, const RigOptions& options) {
  options.Check();
  const std::string& cam = options.camera;
  const bool needs_no_screen = cam == "sim" || StartsWith(cam, "video:");
  const bool sdl = options.display == "sdl" ||
                   (options.display == "auto" && !needs_no_screen);
  Require(sdl || needs_no_screen || StartsWith(cam, "folder:"), "--display",
          "none: the camera '" + cam +
              "' would photograph a screen that shows nothing; use sdl");
  if (sdl) screen_ = std::make_unique<SdlDisplay>(setup, options.sdl);
  if (cam == "sim") {
    recorder_ = std::make_unique<RecordingDisplay>(screen_.get());
    display_ = recorder_.get();
    camera_ = std::make_unique<SimulatedCamera>(
        setup, MakeBuiltInSample(options.sample), options.render, *recorder_,
        static_cast<std::size_t>(options.sim_cache_mb * (1 << 20)));
    if (!options.sim_faults.empty()) {
      const std::vector<Fault> faults = ParseFaults(options.sim_faults);
      faulty_camera_ = std::make_unique<FaultyCamera>(camera_.get(), faults);
      faulty_display_ = std::make_unique<FaultyDisplay>(display_, faults);
    }
  } else {
    if (screen_) {
      display_ = screen_.get();
    } else {
      none_ = std::make_unique<NoDisplay>();
      display_ = none_.get();
    }
    if (StartsWith(cam, "webcam:") || StartsWith(cam, "video:")) {
      VideoCameraOptions video = options.video;
      if (StartsWith(cam, "webcam:") && video.width == 0) {
        video.width = setup.camera.width;  // ask for the calibrated size
        video.height = setup.camera.height;
      }
      auto v =
          std::make_unique<VideoCamera>(cam.substr(cam.find(':') + 1), video);
      warnings_ = v->warnings();
      camera_ = std::move(v);
    } else if (StartsWith(cam, "gphoto2")) {
      GPhoto2Options g;
      g.keep_on_card = options.keep_on_card;
      if (cam.size() > 8) {
        const std::string rest = cam.substr(8);
        const std::size_t at = rest.rfind('@');
        g.model = rest.substr(0, at);
        if (at != std::string::npos) g.port = rest.substr(at + 1);
      }
      camera_ = std::make_unique<GPhoto2Camera>(g);
    } else {
      camera_ = std::make_unique<FolderCamera>(
          cam.substr(7), options.folder_timeout, options.stop, stdout);
    }
  }
}

Rig::~Rig() = default;

std::vector<std::string> Rig::warnings() const { return warnings_; }

std::vector<Plane<uint8_t>> TestChart(const Setup& setup,
                                      const std::string& name) {
  int grey = -1;
  if (name == "white") grey = 255;
  if (name == "black") grey = 0;
  if (StartsWith(name, "grey:")) {
    try {
      grey = std::stoi(name.substr(5));
    } catch (const std::exception&) {
      grey = -2;
    }
    Require(grey >= 0 && grey <= 255, "--chart",
            "'" + name + "': grey:V needs V in 0..255");
  }
  Require(grey >= 0 || name == "ids" || name == "checker" || name == "ramp",
          "--chart",
          "'" + name + "': use ids, checker, ramp, white, black or grey:V");
  std::vector<Plane<uint8_t>> out;
  for (std::size_t s = 0; s < setup.screens.size(); ++s) {
    const int w = setup.screens[s].width_px, h = setup.screens[s].height_px;
    Plane<uint8_t> p(w, h, static_cast<uint8_t>(grey >= 0 ? grey : 64));
    if (name == "checker")
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) p(x, y) = ((x + y) & 1) ? 255 : 0;
    if (name == "ramp")
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          p(x, y) = static_cast<uint8_t>(x * 16 / w * 17);
    if (name == "ids") {
      cv::Mat m(h, w, CV_8UC1, p.data());
      cv::rectangle(m, cv::Rect(0, 0, w, h), 255, 1);
      const std::string text = std::to_string(s);
      const double scale = h / 60.0;
      int base = 0;
      const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX,
                                            scale, std::max(1, h / 60), &base);
      cv::putText(m, text,
                  cv::Point((w - size.width) / 2, (h + size.height) / 2),
                  cv::FONT_HERSHEY_SIMPLEX, scale, 255, std::max(1, h / 60));
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace mesoscan
