// Synthetic photos of calibration targets with known ground truth: a small
// ray caster through the camera model (distortion included), supersampled.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

#include "mesoscan/calibration/camera_calibration.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct TargetRenderOptions {
  int supersample = 3;     // samples per pixel side
  double noise_sigma = 0;  // Gaussian noise, 8-bit levels
  double blur_sigma = 0;   // defocus, pixels (0 = sharp)
  uint64_t seed = 1;
  void Check() const;
};

// 8-bit grey photo of `target` (black marks on white paper with a margin of
// one spacing) at camera_from_target, the target's points at TargetPoints().
Plane<uint8_t> RenderTarget(const Camera& camera,
                            const Eigen::Isometry3d& camera_from_target,
                            const TargetOptions& target,
                            const TargetRenderOptions& options);

}  // namespace mesoscan
