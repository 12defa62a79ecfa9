// Pictures of results: angular-error maps and relit normal maps.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

using Rgb8 = Eigen::Matrix<uint8_t, 3, 1>;

// A normal's colour by thesis eq. 5.7, (n + 1) / 2; black for none.
inline Rgb8 NormalColour(const Eigen::Vector3f& n) {
  if (!HasNormal(n)) return Rgb8(0, 0, 0);
  const Eigen::Vector3f c = 127.5f * (n + Eigen::Vector3f::Ones());
  return Rgb8(c.x(), c.y(), c.z());
}
// The ramp of heights and other scalars: t in [0, 1] from blue (low) to
// yellow (high) through magenta.
inline Rgb8 RampColour(float t) {
  return Rgb8(255 * std::min(1.f, 2 * t), 255 * std::max(0.f, 2 * t - 1),
              255 * (1 - t));
}

// An angular error's colour: 0 (blue) through cyan and yellow to max_deg
// (red), white beyond.
Rgb8 ErrorColour(double deg, double max_deg);

// RGB8 (width*height*3): angular error from 0 (blue) to max_deg (red) and
// beyond (white); black where either map has no normal.
std::vector<uint8_t> ErrorMapRgb(const NormalMap& recovered,
                                 const NormalMap& truth, double max_deg);

// The one-page figure of a scan: input (white frame), normals (sample-frame
// colours), confidence, height (colour ramp, with its range), relit; each
// panel labelled. Any input may be empty (its panel stays grey). RGB8.
struct ScanFigure {
  Plane<uint8_t> input, confidence, relit;
  NormalMap normals_in_sample;
  Plane<float> height;  // mm
  std::string title;
};
Plane<Rgb8> MakeScanFigure(const ScanFigure& figure);
// MakeScanFigure written as an RGB PNG.
void WriteScanFigure(const std::filesystem::path& path,
                     const ScanFigure& figure);

}  // namespace mesoscan
