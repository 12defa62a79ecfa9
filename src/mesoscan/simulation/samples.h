// Samples: a relief over the base plane, in the sample frame (u along the
// camera's x projected on the plane, v "up", z toward the camera; mm), centred
// on setup.json's sample point.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mesoscan/util/image.h"

namespace mesoscan {

class Sample {
 public:
  virtual ~Sample() = default;
  // Unit normal (sample frame) at plane point (u, v) mm.
  virtual Eigen::Vector3d NormalAt(double u, double v) const = 0;
};

// Built-in reliefs, generated analytically (exact ground truth):
//   "wall"  : running-bond bricks with pillowed faces in flat mortar,
//   "bumps" : the thesis's "simple bumps", a grid of Gaussian bumps,
//   "coin"  : a coin-like disc: rounded rim, a raised portrait, a ring of
//             beads, diagonal guilloche lines on the field,
//   "flat"  : the bare base plane (a mirror).
std::vector<std::string> BuiltInSampleNames();
// Throws InputError for an unknown name.
std::unique_ptr<Sample> MakeBuiltInSample(const std::string& name);

// Normal-map PNG (eq. 5.11, sample frame, black = none -> treated as flat),
// `mm_per_pixel` on the plane, centred on the sample point; flat outside.
std::unique_ptr<Sample> LoadNormalMapSample(const std::filesystem::path& path,
                                            double mm_per_pixel);
// Height map: .npy (HxW, any numeric dtype) or 16-bit PNG; height in mm =
// value * mm_per_unit. Normals by central differences.
std::unique_ptr<Sample> LoadHeightMapSample(const std::filesystem::path& path,
                                            double mm_per_pixel,
                                            double mm_per_unit);

// A height function h(u, v) in mm, with normals from its numeric gradient.
class HeightFieldSample : public Sample {
 public:
  virtual double HeightAt(double u, double v) const = 0;
  Eigen::Vector3d NormalAt(double u, double v) const override;
};

// The heights (mm) of built-in sample `name` on a width x height grid of
// `mm_per_pixel`, in LoadHeightMapSample's layout (pixel (x, y) centred at
// u = (x - (W-1)/2) p, v = -(y - (H-1)/2) p: row 0 on top), so that the
// map loads back as the same relief. "flat" is all zeros. Throws
// InputError for an unknown name or a bad grid.
Plane<float> BuiltInHeightMap(const std::string& name, int width, int height,
                              double mm_per_pixel);

}  // namespace mesoscan
