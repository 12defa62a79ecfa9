// Tethered DSLR and mirrorless cameras through libgphoto2: trigger a photo,
// download it (JPEG or TIFF; set the camera to one of them), delete it from
// the card, decode it to grey. Exposure steps come from the camera's own
// shutter-speed list.
#pragma once

#include <string>
#include <vector>

#include "mesoscan/acquisition/devices.h"

struct _Camera;
struct _GPContext;

namespace mesoscan {

struct GPhoto2Options {
  std::string model;  // libgphoto2's model name; empty: the first camera
                      // found (auto-detection)
  std::string port;   // e.g. "usb:001,005"; empty: the detected camera's
  bool keep_on_card = false;  // leave each photo on the memory card too
};

class GPhoto2Camera : public Camera16 {
 public:
  // Connects. Throws InputError when no camera is found or it cannot be
  // opened (switched off, or claimed by the desktop's photo importer).
  explicit GPhoto2Camera(const GPhoto2Options& options);
  ~GPhoto2Camera() override;
  GPhoto2Camera(const GPhoto2Camera&) = delete;
  GPhoto2Camera& operator=(const GPhoto2Camera&) = delete;

  Plane<uint16_t> Grab() override;
  std::string Describe() const override;
  double SetExposure(double relative) override;

  // Downloads `folder`/`name` from the camera and decodes it.
  Plane<uint16_t> Download(const std::string& folder, const std::string& name);

 private:
  // Throws InputError "<what>: <libgphoto2's message>" when rc < 0.
  void Ok(int rc, const std::string& what) const;
  std::string Config(const std::string& key) const;  // "" when absent
  _Camera* camera_ = nullptr;
  _GPContext* context_ = nullptr;
  GPhoto2Options options_;
  std::string model_, port_;
  std::vector<std::pair<std::string, double>> shutter_speeds_;  // seconds
  double base_seconds_ = 0;
};

// Seconds of a gphoto2 shutter-speed choice ("1/125", "0.5", "2", "30s");
// 0 when it is not a duration ("bulb", "auto").
double ShutterSeconds(const std::string& choice);

}  // namespace mesoscan
