// The measured scene: camera, screens and the sample's base plane, in
// millimetres and the camera frame. Read from and written to setup.json.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mesoscan/geometry/camera.h"

namespace mesoscan {

// A measured screen shape (a projection wall, a curved or warped panel):
// the screen-frame point (mm) of each node of a regular grid over the
// screen's area, node (i, j) at screen fractions (i / (nx - 1), j / (ny - 1))
// of its width and height, row-major. Points between nodes are bilinear;
// beyond the outer nodes the edge cells extend linearly.
struct ScreenShape {
  int nx = 0, ny = 0;
  std::vector<Eigen::Vector3d> points;
  bool empty() const { return points.empty(); }
  // The point at fractions (fx, fy) and its derivatives along them.
  Eigen::Vector3d At(double fx, double fy, Eigen::Vector3d* d_fx = nullptr,
                     Eigen::Vector3d* d_fy = nullptr) const;
};

// Screen frame: origin at the outer top-left corner of pixel (0, 0) as a
// person facing the screen sees it; x along columns, y along rows, z = x × y
// into the screen, so light leaves toward -z. Screen coordinates (sx, sy) are
// continuous, in pixels: pixel (c, r) spans [c, c+1) x [r, r+1).
struct Screen {
  std::string name;
  int width_px = 0;
  int height_px = 0;
  Eigen::Vector2d pixel_pitch_mm{0.25, 0.25};
  Eigen::Isometry3d camera_from_screen = Eigen::Isometry3d::Identity();
  // Empty: flat, pixel (sx, sy) at (sx pitch_x, sy pitch_y, 0).
  ScreenShape shape;

  bool HasShape() const { return !shape.empty(); }
  Eigen::Vector3d PointInScreen(double sx, double sy) const {
    if (HasShape()) return shape.At(sx / width_px, sy / height_px);
    return Eigen::Vector3d(sx * pixel_pitch_mm.x(), sy * pixel_pitch_mm.y(), 0);
  }
  Eigen::Vector3d PointInCamera(double sx, double sy) const {
    return camera_from_screen * PointInScreen(sx, sy);
  }
  // Direction in which the screen emits (its -z), in the camera frame.
  Eigen::Vector3d EmitDirection() const {
    return -camera_from_screen.linear().col(2);
  }
  // Where a ray from `origin` along `dir` (camera frame) meets the screen's
  // lit side inside its area, in continuous screen pixels; `t` gets the
  // distance along `dir` when not null. nullopt for a miss or the back.
  // A shaped screen is solved by Gauss-Newton from the flat screen's hit.
  std::optional<Eigen::Vector2d> Trace(const Eigen::Vector3d& origin,
                                       const Eigen::Vector3d& dir,
                                       double* t = nullptr) const;
};

// Where a ray given in a screen's frame meets that screen's lit side inside
// its area: continuous screen pixels (sx, sy) and the distance t along `d`.
// Shared by the double-precision Screen::Trace and the renderer's float path.
template <typename T>
bool HitScreenFrame(const Eigen::Matrix<T, 3, 1>& o,
                    const Eigen::Matrix<T, 3, 1>& d, T pitch_x, T pitch_y,
                    int width_px, int height_px, T* sx, T* sy, T* t) {
  // Light leaves toward -z, so a ray that reaches the emitting side moves +z.
  if (d.z() <= T(1e-12) || o.z() >= 0) return false;
  *t = -o.z() / d.z();
  *sx = (o.x() + *t * d.x()) / pitch_x;
  *sy = (o.y() + *t * d.y()) / pitch_y;
  return *sx >= 0 && *sy >= 0 && *sx < width_px && *sy < height_px;
}

// Unit t1, t2 with (t1, t2, r) right-handed and orthonormal, for unit r: the
// frame a lobe about r is sampled in (renderer and lobe fit alike).
inline void FrameAbout(const Eigen::Vector3d& r, Eigen::Vector3d* t1,
                       Eigen::Vector3d* t2) {
  *t1 = (std::abs(r.x()) < 0.9 ? Eigen::Vector3d::UnitX()
                               : Eigen::Vector3d::UnitY())
            .cross(r)
            .normalized();
  *t2 = r.cross(*t1);
}

// The base plane of the relief; `normal` is unit and faces the camera.
struct SamplePlane {
  Eigen::Vector3d point{0, 0, 250};
  Eigen::Vector3d normal{0, 0, -1};
};

// Where a ray hits a screen, in that screen's continuous pixel coordinates.
struct ScreenHit {
  int screen = -1;
  double sx = 0, sy = 0;
};

// The display's measured response, through the camera: relative light
// (any positive scale) at increasing display values 0..255. Recovery uses
// it to linearise photos of patterns that were not pre-compensated (a
// PHASESHIFT model of gamma 1). Empty: none measured.
struct DisplayResponse {
  std::vector<double> values;  // strictly increasing, in [0, 255]
  std::vector<double> light;   // strictly increasing
  bool empty() const { return values.empty(); }
  // Throws InputError naming `where` for sizes that differ, fewer than two
  // entries, values outside [0, 255], or either column not increasing.
  void Check(const std::string& where) const;
  // The display value (0..255, interpolated) whose light lies the share
  // t of the way from the first entry's light to the last's.
  double ValueOfShare(double t) const;
  // The inverse: the share of light at display value v (interpolated).
  double ShareOfValue(double v) const;
};

struct Setup {
  Camera camera;
  std::vector<Screen> screens;
  SamplePlane sample;
  DisplayResponse response;

