#include "mesoscan/geometry/default_setups.h"

#include <Eigen/Geometry>
#include <cmath>

#include "mesoscan/util/error.h"

namespace mesoscan {

namespace {
Setup MakeSetup(const TwoScreenOptions& o) { return MakeTwoScreenSetup(o); }
Setup MakeSetup(const CameraAboveScreenOptions& o) {
  return MakeCameraAboveScreenSetup(o);
}
}  // namespace

void TwoScreenOptions::Check() const {
  Require(camera_width > 0 && camera_height > 0, "two-screen setup",
          "camera size must be positive");
  Require(field_of_view_mm > 0 && distance_mm > 0 && gap_mm >= 0 &&
              pixel_pitch_mm > 0 && screen_width_px > 0 && screen_height_px > 0,
          "two-screen setup", "sizes and distances must be positive");
  Require(screen_offset_mm < distance_mm, "two-screen setup",
          "the screens must be nearer the camera than the sample");
  Require(std::abs(sample_tilt_deg) < 75, "two-screen setup",
          "the sample tilt must be within +-75 degrees");
  Require(std::abs(camera_pitch_deg) < 60, "two-screen setup",
          "the camera pitch must be within +-60 degrees");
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
  // The camera turned toward the left screen (+x) looks at the point its
  // axis meets at distance_mm; the world frame is the screens'.
  const double pitch = o.camera_pitch_deg * M_PI / 180;
  const Eigen::Matrix3d world_from_camera =
      Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d sample_in_world(o.distance_mm * std::tan(pitch), 0,
                                        o.distance_mm);
  const double tilt = o.sample_tilt_deg * M_PI / 180;
  const Eigen::Vector3d normal_in_world =
      Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitY()) *
      Eigen::Vector3d(0, 0, -1);
  if (pitch != 0) {
    // Focal length from the distance along the axis, not to the plane.
    const double range = sample_in_world.norm();
    c.K(0, 0) = c.K(1, 1) = o.camera_width * range / o.field_of_view_mm;
    const Eigen::Matrix3d camera_from_world = world_from_camera.transpose();
    for (Screen& s : setup.screens)
      s.camera_from_screen =
          Eigen::Isometry3d(camera_from_world) * s.camera_from_screen;
  }
  setup.sample.point = world_from_camera.transpose() * sample_in_world;
  setup.sample.normal = world_from_camera.transpose() * normal_in_world;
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
  Require(std::abs(sample_tilt_deg) < 75, w,
          "the sample tilt must be within +-75 degrees");
  Require(std::isnan(camera_pitch_deg) ||
              (camera_pitch_deg > -10 && camera_pitch_deg < 80),
          w, "the camera pitch must be between -10 and 80 degrees (down)");
}

Setup MakeCameraAboveScreenSetup(const CameraAboveScreenOptions& o) {
  o.Check();
  // World frame: the camera's before its tilt (x right, y down, z toward the
  // sample); the screen in the plane z = offset, the sample at z = distance.
  const double tilt = std::isnan(o.camera_pitch_deg)
                          ? std::atan2(o.sample_below_mm, o.distance_mm)
                          : o.camera_pitch_deg * M_PI / 180;
  const double below = o.distance_mm * std::tan(tilt);
  const Eigen::Matrix3d world_from_camera =
      Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d camera_from_world = world_from_camera.transpose();
  Setup setup;
  Camera& c = setup.camera;
  c.width = o.camera_width;
  c.height = o.camera_height;
  const double range = std::hypot(o.distance_mm, below);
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
      camera_from_world * Eigen::Vector3d(0, below, o.distance_mm);
  // Turned about x: the normal leans up (-y), toward the screen.
  const double lean = o.sample_tilt_deg * M_PI / 180;
  setup.sample.normal =
      camera_from_world * Eigen::Vector3d(0, -std::sin(lean), -std::cos(lean));
  setup.Check("camera-above-screen setup");
  return setup;
}

namespace {

// Bisection on tilt in [0, 60] deg for the base plane's reflection at the
// sample point to reach the first screen's middle along `axis` of its frame
// (a monotonic function of the tilt for these setups).
template <typename Options>
double Centre(Options o, int axis, const std::string& where) {
  auto offset = [&](double tilt_deg) {
    o.sample_tilt_deg = tilt_deg;
    const Setup setup = MakeSetup(o);
    const Eigen::Vector3d& p = setup.sample.point;
    const Eigen::Vector3d& n = setup.sample.normal;
    const Eigen::Vector3d v = p.normalized();
    const Eigen::Vector3d r = v - 2 * v.dot(n) * n;
    const Screen& s = setup.screens[0];
    // Where the reflected ray meets the screen's plane, in its pixels.
    const Eigen::Isometry3d screen_from_camera = s.camera_from_screen.inverse();
    const Eigen::Vector3d o_s = screen_from_camera * p;
    const Eigen::Vector3d d_s = screen_from_camera.linear() * r;
    if (d_s.z() <= 1e-9) return -1e9;
    const double t = -o_s.z() / d_s.z();
    const double at = (o_s + t * d_s)[axis] / s.pixel_pitch_mm[axis];
    const double middle = (axis == 0 ? s.width_px : s.height_px) / 2.0;
    return at - middle;
  };
  double lo = 0, hi = 60;
  const double f_lo = offset(lo), f_hi = offset(hi);
  Require((f_lo < 0) != (f_hi < 0), where,
          "no sample tilt up to 60 degrees centres the base plane's "
          "reflection on the screen");
  for (int i = 0; i < 60; ++i) {
    const double mid = (lo + hi) / 2;
    ((offset(mid) < 0) == (f_lo < 0) ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

}  // namespace

double CentringSampleTilt(const TwoScreenOptions& options) {
  return Centre(options, 0, "two-screen setup");
}

double CentringSampleTilt(const CameraAboveScreenOptions& options) {
  return Centre(options, 1, "camera-above-screen setup");
}

CameraAboveScreenOptions DeskMonitorOptions(int camera_width,
                                            int camera_height) {
  CameraAboveScreenOptions o;
  o.camera_width = camera_width;
  o.camera_height = camera_height;
  o.screen_width_px = 2560;
  o.screen_height_px = 1440;
  o.pixel_pitch_mm = 0.2331;
  o.distance_mm = 150;
  o.sample_tilt_deg = CentringSampleTilt(o);
  return o;
}

}  // namespace mesoscan
