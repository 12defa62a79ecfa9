#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>

#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/evaluation/metrics.h"
#include "mesoscan/evaluation/visualize.h"
#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/geometry/light_grid.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/simulation/simulated_capture.h"
#include "mesoscan/surface/integrate.h"
#include "mesoscan/surface/mesh.h"
#include "mesoscan/surface/relight.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace fs = std::filesystem;

int RunDemo(int argc, char** argv) {
  CLI::App app(
      "Simulate a scan of a built-in sample (a webcam above a desk monitor, "
      "the thesis's two screens, or a laptop), recover its normal map, and "
      "report the accuracy against ground truth. No hardware.",
      "mesoscan demo");
  std::string out = "mesoscan-demo", sample = "coin", size = "640x480",
              type = "CODEDILLUMINATION_GRAY_COMPLEMENTS";
  std::string lights_text = "auto";
  std::string rig = "monitor";
  SimulateOptions sim;
  app.add_option("--out", out, "output folder")->capture_default_str();
  app.add_option("--sample", sample, "wall, bumps, coin or flat")
      ->capture_default_str();
  app.add_option("--size", size, "camera size")->capture_default_str();
  app.add_option("--lights", lights_text,
                 "lights per side (lights x lights in all); auto: 96 on the "
                 "monitor, whose screen spans twice the laptop's angle, 64 "
                 "(the thesis's) on the others")
      ->capture_default_str();
  app.add_option("--type", type, "model type")->capture_default_str();
  app.add_option(
         "--rig", rig,
         "monitor: a webcam above a 27\" 2560x1440 monitor, the sample 150 mm "
         "in front (setup camera-above-screen --screen-px 2560x1440 "
         "--pitch-mm 0.2331 --distance-mm 150); laptop: setup "
         "camera-above-screen's defaults (a 15.6\" panel at 250 mm); "
         "two-screen: the thesis's two screens (fig. 5.1b-c)")
      ->capture_default_str();
  std::string sample_tilt = "auto";
  app.add_option("--sample-tilt-deg", sample_tilt,
                 "the sample's tilt toward the (left) screen, as `setup` "
                 "takes it: auto centres the flat base's reflection on it; "
                 "0 is the thesis's parallel sample (with --rig two-screen, "
                 "the thesis's tables)")
      ->capture_default_str();
  AddRenderOptions(&app, &sim.render);
  return RunParsed("demo", &app, argc, argv, [&] {
    const auto start = std::chrono::steady_clock::now();
    Require(rig == "monitor" || rig == "laptop" || rig == "two-screen", "--rig",
            "'" + rig + "': use monitor, laptop or two-screen");
    int width = 0, height = 0;
    ParseSize(size, "--size", &width, &height);
    Setup setup;
    if (rig == "two-screen") {
      TwoScreenOptions two;
      two.camera_width = width;
      two.camera_height = height;
      two.sample_tilt_deg = SampleTiltOf(sample_tilt, two);
      setup = MakeTwoScreenSetup(two);
    } else {
      CameraAboveScreenOptions above = rig == "monitor"
                                           ? DeskMonitorOptions(width, height)
                                           : CameraAboveScreenOptions();
      above.camera_width = width;
      above.camera_height = height;
      above.sample_tilt_deg = SampleTiltOf(sample_tilt, above);
      setup = MakeCameraAboveScreenSetup(above);
    }
    int lights = rig == "monitor" ? 96 : 64;
    if (lights_text != "auto") {
      std::size_t used = 0;
      try {
        lights = std::stoi(lights_text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      Require(used == lights_text.size() && lights > 0, "--lights",
              "'" + lights_text + "' is neither auto nor a light count");
    }
    const ModelType model_type = ParseModelType(type);
    // PHASESHIFT: 3 periods x 4 steps per axis, coarsest over the desktop.
    const Model model = model_type == ModelType::kPhaseShift
                            ? CreatePhaseShiftModel({4096, 256, 32}, 4)
                            : CreateModel(model_type, lights, lights);
    const auto sample_relief = MakeBuiltInSample(sample);
    const fs::path root = out, capture = root / "capture",
                   result = root / "result";
    EnsureDirectory(root);
    std::printf("simulating %s under %d patterns (%s) at %s...\n",
                sample.c_str(), model.num_patterns(), model.name.c_str(),
                size.c_str());
    WriteSimulatedCapture(capture, setup, model, *sample_relief, sim);
    std::printf("recovering...\n");
    RecoverOptions options;
    const Recovery r = RecoverCapture(capture, options);
    WriteRecovery(result, r);
    const NormalMap filtered =
        BilateralFilterNormals(r.normals, options.bilateral);
    WriteNormalsNpy(result / "normals_filtered.npy", filtered);
    WriteNormalsPng(result / "normals_filtered.png", filtered,
                    setup.SampleFromCamera().cast<float>());

    const NormalMap truth = ReadNormalsNpy(capture / "truth" / "normals.npy");
    const Plane<uint8_t> sees = ReadMask(capture / "truth" / "sees_screen.png");
    const Metrics recovered = Evaluate(r.normals, truth, sees);
    const Metrics smoothed = Evaluate(filtered, truth, sees);
    const int w = setup.camera.width, h = setup.camera.height;
    WriteRgb8(result / "error.png", w, h,
              ErrorMapRgb(r.normals, truth, 2.0).data());
    // Height, mesh and relit picture of the filtered normals; truth relit
    // beside them; the one-page figure.
    const Eigen::Matrix3f sample_from_camera =
        setup.SampleFromCamera().cast<float>();
    const SurfaceResult surface = ReconstructSurface(
        filtered, setup, IntegrateOptions(), RelightOptions());
    WriteSurfaceResult(result, surface, true);
    WriteGray8(
        result / "truth_relit.png",
        Relight(NormalsInSample(truth, sample_from_camera), RelightOptions()));
    ScanFigure figure;
    figure.input = ToGray8(ReadIntensity(capture / "white.png"));
    figure.confidence = ReadGray8(result / "confidence.png");
    figure.normals_in_sample = surface.normals_in_sample.Clone();
    figure.height = surface.height.Clone();
    figure.relit = surface.relit.Clone();
    figure.title = "mesoscan demo: " + sample + ", " + model.name;
    WriteScanFigure(result / "figure.png", figure);
    std::string table = "# mesoscan demo: " + sample + ", " + model.name +
                        ", " + std::to_string(model.num_patterns()) +
                        " images, " + size + "\n\n" + MetricsHeader() +
                        MetricsRow("recovered", recovered) +
                        MetricsRow("recovered, bilateral filtered", smoothed);
    if (!model.IsPhaseShift()) {
      const LightGrid grid(setup, lights, lights);
      table +=
          MetricsRow("light-grid floor",
                     Evaluate(LightGridFloor(setup, grid, truth), truth, sees));
    }
    WriteTextFile(root / "metrics.md", table);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    std::printf("\n%s\n", table.c_str());
    const SampleCoverage coverage = CoverageOfSample(r, &truth);
    std::printf("sample coverage: %.1f %% of the sample's %ld pixels\n",
                coverage.percent(), coverage.sample_pixels);
    std::printf(
        "inputs:   %s/ (pattern_*.png, manifest.json, setup.json, model.xml, "
        "truth/)\n",
        capture.c_str());
    std::printf(
        "normals:  %s/normals.png (and .npy, mask.png, normals_filtered.*)\n",
        result.c_str());
    std::printf(
        "pictures: %s/figure.png, error.png (0-2 deg), relit.png, "
        "truth_relit.png\n"
        "surface:  height.npy/.png/.exr, mesh.ply, mesh.obj\n",
        result.c_str());
    std::printf("metrics:  %s/metrics.md   (%.1f s)\n", root.c_str(), seconds);
    return 0;
  });
}

}  // namespace mesoscan
