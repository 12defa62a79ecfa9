#include "mesoscan/geometry/default_setups.h"

#include <cmath>

#include "mesoscan/util/error.h"

namespace mesoscan {

void TwoScreenOptions::Check() const {
  Require(camera_width > 0 && camera_height > 0, "two-screen setup",
          "camera size must be positive");
  Require(field_of_view_mm > 0 && distance_mm > 0 && gap_mm >= 0 &&
              pixel_pitch_mm > 0 && screen_width_px > 0 && screen_height_px > 0,
          "two-screen setup", "sizes and distances must be positive");
  Require(screen_offset_mm < distance_mm, "two-screen setup",
          "the screens must be nearer the camera than the sample");
}

Setup MakeTwoScreenSetup(const TwoScreenOptions& o) {
  o.Check();
  Setup setup;
  Camera& c = setup.camera;
  c.width = o.camera_width;
  c.height = o.camera_height;
  const double f = o.camera_width * o.distance_mm / o.field_of_view_mm;
  c.K << f, 0, (o.camera_width - 1) / 2.0, 0, f, (o.camera_height - 1) / 2.0, 0,
      0, 1;
  // Facing the sample, screen x runs along camera -x, screen y along camera y.
  Eigen::Matrix3d r;
  r << -1, 0, 0, 0, 1, 0, 0, 0, -1;
  const double w = o.screen_width_px * o.pixel_pitch_mm;
  const double h = o.screen_height_px * o.pixel_pitch_mm;
  for (int i = 0; i < 2; ++i) {
    Screen s;
    s.name = i == 0 ? "left" : "right";
    s.width_px = o.screen_width_px;
    s.height_px = o.screen_height_px;
    s.pixel_pitch_mm = {o.pixel_pitch_mm, o.pixel_pitch_mm};
    s.camera_from_screen.linear() = r;
    const double x0 = i == 0 ? o.gap_mm / 2 + w : -o.gap_mm / 2;
    s.camera_from_screen.translation() =
        Eigen::Vector3d(x0, -h / 2, o.screen_offset_mm);
    setup.screens.push_back(s);
  }
  setup.sample.point = {0, 0, o.distance_mm};
  setup.sample.normal = {0, 0, -1};
  setup.Check("two-screen setup");
  return setup;
}

void CameraAboveScreenOptions::Check() const {
  const std::string w = "camera-above-screen setup";
  Require(camera_width > 0 && camera_height > 0, w,
          "camera size must be positive");
  Require(field_of_view_mm > 0 && distance_mm > 0 && pixel_pitch_mm > 0 &&
              screen_width_px > 0 && screen_height_px > 0 &&
              screen_gap_mm >= 0 && sample_below_mm >= 0,
          w, "sizes and distances must be positive");
  Require(screen_offset_mm < distance_mm, w,
          "the screen must be nearer the camera than the sample");
}

Setup MakeCameraAboveScreenSetup(const CameraAboveScreenOptions& o) {
  o.Check();
  // World frame: the camera's before its tilt (x right, y down, z toward the
  // sample); the screen in the plane z = offset, the sample at z = distance.
  const double tilt = std::atan2(o.sample_below_mm, o.distance_mm);
  const Eigen::Matrix3d world_from_camera =
      Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d camera_from_world = world_from_camera.transpose();
  Setup setup;
  Camera& c = setup.camera;
  c.width = o.camera_width;
  c.height = o.camera_height;
  const double range = std::hypot(o.distance_mm, o.sample_below_mm);
  const double f = o.camera_width * range / o.field_of_view_mm;
  c.K << f, 0, (o.camera_width - 1) / 2.0, 0, f, (o.camera_height - 1) / 2.0, 0,
      0, 1;
  Screen s;
  s.name = "screen";
  s.width_px = o.screen_width_px;
  s.height_px = o.screen_height_px;
  s.pixel_pitch_mm = {o.pixel_pitch_mm, o.pixel_pitch_mm};
  Eigen::Matrix3d world_from_screen;
  world_from_screen << -1, 0, 0, 0, 1, 0, 0, 0, -1;  // faces the sample
  const double w = o.screen_width_px * o.pixel_pitch_mm;
  const Eigen::Vector3d corner_in_world(w / 2, o.screen_gap_mm,
                                        o.screen_offset_mm);
  s.camera_from_screen.linear() = camera_from_world * world_from_screen;
  s.camera_from_screen.translation() = camera_from_world * corner_in_world;
  setup.screens.push_back(s);
  setup.sample.point =
      camera_from_world * Eigen::Vector3d(0, o.sample_below_mm, o.distance_mm);
  setup.sample.normal = camera_from_world * Eigen::Vector3d(0, 0, -1);
  setup.Check("camera-above-screen setup");
  return setup;
}

}  // namespace mesoscan
