#include "mesoscan/geometry/default_setups.h"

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

}  // namespace mesoscan
