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
// A normal with too few normals around it, or none near it, is more likely a
// chance agreement of a candidate search (micro periods: a footprint that
// saw two places) than a surface: phase models without a screen-wide period
// reject such normals.
struct NeighbourOptions {
  int min_neighbours = 4;   // of the 8 around; 0: off
  double max_degrees = 15;  // ... and at least one this close
  void Check() const;       // throws InputError
};
// Clears (NaN) the normals of `normals` that fail; returns how many.
long RejectIsolatedNormals(const NeighbourOptions& options, NormalMap* normals);

// The same, using the map's continuous positions where it has them.
NormalMap NormalsFromLights(const LightGrid& grid, const SurfacePoints& points,
                            const LightMap& map);

// The camera-frame point on a screen that each pixel sees (NaN where none),
// and that screen's index + 1 (0: none): what deflectometry tools compare.
struct ScreenPointMap {
  Plane<Eigen::Vector3f> point;
  Plane<uint8_t> screen;
  ScreenPointMap() = default;
  ScreenPointMap(int width, int height);
};
// From decoded desktop positions (PHASESHIFT): every position's point. With
// `normals`, also each pixel's normal on the base plane in the same pass
// (what NormalsFromScreenPoints gives without heights).
ScreenPointMap ScreenPointsFromPositions(const Setup& setup,
                                         const PhaseMap& map,
                                         const SurfacePoints* points = nullptr,
                                         NormalMap* normals = nullptr);
// Normals from the screen points pixels see (PHASESHIFT): L points to that
// point. NaN where `screen_points` has none. With `height` (mm above the
// base plane, toward the camera; NaN: on the plane) each pixel's surface
// point moves along its ray to that height.
NormalMap NormalsFromScreenPoints(const Setup& setup,
                                  const SurfacePoints& points,
                                  const ScreenPointMap& screen_points,
                                  const Plane<float>* height = nullptr);
// Clears (NaN, screen 0) the points of the pixels `normals` has none for.
void KeepScreenPointsWithNormals(const NormalMap& normals, ScreenPointMap* map);
// From decoded lights (the light-grid methods): the light's block centre,
// or the map's continuous position where it has one, where `normals` has a
// normal.
ScreenPointMap ScreenPointsFromLights(const LightGrid& grid,
                                      const LightMap& map,
                                      const NormalMap& normals);

// Surface slopes dz/dx, dz/dy of each normal in the sample frame
// (Setup::SampleFromCamera), H x W x 2 interleaved; NaN where none.
std::vector<float> SlopesInSampleFrame(const Setup& setup,
                                       const NormalMap& normals);

}  // namespace mesoscan
