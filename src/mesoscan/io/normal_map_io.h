// Normal maps: HxW unit vectors, NaN where a pixel has no normal.
#pragma once

#include <Eigen/Core>
#include <filesystem>

#include "mesoscan/util/image.h"

namespace mesoscan {

using NormalMap = Plane<Eigen::Vector3f>;

inline bool HasNormal(const Eigen::Vector3f& n) { return n.allFinite(); }
inline Eigen::Vector3f NoNormal() {
  return Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
}

// normals.npy: HxWx3 float32.
void WriteNormalsNpy(const std::filesystem::path& path,
                     const NormalMap& normals);
// Throws InputError naming `path` unless the array is HxWx3.
NormalMap ReadNormalsNpy(const std::filesystem::path& path);

// 16-bit RGB PNG by thesis eq. 5.7, (n+1)/2, of png_from_camera * n; black
// where there is no normal.
void WriteNormalsPng(const std::filesystem::path& path,
                     const NormalMap& normals,
                     const Eigen::Matrix3f& png_from_camera);
// Reads a normal-map PNG (8 or 16 bit) by eq. 5.11; pure black means none.
// Normals are renormalised; they stay in the PNG's own frame.
NormalMap ReadNormalsPng(const std::filesystem::path& path);

// 8-bit mask: 255 where a normal exists.
void WriteMaskPng(const std::filesystem::path& path, const NormalMap& normals);

}  // namespace mesoscan
