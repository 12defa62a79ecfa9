#include "mesoscan/io/normal_map_io.h"

#include <Eigen/Geometry>
#include <cstring>
#include <vector>

#include "mesoscan/io/image_io.h"
#include "mesoscan/io/npy.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace fs = std::filesystem;

void WriteNormalsNpy(const fs::path& path, const NormalMap& normals) {
  std::vector<float> values(normals.size() * 3);
  for (std::size_t i = 0; i < normals.size(); ++i)
    for (int c = 0; c < 3; ++c) values[3 * i + c] = normals.data()[i][c];
  WriteNpy(path,
           {static_cast<std::size_t>(normals.height()),
            static_cast<std::size_t>(normals.width()), 3},
           values.data());
}

NormalMap ReadNormalsNpy(const fs::path& path) {
  const NpyArray array = ReadNpy(path);
  Require(array.shape.size() == 3 && array.shape[2] == 3, path.string(),
          "expected an HxWx3 normal array");
  NormalMap normals(static_cast<int>(array.shape[1]),
                    static_cast<int>(array.shape[0]));
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
  if (!array.values.empty())
    std::memcpy(normals.data()->data(), array.values.data(),
                array.values.size() * sizeof(float));
  return normals;
}

void WriteNormalsPng(const fs::path& path, const NormalMap& normals,
                     const Eigen::Matrix3f& png_from_camera) {
  std::vector<uint16_t> rgb(normals.size() * 3, 0);
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const Eigen::Vector3f& n = normals.data()[i];
    if (!HasNormal(n)) continue;
    const Eigen::Vector3f p = png_from_camera * n;
    for (int c = 0; c < 3; ++c) {
      const float v = std::clamp((p[c] + 1.f) * 0.5f, 0.f, 1.f);
      // Keep a real normal off pure black, which means "no normal".
      rgb[3 * i + c] = static_cast<uint16_t>(std::lround(v * 65535.f));
    }
    if (rgb[3 * i] == 0 && rgb[3 * i + 1] == 0 && rgb[3 * i + 2] == 0)
      rgb[3 * i + 2] = 1;
  }
  WriteRgb16(path, normals.width(), normals.height(), rgb.data());
}

NormalMap ReadNormalsPng(const fs::path& path) {
  int width = 0, height = 0;
  std::vector<uint16_t> rgb;
  ReadRgb16(path, &width, &height, &rgb);
  NormalMap normals(width, height);
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const uint16_t* p = &rgb[3 * i];
    if (p[0] == 0 && p[1] == 0 && p[2] == 0) {
      normals.data()[i] = NoNormal();
      continue;
    }
    Eigen::Vector3f n(p[0], p[1], p[2]);
    n = n / 65535.f * 2.f - Eigen::Vector3f::Ones();
    normals.data()[i] = n.norm() > 1e-6f ? n.normalized() : NoNormal();
  }
  return normals;
}

void WriteMaskPng(const fs::path& path, const NormalMap& normals) {
  Plane<uint8_t> mask(normals.width(), normals.height());
  for (std::size_t i = 0; i < normals.size(); ++i)
    mask.data()[i] = HasNormal(normals.data()[i]) ? 255 : 0;
  WriteGray8(path, mask);
}

}  // namespace mesoscan