  // Throws InputError("<where>: ...") for zero or negative sizes, NaN, a
  // camera_from_screen that is not a rigid transform, a sample plane that
  // faces away from the camera.
  void Check(const std::string& where = "setup") const;

  // Distance t >= 0 along `ray` (from the camera centre) to the base plane,
  // or nullopt when the ray misses it.
  std::optional<double> RayToSample(const Eigen::Vector3d& ray) const;
  // First screen that the ray from `origin` along `dir` hits inside its area.
  std::optional<ScreenHit> TraceToScreens(const Eigen::Vector3d& origin,
                                          const Eigen::Vector3d& dir) const;
  // Rotation that takes camera-frame vectors to the sample frame (x along the
  // camera's x projected on the plane, z = plane normal toward the camera,
  // y = z × x, i.e. "up"): the frame of normal-map PNGs.
  Eigen::Matrix3d SampleFromCamera() const;

  // The screens as one extended desktop, side by side in setup order:
  // column offset of a screen, total width, greatest height (pixels).
  int DesktopOffset(int screen) const;
  int DesktopWidth() const { return DesktopOffset(int(screens.size())); }
  int DesktopHeight() const;
};

// Desktop x (pixels) -> screen index and that screen's column coordinate; -1
// off the desktop. Inline: the decoders call it for every pixel.
inline int ScreenAtDesktopX(const Setup& setup, double x, double* sx) {
  int offset = 0;
  for (int s = 0; s < static_cast<int>(setup.screens.size()); ++s) {
    const double local = x - offset;
    const int width = setup.screens[s].width_px;
    if (local >= 0 && local < width) {
      *sx = local;
      return s;
    }
    offset += width;
  }
  return -1;
}
// Desktop position (x, y) -> screen index (-1: off the desktop) and that
// screen point in the camera frame.
inline int DesktopPointInCamera(const Setup& setup, double x, double y,
                                Eigen::Vector3d* point) {
  double sx = 0;
  const int s = ScreenAtDesktopX(setup, x, &sx);
  if (s >= 0) *point = setup.screens[s].PointInCamera(sx, y);
  return s;
}

// A screen's pose and size in precision T, for tracing many rays with
// HitScreenFrame (a shaped screen must go through Screen::Trace instead).
template <typename T>
struct ScreenFrame {
  using Vector3 = Eigen::Matrix<T, 3, 1>;
  Eigen::Matrix<T, 3, 3> screen_from_camera;  // rotation
  Vector3 translation;                        // ... and translation
  T pitch_x, pitch_y;                         // mm per pixel
  int width, height;                          // pixels
  bool shaped;                                // has a measured shape
  explicit ScreenFrame(const Screen& screen) {
    const Eigen::Isometry3d inverse = screen.camera_from_screen.inverse();
    screen_from_camera = inverse.linear().cast<T>();
    translation = inverse.translation().cast<T>();
    pitch_x = static_cast<T>(screen.pixel_pitch_mm.x());
    pitch_y = static_cast<T>(screen.pixel_pitch_mm.y());
    width = screen.width_px;
    height = screen.height_px;
    shaped = screen.HasShape();
  }
  // A camera-frame point in the screen's frame.
  Vector3 PointInScreen(const Vector3& x_in_camera) const {
    return screen_from_camera * x_in_camera + translation;
  }
};

// setup.json (see README "File formats"). Throws InputError naming `path`.
Setup ReadSetup(const std::filesystem::path& path);
// With a report, also its "report" object (the measurable tilts and the
// warnings), which ReadSetup ignores.
struct TiltReport;
void WriteSetup(const std::filesystem::path& path, const Setup& setup,
                const TiltReport* report = nullptr);

}  // namespace mesoscan
