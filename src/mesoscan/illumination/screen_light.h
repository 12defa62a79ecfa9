// The screens as many small area emitters (light blocks or screen cells),
// and the diffuse irradiance they give a Lambertian point: shared by the
// renderer (diffuse reflection) and the recovery (photometric stereo for
// pixels without a highlight, thesis ch. 8).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "mesoscan/geometry/setup.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

// Small emitters, structure of arrays: position (camera frame), emit
// direction, area (mm^2).
struct Emitters {
  std::vector<float> x, y, z, ex, ey, ez, area;
  void Add(const Eigen::Vector3d& p, const Eigen::Vector3d& e, double a);
  int size() const { return static_cast<int>(x.size()); }
};

// Cells of `cell_px` x `cell_px` screen pixels; `extents` gets (screen, x0,
// y0, x1, y1) of each.
Emitters ScreenCells(const Setup& setup, int cell_px,
                     std::vector<std::array<int, 5>>* extents);
// Mean emission of every cell under every image ([image][screen] 8-bit
// values through `lut`): result[cell * images + image].
std::vector<float> CellEmission(
    const std::vector<std::array<int, 5>>& extents,
    const std::vector<std::vector<Plane<uint8_t>>>& images,
    const std::array<float, 256>& lut);

// Per camera pixel and image j, the vector D_j = sum_l E_jl Omega_l c_l^k
// L_l / pi (Omega_l the solid angle of emitter l, c_l the cosine off its
// normal, k the LCD falloff, L_l the unit direction to it): a Lambertian
// point of normal N and albedo a reflects a max(0, N . D_j). Computed on the
// base-plane points of a coarse pixel grid (it varies slowly), interpolated.
class DiffuseBasis {
 public:
  DiffuseBasis(const Setup& setup, const Emitters& emitters,
               const std::vector<float>& emission, int images, int step,
               double lcd_falloff);
  int images() const { return m_; }
  Eigen::Vector3f At(int x, int y, int image) const;
  // Every image's vector at pixel (x, y): out[3 j + c] (3 x images floats).
  void AllAt(int x, int y, float* out) const;
  // The grid: node (gx, gy) lies at pixel (gx, gy) * step (clamped to the
  // image); At interpolates between nodes.
  int step() const { return step_; }
  int grid_width() const { return gw_; }
  int grid_height() const { return gh_; }
  const Eigen::Vector3f& Node(int gx, int gy, int image) const {
    return grid_[(static_cast<std::size_t>(gy) * gw_ + gx) * m_ + image];
  }

 private:
  int m_, step_, gw_, gh_;
  std::vector<Eigen::Vector3f> grid_;  // (gy * gw + gx) * m + j
};

}  // namespace mesoscan
