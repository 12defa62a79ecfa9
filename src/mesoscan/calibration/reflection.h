// Mirror geometry shared by the renderer and the calibrations: reflecting a
// direction, the reflection across a plane (eq. 2.13-2.15), rays meeting a
// sphere.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <optional>

namespace mesoscan {

// Direction d reflected by a mirror of unit normal n (either side).
inline Eigen::Vector3d Reflect(const Eigen::Vector3d& d,
                               const Eigen::Vector3d& n) {
  return d - 2 * d.dot(n) * n;
}

// The reflection across the plane n.x = distance (n unit), an improper
// affine map: x -> x - 2 (n.x - distance) n. Equal to T_CM M T_CM^-1 of
// eq. 2.15 for the mirror frame whose z = 0 is that plane.
inline Eigen::Affine3d ReflectionAcrossPlane(const Eigen::Vector3d& n,
                                             double distance) {
  Eigen::Affine3d h = Eigen::Affine3d::Identity();
  h.linear() = Eigen::Matrix3d::Identity() - 2 * n * n.transpose();
  h.translation() = 2 * distance * n;
  return h;
}

// The same for the plane z = offset of a frame given as camera_from_frame.
inline Eigen::Affine3d ReflectionAcrossFramePlane(
    const Eigen::Isometry3d& camera_from_frame, double offset = 0) {
  const Eigen::Vector3d n = camera_from_frame.linear().col(2);
  return ReflectionAcrossPlane(n,
                               n.dot(camera_from_frame.translation()) + offset);
}

// Nearest t > 0 with |origin + t dir - centre| = radius (dir unit).
inline std::optional<double> RaySphere(const Eigen::Vector3d& origin,
                                       const Eigen::Vector3d& dir,
                                       const Eigen::Vector3d& centre,
                                       double radius) {
  const Eigen::Vector3d oc = origin - centre;
  const double b = oc.dot(dir);
  const double disc = b * b - (oc.squaredNorm() - radius * radius);
  if (disc < 0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t <= 0) return std::nullopt;
  return t;
}

}  // namespace mesoscan
