// Height-map and mesh files: height.npy (float32 mm, NaN outside), a 16-bit
// PNG with its scale in a JSON sidecar, OpenEXR (float32), and triangle
// meshes (PLY binary, OBJ text) with per-vertex normals, in the sample frame
// (x along u, y along v "up", z toward the camera; mm).
#pragma once

#include <filesystem>

#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

void WriteHeightNpy(const std::filesystem::path& path,
                    const Plane<float>& height);
// 0 = no height; 1..65535 spans [min, max]; `path` + ".json" holds
// {"mm_per_unit", "offset_mm"}: height = offset + (value - 1) * mm_per_unit.
void WriteHeightPng16(const std::filesystem::path& path,
                      const Plane<float>& height);
void WriteHeightExr(const std::filesystem::path& path,
                    const Plane<float>& height);

// One vertex per pixel with a height, two triangles per 2x2 block whose
// corners all have one. `normals_in_sample` may be empty (no normals).
struct Mesh {
  std::vector<Eigen::Vector3f> vertices, normals;
  std::vector<Eigen::Vector3i> triangles;
};
Mesh MeshFromHeight(const Plane<float>& height, double mm_per_pixel,
                    const NormalMap& normals_in_sample);
void WriteMeshPly(const std::filesystem::path& path, const Mesh& mesh);
void WriteMeshObj(const std::filesystem::path& path, const Mesh& mesh);

// What `mesoscan integrate` writes: height.npy, height.png (+ .json),
// height.exr, relit.png and, with `mesh`, mesh.ply and mesh.obj.
struct SurfaceResult {
  Plane<float> height;  // mm, NaN outside
  NormalMap normals_in_sample;
  Plane<uint8_t> relit;
  double mm_per_pixel = 0;
};
void WriteSurfaceResult(const std::filesystem::path& dir,
                        const SurfaceResult& result, bool mesh);

// Normals (camera frame) to sample-frame normals: the frame of meshes,
// normal-map PNGs and relighting.
NormalMap NormalsInSample(const NormalMap& normals_in_camera,
                          const Eigen::Matrix3f& sample_from_camera);

}  // namespace mesoscan
