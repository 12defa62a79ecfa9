// Normals from decoded lights (thesis eq. 5.4-5.6): the surface point of a
// pixel is its ray's hit on the base plane, L points to the light's block
// centre, V to the camera centre, N = (L + V) / |L + V|.
#pragma once

#include <cstdint>

#include "mesoscan/decoding/light_map.h"
#include "mesoscan/decoding/phase_shift_decode.h"
#include "mesoscan/geometry/light_grid.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

// The base-plane point of every pixel, in the camera frame: from K on the fly
// when the camera has no distortion, from a precomputed map of undistorted
// rays when it has (undistortion is iterative).
class SurfacePoints {
 public:
  explicit SurfacePoints(const Setup& setup);
  int width() const { return width_; }
  int height() const { return height_; }
  // NaN where the pixel's ray misses the plane.
  Eigen::Vector3f operator()(int x, int y) const {
    const Eigen::Vector3f ray =
        rays_.empty() ? Eigen::Vector3f((x - cx_ - skew_ * (y - cy_)) * inv_fx_,
                                        (y - cy_) * inv_fy_, 1.f)
                      : rays_(x, y);
    const float denom = normal_.dot(ray);
    const float t = denom != 0 ? offset_ / denom : -1.f;
    return t > 0 ? Eigen::Vector3f(t * ray) : NoNormal();
  }
  // Row y as three coordinate arrays of width() floats (NaN where none).
  void Row(int y, float* px, float* py, float* pz) const;

 private:
  int width_, height_;
  float cx_, cy_, inv_fx_, inv_fy_, skew_;
  Eigen::Vector3f normal_;
  float offset_;  // normal . point of the plane
  Plane<Eigen::Vector3f> rays_;
};

// `light` holds light indices, -1 for none.
NormalMap NormalsFromLights(const LightGrid& grid, const SurfacePoints& points,
                            PlaneView<const int32_t> light);
// Normals from decoded desktop positions (PHASESHIFT): L points to that
// screen point. NaN where the map has none. With `height` (mm above the base
// plane, toward the camera; NaN: on the plane) each pixel's surface point
// moves along its ray to that height.
NormalMap NormalsFromScreenPositions(const Setup& setup,
                                     const SurfacePoints& points,
                                     const PhaseMap& map,
                                     const Plane<float>* height = nullptr);
// The same, using the map's continuous positions where it has them.
NormalMap NormalsFromLights(const LightGrid& grid, const SurfacePoints& points,
                            const LightMap& map);

}  // namespace mesoscan
