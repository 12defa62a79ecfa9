// The display and camera a command asked for, by name: what `mesoscan
// capture`, `display` and `measure-display` share.
//   cameras:  sim            the simulator photographs a built-in sample
//             webcam:N       V4L2 device N (OpenCV VideoCapture)
//             video:PATH     a video file or image sequence (frames/%04d.png)
//             gphoto2        the first tethered camera libgphoto2 finds
//             gphoto2:MODEL@PORT  a given one ("Canon EOS 600D@usb:001,005")
//             folder:DIR     any camera saving into DIR (remote, phone)
//   displays: sdl (full screen), none, auto (sdl unless the camera is sim or
//             video, which need no screen)
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "mesoscan/acquisition/devices.h"
#include "mesoscan/acquisition/faults.h"
#include "mesoscan/acquisition/sdl_display.h"
#include "mesoscan/acquisition/video_camera.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/simulation/renderer.h"

namespace mesoscan {

struct RigOptions {
  std::string camera = "sim";
  std::string display = "auto";
  SdlDisplayOptions sdl;
  std::string sample = "coin";                       // sim: built-in sample
  RenderOptions render;                              // sim: its rendering
  VideoCameraOptions video;                          // webcam / video
  std::chrono::milliseconds folder_timeout{120000};  // folder: per photo
  bool keep_on_card = false;                         // gphoto2
  std::string sim_faults;  // sim: faults to inject (faults.h), "" for none
  // sim: memory for each pixel's traced screen samples (MiB); a sample
  // needing more is traced again for every photo.
  double sim_cache_mb = 4096;
  const std::atomic<bool>* stop = nullptr;  // Ctrl-C, for waits that block
  void Check() const;                       // throws InputError
};

class Rig {
 public:
  // Opens the display first (so a webcam's first frames already see it),
  // then the camera. Throws InputError for an unknown name or a device that
  // is missing.
  Rig(const Setup& setup, const RigOptions& options);
  ~Rig();
  Display* display() {
    return faulty_display_ ? faulty_display_.get() : display_;
  }
  Camera16* camera() {
    return faulty_camera_ ? faulty_camera_.get() : camera_.get();
  }
  // Lines about settings the devices could not apply (webcam drivers).
  std::vector<std::string> warnings() const;

 private:
  std::unique_ptr<SdlDisplay> screen_;
  std::unique_ptr<RecordingDisplay> recorder_;
  std::unique_ptr<Display> none_;
  std::unique_ptr<Camera16> camera_;
  Display* display_ = nullptr;
  std::unique_ptr<Camera16> faulty_camera_;  // with sim_faults
  std::unique_ptr<Display> faulty_display_;  // with sim_faults
  std::vector<std::string> warnings_;
};

// Test charts for `mesoscan display`, one image per screen:
//   ids      grey, the screen's index in big digits, a 1-px white border
//   checker  1-px black/white checkerboard (any scaling shows as moire/grey)
//   ramp     16 grey bars 0 ... 255 (the response by eye)
//   white, black, grey:V (V in 0..255)
// Throws InputError naming `--chart` for another name.
std::vector<Plane<uint8_t>> TestChart(const Setup& setup,
                                      const std::string& name);

}  // namespace mesoscan
