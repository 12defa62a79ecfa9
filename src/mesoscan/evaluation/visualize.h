// Pictures of results: angular-error maps and relit normal maps.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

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
Plane<Eigen::Matrix<uint8_t, 3, 1>> MakeScanFigure(const ScanFigure& figure);
// MakeScanFigure written as an RGB PNG.
void WriteScanFigure(const std::filesystem::path& path,
                     const ScanFigure& figure);

}  // namespace mesoscan
