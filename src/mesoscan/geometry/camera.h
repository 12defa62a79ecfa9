// Pinhole camera with OpenCV's distortion model and frame (x right, y down,
// z forward; integer pixel coordinates are pixel centres).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "mesoscan/util/image.h"

namespace mesoscan {

struct Camera {
  int width = 0;
  int height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::array<double, 5> distortion{};  // k1, k2, p1, p2, k3

  bool HasDistortion() const;
  // Unit ray through pixel (u, v), from undistorted coordinates.
  Eigen::Vector3d PixelRay(double u, double v) const;
  // Pixel of a point in front of the camera, distortion applied.
  Eigen::Vector2d Project(const Eigen::Vector3d& x_in_camera) const;
};

// Throws InputError("<where>: photo is WxH but the setup's camera is ...")
// when a photo of width x height does not fit the camera.
void RequireCameraSize(const Camera& camera, int width, int height,
                       const std::string& where);

// Unit rays of every pixel, computed once: undistortion is iterative, so
// kernels read rays from this map rather than undistort per pixel.
Plane<Eigen::Vector3f> ComputeRayMap(const Camera& camera);

}  // namespace mesoscan
