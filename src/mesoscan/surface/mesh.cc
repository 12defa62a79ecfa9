#include "mesoscan/surface/mesh.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "mesoscan/io/image_io.h"
#include "mesoscan/io/npy.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace fs = std::filesystem;
namespace {

// `image` encoded by OpenCV as `ext` (".png", ".exr") into `path`, atomically.
void WriteEncoded(const fs::path& path, const std::string& ext,
                  const cv::Mat& image) {
  WriteAtomically(path, [&](const fs::path& temp) {
    std::vector<uchar> bytes;
    Require(cv::imencode(ext, image, bytes), path.string(),
            ext + " encoding failed");
    std::ofstream out(temp, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    Require(static_cast<bool>(out), path.string(), "write failed");
  });
}

}  // namespace

void WriteHeightNpy(const fs::path& path, const Plane<float>& height) {
  WriteNpy(path, {std::size_t(height.height()), std::size_t(height.width())},
           height.data());
}

void WriteHeightPng16(const fs::path& path, const Plane<float>& height) {
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < height.size(); ++i)
    if (std::isfinite(height.data()[i])) {
      lo = std::min(lo, height.data()[i]);
      hi = std::max(hi, height.data()[i]);
    }
  if (!(hi >= lo)) lo = hi = 0;
  const double unit = hi > lo ? (hi - lo) / 65534.0 : 1.0;
  cv::Mat m(height.height(), height.width(), CV_16U);
  for (int y = 0; y < height.height(); ++y)
    for (int x = 0; x < height.width(); ++x) {
      const float v = height(x, y);
      m.at<uint16_t>(y, x) =
          std::isfinite(v)
              ? static_cast<uint16_t>(1 + std::lround((v - lo) / unit))
              : 0;
    }
  WriteEncoded(path, ".png", m);
  nlohmann::json j{{"mm_per_unit", unit},
                   {"offset_mm", lo},
                   {"formula",
                    "height_mm = offset_mm + (value - 1) * "
                    "mm_per_unit; value 0 = no height"}};
  WriteTextFile(path.string() + ".json", j.dump(2) + "\n");
}

void WriteHeightExr(const fs::path& path, const Plane<float>& height) {
  cv::Mat m(height.height(), height.width(), CV_32F,
            const_cast<float*>(height.data()));
  WriteEncoded(path, ".exr", m);
}

Mesh MeshFromHeight(const Plane<float>& height, double mm_per_pixel,
                    const NormalMap& normals) {
  const int w = height.width(), h = height.height();
  const bool with_normals = !normals.empty();
  std::vector<int> index(static_cast<std::size_t>(w) * h, -1);
  Mesh mesh;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float z = height(x, y);
      if (!std::isfinite(z)) continue;
      index[y * w + x] = static_cast<int>(mesh.vertices.size());
      // Image centre at the origin; image y runs along -v.
      mesh.vertices.emplace_back((x - 0.5f * (w - 1)) * mm_per_pixel,
                                 (0.5f * (h - 1) - y) * mm_per_pixel, z);
      if (with_normals) {
        const Eigen::Vector3f n = normals(x, y);
        mesh.normals.push_back(HasNormal(n) ? n : Eigen::Vector3f(0, 0, 1));
      }
    }
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x) {
      const int a = index[y * w + x], b = index[y * w + x + 1],
                c = index[(y + 1) * w + x], d = index[(y + 1) * w + x + 1];
      if (a < 0 || b < 0 || c < 0 || d < 0) continue;
      // Counter-clockwise seen from +z (image y is flipped).
      mesh.triangles.emplace_back(a, c, b);
      mesh.triangles.emplace_back(b, c, d);
    }
  return mesh;
}

void WriteSurfaceResult(const fs::path& dir, const SurfaceResult& r,
                        bool mesh) {
  EnsureDirectory(dir);
  WriteHeightNpy(dir / "height.npy", r.height);
  WriteHeightPng16(dir / "height.png", r.height);
  WriteHeightExr(dir / "height.exr", r.height);
  WriteGray8(dir / "relit.png", r.relit);
  if (mesh) {
    const Mesh m =
        MeshFromHeight(r.height, r.mm_per_pixel, r.normals_in_sample);
    WriteMeshPly(dir / "mesh.ply", m);
    WriteMeshObj(dir / "mesh.obj", m);
  }
}

NormalMap NormalsInSample(const NormalMap& normals,
                          const Eigen::Matrix3f& sample_from_camera) {
  NormalMap out(normals.width(), normals.height(), NoNormal());
  for (std::size_t i = 0; i < normals.size(); ++i)
    if (HasNormal(normals.data()[i]))
      out.data()[i] = sample_from_camera * normals.data()[i];
  return out;
}

void WriteMeshPly(const fs::path& path, const Mesh& mesh) {
  const bool with_normals = !mesh.normals.empty();
  WriteAtomically(path, [&](const fs::path& temp) {
    std::ofstream out(temp, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\ncomment mesoscan height "
           "map, mm, sample frame\nelement vertex "
        << mesh.vertices.size()
        << "\nproperty float x\nproperty float y\nproperty float z\n";
    if (with_normals)
      out << "property float nx\nproperty float ny\nproperty float nz\n";
    out << "element face " << mesh.triangles.size()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      out.write(reinterpret_cast<const char*>(mesh.vertices[i].data()), 12);
      if (with_normals)
        out.write(reinterpret_cast<const char*>(mesh.normals[i].data()), 12);
    }
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const unsigned char three = 3;
      out.write(reinterpret_cast<const char*>(&three), 1);
      out.write(reinterpret_cast<const char*>(t.data()), 12);
    }
    Require(static_cast<bool>(out), path.string(), "write failed");
  });
}

void WriteMeshObj(const fs::path& path, const Mesh& mesh) {
  const bool with_normals = !mesh.normals.empty();
  WriteAtomically(path, [&](const fs::path& temp) {
    std::FILE* f = std::fopen(temp.c_str(), "wb");
    Require(f != nullptr, path.string(), "cannot open for writing");
    std::fprintf(f, "# mesoscan height map, mm, sample frame\n");
    for (const auto& v : mesh.vertices)
      std::fprintf(f, "v %.5f %.5f %.6f\n", v.x(), v.y(), v.z());
    for (const auto& n : mesh.normals)
      std::fprintf(f, "vn %.5f %.5f %.5f\n", n.x(), n.y(), n.z());
    for (const auto& t : mesh.triangles) {
      if (with_normals)
        std::fprintf(f, "f %d//%d %d//%d %d//%d\n", t[0] + 1, t[0] + 1,
                     t[1] + 1, t[1] + 1, t[2] + 1, t[2] + 1);
      else
        std::fprintf(f, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    const bool ok = std::ferror(f) == 0;
    Require(std::fclose(f) == 0 && ok, path.string(), "write failed");
  });
}

}  // namespace mesoscan
