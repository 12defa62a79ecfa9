#include <CLI/CLI.hpp>
#include <cstdio>

#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/evaluation/visualize.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/surface/integrate.h"
#include "mesoscan/surface/mesh.h"
#include "mesoscan/surface/relight.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace fs = std::filesystem;

int RunIntegrate(int argc, char** argv) {
  CLI::App app(
      "Integrate a recovered normal map into a height map (mm), a mesh and "
      "a relit picture; with --capture also the one-page scan figure.",
      "mesoscan integrate");
  std::string normals_path, setup_path, out, capture, method = "poisson";
  bool no_mesh = false;
  IntegrateOptions integrate;
  RelightOptions relight;
  std::vector<double> light{-1, 1, 1.5};
  app.add_option("--normals", normals_path, "normals.npy from recover")
      ->required();
  app.add_option("--setup", setup_path,
                 "setup.json (default: the capture's, with --capture)");
  app.add_option("--out", out, "output folder")->required();
  app.add_option("--capture", capture,
                 "capture folder: its setup and white frame for the figure");
  app.add_option("--method", method, "fc, dct, poisson or robust")
      ->capture_default_str();
  app.add_option("--discontinuity-mm", integrate.discontinuity_mm,
                 "robust: residual at which an edge's weight halves")
      ->capture_default_str();
  app.add_option("--light", light,
                 "relighting: direction to the light, "
                 "sample frame (x right, y up, z out)")
      ->expected(3)
      ->delimiter(',');
  app.add_flag("--no-mesh", no_mesh, "skip mesh.ply and mesh.obj");
  return RunParsed("integrate", &app, argc, argv, [&] {
    integrate.method = ParseIntegrationMethod(method);
    relight.light = Eigen::Vector3d(light[0], light[1], light[2]);
    relight.Check();
    CaptureManifest manifest;
    if (!capture.empty()) manifest = ReadCaptureManifest(capture);
    if (setup_path.empty()) {
      Require(!capture.empty(), "--setup", "give --setup or --capture");
      setup_path = manifest.setup.string();
    }
    const Setup setup = ReadSetup(setup_path);
    const NormalMap normals = ReadNormalsNpy(normals_path);
    const SurfaceResult result =
        ReconstructSurface(normals, setup, integrate, relight);
    WriteSurfaceResult(out, result, !no_mesh);
    std::printf(
        "wrote %s/height.npy, height.png(.json), height.exr, "
        "relit.png%s (%.4f mm per pixel)\n",
        out.c_str(), no_mesh ? "" : ", mesh.ply, mesh.obj",
        result.mm_per_pixel);
    if (!capture.empty()) {
      ScanFigure f;
      if (!manifest.white.empty())
        f.input = ToGray8(ReadIntensity(manifest.white));
      const fs::path confidence =
          fs::path(normals_path).parent_path() / "confidence.png";
      if (fs::exists(confidence)) f.confidence = ReadGray8(confidence);
      f.normals_in_sample = result.normals_in_sample.Clone();
      f.height = result.height.Clone();
      f.relit = result.relit.Clone();
      f.title = "mesoscan: " + fs::path(capture).filename().string();
      WriteScanFigure(fs::path(out) / "figure.png", f);
      std::printf("wrote %s/figure.png\n", out.c_str());
    }
    return 0;
  });
}

}  // namespace mesoscan
