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
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace fs = std::filesystem;

int RunDemo(int argc, char** argv) {
  return Guarded("demo", [&] {
    CLI::App app(
        "Simulate a scan of a built-in sample in the thesis's two-screen "
        "setup, recover "
        "its normal map, and report the accuracy against ground truth. No "
        "hardware.",
        "mesoscan demo");
    std::string out = "mesoscan-demo", sample = "coin", size = "640x480",
                type = "CODEDILLUMINATION_GRAY_COMPLEMENTS";
    int lights = 64;
    std::string rig = "two-screen";
    SimulateOptions sim;
    app.add_option("--out", out, "output folder")->capture_default_str();
    app.add_option("--sample", sample, "wall, bumps, coin or flat")
        ->capture_default_str();
    app.add_option("--size", size, "camera size")->capture_default_str();
    app.add_option("--lights", lights,
                   "lights per side (lights x lights in all)")
        ->capture_default_str();
    app.add_option("--type", type, "model type")->capture_default_str();
    app.add_option(
           "--rig", rig,
           "two-screen (thesis fig. 5.1b-c) or camera-above-screen (5.1a)")
        ->capture_default_str();
    AddRenderOptions(&app, &sim.render);
    if (const int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
    const auto start = std::chrono::steady_clock::now();
    Require(rig == "two-screen" || rig == "camera-above-screen", "--rig",
            "'" + rig + "': use two-screen or camera-above-screen");
    Setup setup;
    if (rig == "two-screen") {
      TwoScreenOptions two;
      ParseSize(size, "--size", &two.camera_width, &two.camera_height);
      setup = MakeTwoScreenSetup(two);
    } else {
      CameraAboveScreenOptions above;
      ParseSize(size, "--size", &above.camera_width, &above.camera_height);
      setup = MakeCameraAboveScreenSetup(above);
    }
    const Model model = CreateModel(ParseModelType(type), lights, lights);
    const auto sample_relief = MakeBuiltInSample(sample);
    const fs::path root = out, capture = root / "capture",
                   result = root / "result";
    EnsureDirectory(root);
    std::printf("simulating %s under %d patterns (%s, %d lights) at %s...\n",
                sample.c_str(), model.num_patterns(),
                ModelTypeName(model.type).c_str(), model.num_lights(),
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
    const LightGrid grid(setup, lights, lights);
    const Metrics recovered = Evaluate(r.normals, truth, sees);
    const Metrics smoothed = Evaluate(filtered, truth, sees);
    const Metrics floor =
        Evaluate(LightGridFloor(setup, grid, truth), truth, sees);
    const int w = setup.camera.width, h = setup.camera.height;
    WriteRgb8(result / "error.png", w, h,
              ErrorMapRgb(r.normals, truth, 2.0).data());
    const Eigen::Vector3f to_light(-0.5f, -0.5f,
                                   -1.f);  // upper left, toward the camera
    auto shade = [&](const fs::path& path, const NormalMap& n) {
      Plane<uint8_t> g(w, h);
      const std::vector<uint8_t> v = ShadeGray(n, to_light);
      std::copy(v.begin(), v.end(), g.data());
      WriteGray8(path, g);
    };
    shade(result / "relit.png", filtered);
    shade(result / "truth_relit.png", truth);
    std::string table =
        "# mesoscan demo: " + sample + ", " + ModelTypeName(model.type) + ", " +
        std::to_string(model.num_lights()) + " lights, " +
        std::to_string(model.num_patterns()) + " images, " + size + "\n\n" +
        MetricsHeader() + MetricsRow("recovered", recovered) +
        MetricsRow("recovered, bilateral filtered", smoothed) +
        MetricsRow("light-grid floor", floor);
    WriteTextFile(root / "metrics.md", table);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    std::printf("\n%s\n", table.c_str());
    std::printf(
        "inputs:   %s/ (pattern_*.png, manifest.json, setup.json, model.xml, "
        "truth/)\n",
        capture.c_str());
    std::printf(
        "normals:  %s/normals.png (and .npy, mask.png, normals_filtered.*)\n",
        result.c_str());
    std::printf(
        "pictures: %s/error.png (0-2 deg), relit.png, truth_relit.png\n",
        result.c_str());
    std::printf("metrics:  %s/metrics.md   (%.1f s)\n", root.c_str(), seconds);
    return 0;
  });
}

}  // namespace mesoscan
