// Synthetic calibration photos with known ground truth: a small ray caster
// through the camera model (distortion included), supersampled, with noise
// and defocus. Scenes: a target on a plane; a planar mirror carrying a target
// and reflecting a screen (thesis 2.2.1); a chrome ball reflecting a screen
// (2.2.2).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>

#include "mesoscan/calibration/mirror_calibration.h"
#include "mesoscan/calibration/target.h"
#include "mesoscan/geometry/camera.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct PhotoRenderOptions {
  int supersample = 3;     // samples per pixel side
  double noise_sigma = 0;  // Gaussian noise, 8-bit levels
  double blur_sigma = 0;   // defocus, pixels (0 = sharp)
  uint64_t seed = 1;
  void Check() const;
};

// 8-bit grey photo whose pixel is the mean of `radiance` (8-bit levels) over
// the unit camera-frame rays of its sub-samples.
Plane<uint8_t> RenderPhoto(
    const Camera& camera,
    const std::function<double(const Eigen::Vector3d& ray)>& radiance,
    const PhotoRenderOptions& options);

// Black marks on white paper at camera_from_target, the target's points at
// TargetPoints().
Plane<uint8_t> RenderTarget(const Camera& camera,
                            const Eigen::Isometry3d& camera_from_target,
                            const TargetOptions& target,
                            const PhotoRenderOptions& options);

// What a screen shows: one grey level per screen pixel (255 = full white).
struct ScreenImage {
  Screen screen;
  const Plane<uint8_t>* pixels = nullptr;  // screen.width_px x height_px
  // Level seen along a ray (origin, dir) in the camera frame; nullopt when
  // the ray misses the screen or hits its back.
  std::optional<double> Trace(const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& dir) const;
};

// A planar front-surface mirror of mirror_size_mm (mirror frame: the mirror
// spans [0, w] x [0, h] on z = 0, z pointing away from the camera) with a
// target printed on it at target_origin_mm, reflecting `screen`. The
// reflecting plane lies mirror_offset_mm behind the printed target (glass).
struct MirrorScene {
  Eigen::Isometry3d camera_from_mirror = Eigen::Isometry3d::Identity();
  Eigen::Vector2d mirror_size_mm{200, 150};
  std::optional<TargetOptions> target;  // none: a bare mirror
  Eigen::Vector2d target_origin_mm{10, 10};
  double mirror_offset_mm = 0;
  ScreenImage screen;

  // Where a camera ray meets the mirror's front plane inside its area, in
  // mirror-frame mm.
  std::optional<Eigen::Vector2d> MirrorPoint(const Eigen::Vector3d& ray) const;
  // The printed sheet in mirror-frame mm (empty for a bare mirror).
  Eigen::AlignedBox2d Sheet() const;
};
Plane<uint8_t> RenderMirrorPhoto(const Camera& camera, const MirrorScene& scene,
                                 const PhotoRenderOptions& options);

// A ready-made rig for tests and experiments: a 640x480 camera (f = 600 px,
// mild distortion), a 24" 1920x1080 screen beside it facing the scene,
// slightly turned, and `poses` mirror poses (up to 6) 300 mm away, each
// tilted differently about two axes, reflecting the screen's centre.
// camera_scale multiplies the camera's size and focal length (3: a
// 1920x1440 camera with the same field of view).
struct MirrorRig {
  Camera camera;
  Screen screen;
  ScreenBoard board;
  Plane<uint8_t> screen_image;  // the board, full screen
  std::vector<MirrorScene> scenes;
};
MirrorRig MakeMirrorRig(int poses, bool mirror_target, int camera_scale = 1);

// The boards' corners as a detector would return them from photos of the
// rig: exact projections plus Gaussian noise of `noise_px` (seeded); screen
// corners only where the camera sees them in the mirror, off its board.
std::vector<MirrorObservation> SimulateMirrorObservations(const MirrorRig& rig,
                                                          double noise_px,
                                                          uint64_t seed);

// A chrome ball of radius_mm at centre_in_camera on a dark cloth, reflecting
// the screen (showing each of `screen_images` in turn) and a dim room. The
// reflection geometry is traced once for all images; only the ball's
// bounding box is traced.
struct BallScene {
  Eigen::Vector3d centre_in_camera{0, 0, 300};
  double radius_mm = 25;
  Screen screen;
};
std::vector<Plane<uint8_t>> RenderBallPhotos(
    const Camera& camera, const BallScene& scene,
    const std::vector<Plane<uint8_t>>& screen_images,
    const PhotoRenderOptions& options);

}  // namespace mesoscan
