#include <CLI/CLI.hpp>
#include <cstdio>

#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/recovery/bilateral_filter.h"
#include "mesoscan/util/file.h"

namespace mesoscan {

int RunFilter(int argc, char** argv) {
  CLI::App app(
      "Edge-preserving bilateral filter (Tomasi-Manduchi) for a normal map; "
      "writes "
      "normals.npy, normals.png and mask.png.",
      "mesoscan filter");
  std::string in, out, setup_path;
  BilateralOptions o;
  app.add_option("--normals", in, "normals.npy")->required();
  app.add_option("--out", out, "output folder")->required();
  app.add_option("--setup", setup_path,
                 "setup.json, for the PNG's sample frame (default: camera "
                 "frame flipped to face the viewer)");
  app.add_option("--sigma-spatial", o.sigma_spatial, "pixels")
      ->capture_default_str();
  app.add_option("--sigma-range", o.sigma_range, "normal vector distance")
      ->capture_default_str();
  app.add_option("--radius", o.radius, "window half size, 0 = 2 sigma")
      ->capture_default_str();
  app.add_flag("--fill-holes", o.fill_holes,
               "fill pixels without a normal from their neighbours");
  return RunParsed("filter", &app, argc, argv, [&] {
    const NormalMap normals = ReadNormalsNpy(in);
    const NormalMap filtered = BilateralFilterNormals(normals, o);
    Eigen::Matrix3f png_from_camera = Eigen::Vector3f(1, -1, -1).asDiagonal();
    if (!setup_path.empty())
      png_from_camera = ReadSetup(setup_path).SampleFromCamera().cast<float>();
    EnsureDirectory(out);
    WriteNormalsNpy(std::filesystem::path(out) / "normals.npy", filtered);
    WriteNormalsPng(std::filesystem::path(out) / "normals.png", filtered,
                    png_from_camera);
    WriteMaskPng(std::filesystem::path(out) / "mask.png", filtered);
    std::printf("wrote %s/normals.npy, normals.png, mask.png\n", out.c_str());
    return 0;
  });
}

}  // namespace mesoscan
