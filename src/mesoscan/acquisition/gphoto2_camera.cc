#include "mesoscan/acquisition/gphoto2_camera.h"

#include <gphoto2/gphoto2.h>

#include <cmath>
#include <cstdlib>

#include "mesoscan/io/image_io.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/sanitizer.h"

namespace mesoscan {

double ShutterSeconds(const std::string& choice) {
  std::string s = choice;
  if (!s.empty() && s.back() == 's') s.pop_back();
  char* end = nullptr;
  const double a = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || !(a > 0)) return 0;
  if (*end == '\0') return a;
  if (*end != '/') return 0;
  const char* rest = end + 1;
  const double b = std::strtod(rest, &end);
  return (end != rest && *end == '\0' && b > 0) ? a / b : 0;
}

void GPhoto2Camera::Ok(int rc, const std::string& what) const {
  if (rc < GP_OK)
    throw InputError("gphoto2 camera" +
                     (model_.empty() ? "" : " '" + model_ + "'") + ": " + what +
                     ": " + gp_result_as_string(rc));
}

GPhoto2Camera::GPhoto2Camera(const GPhoto2Options& options)
    : options_(options) {
  context_ = gp_context_new();
  // libgphoto2 keeps the camera and port modules it loads.
  const ThirdPartyInit third_party;
  try {
    model_ = options.model;
    port_ = options.port;
    if (model_.empty()) {
      CameraList* list = nullptr;
      gp_list_new(&list);
      const int found = gp_camera_autodetect(list, context_);
      if (found > 0) {
        const char *name = nullptr, *port = nullptr;
        gp_list_get_name(list, 0, &name);
        gp_list_get_value(list, 0, &port);
        model_ = name ? name : "";
        if (port_.empty()) port_ = port ? port : "";
      }
      gp_list_free(list);
      Require(found > 0, "gphoto2",
              "no camera found (is it connected by USB, switched on, in PC / "
              "tether mode, and not opened by the desktop's photo importer? "
              "`gphoto2 --auto-detect` lists what libgphoto2 sees)");
    }
    Ok(gp_camera_new(&camera_), "cannot create");
    CameraAbilitiesList* abilities = nullptr;
    gp_abilities_list_new(&abilities);
    gp_abilities_list_load(abilities, context_);
    const int m = gp_abilities_list_lookup_model(abilities, model_.c_str());
    CameraAbilities a;
    if (m >= 0) gp_abilities_list_get_abilities(abilities, m, &a);
    gp_abilities_list_free(abilities);
    Ok(m, "unknown model");
    Ok(gp_camera_set_abilities(camera_, a), "cannot select the model");
    if (!port_.empty()) {
      GPPortInfoList* ports = nullptr;
      gp_port_info_list_new(&ports);
      gp_port_info_list_load(ports);
      const int p = gp_port_info_list_lookup_path(ports, port_.c_str());
      GPPortInfo info;
      if (p >= 0) gp_port_info_list_get_info(ports, p, &info);
      if (p >= 0) gp_camera_set_port_info(camera_, info);
      gp_port_info_list_free(ports);
      Ok(p, "unknown port '" + port_ + "'");
    }
    Ok(gp_camera_init(camera_, context_),
       "cannot connect (switched off, or claimed by another program?)");
  } catch (...) {
    if (camera_) gp_camera_unref(camera_);
    gp_context_unref(context_);
    throw;
  }
  // Exposure steps: the camera's shutter-speed list, if it has one.
  CameraWidget* w = nullptr;
  if (gp_camera_get_single_config(camera_, "shutterspeed", &w, context_) ==
      GP_OK) {
    const char* current = nullptr;
    gp_widget_get_value(w, &current);
    base_seconds_ = current ? ShutterSeconds(current) : 0;
    for (int i = 0; i < gp_widget_count_choices(w); ++i) {
      const char* c = nullptr;
      gp_widget_get_choice(w, i, &c);
      const double seconds = c ? ShutterSeconds(c) : 0;
      if (seconds > 0) shutter_speeds_.push_back({c, seconds});
    }
    gp_widget_free(w);
  }
}

GPhoto2Camera::~GPhoto2Camera() {
  gp_camera_exit(camera_, context_);
  gp_camera_unref(camera_);
  gp_context_unref(context_);
}

std::string GPhoto2Camera::Config(const std::string& key) const {
  CameraWidget* w = nullptr;
  if (gp_camera_get_single_config(camera_, key.c_str(), &w, context_) != GP_OK)
    return "";
  std::string out;
  CameraWidgetType type;
  gp_widget_get_type(w, &type);
  if (type == GP_WIDGET_TEXT || type == GP_WIDGET_RADIO ||
      type == GP_WIDGET_MENU) {
    const char* v = nullptr;
    gp_widget_get_value(w, &v);
    if (v) out = v;
  }
  gp_widget_free(w);
  return out;
}

Plane<uint16_t> GPhoto2Camera::Download(const std::string& folder,
                                        const std::string& name) {
  CameraFile* file = nullptr;
  Ok(gp_file_new(&file), "out of memory");
  const int rc = gp_camera_file_get(camera_, folder.c_str(), name.c_str(),
                                    GP_FILE_TYPE_NORMAL, file, context_);
  std::vector<uint8_t> bytes;
  if (rc >= GP_OK) {
    const char* data = nullptr;
    unsigned long size = 0;
    gp_file_get_data_and_size(file, &data, &size);
    bytes.assign(data, data + size);
  }
  gp_file_unref(file);
  const bool slash = !folder.empty() && folder.back() == '/';
  Ok(rc, "cannot download " + folder + (slash ? "" : "/") + name);
  try {
    return DecodeIntensity(bytes, "gphoto2 photo " + name);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) +
                     " (RAW? set the camera's image format to JPEG or TIFF)");
  }
}

Plane<uint16_t> GPhoto2Camera::Grab() {
  CameraFilePath path;
  Ok(gp_camera_capture(camera_, GP_CAPTURE_IMAGE, &path, context_),
     "cannot take a photo on command");
  Plane<uint16_t> image = Download(path.folder, path.name);
  if (!options_.keep_on_card)
    gp_camera_file_delete(camera_, path.folder, path.name, context_);
  return image;
}

double GPhoto2Camera::SetExposure(double relative) {
  if (shutter_speeds_.empty() || base_seconds_ <= 0) return 0;
  const double want = std::log(base_seconds_ * relative);
  const auto* best = &shutter_speeds_[0];
  for (const auto& s : shutter_speeds_)
    if (std::abs(std::log(s.second) - want) <
        std::abs(std::log(best->second) - want))
      best = &s;
  CameraWidget* w = nullptr;
  if (gp_camera_get_single_config(camera_, "shutterspeed", &w, context_) !=
      GP_OK)
    return 0;
  gp_widget_set_value(w, best->first.c_str());
  const int rc =
      gp_camera_set_single_config(camera_, "shutterspeed", w, context_);
  gp_widget_free(w);
  return rc == GP_OK ? best->second / base_seconds_ : 0;
}

std::string GPhoto2Camera::Describe() const {
  std::string out = "gphoto2 '" + model_ + "' on " + port_;
  for (const char* key : {"shutterspeed", "iso", "aperture", "f-number",
                          "whitebalance", "imageformat"}) {
    const std::string v = Config(key);
    if (!v.empty()) out += std::string(", ") + key + " " + v;
  }
  return out;
}

}  // namespace mesoscan
