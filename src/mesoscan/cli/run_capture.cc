#include <CLI/CLI.hpp>
#include <cstdio>

#include "mesoscan/acquisition/capture.h"
#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

int RunCapture(int argc, char** argv) {
  return Guarded("capture", [&] {
    CLI::App app(
        "Show every pattern and photograph it into a capture folder that "
        "`mesoscan recover` reads (black, white, patterns; resumable). "
        "Cameras: sim (the simulator photographs a built-in sample).",
        "mesoscan capture");
    std::string model_path, setup_path, out, camera = "sim", sample = "coin";
    int settle_ms = 200;
    CaptureOptions options;
    RenderOptions render;
    app.add_option("--model", model_path, "model XML")->required();
    app.add_option("--setup", setup_path, "setup.json")->required();
    app.add_option("--out", out, "capture folder (an unfinished one resumes)")
        ->required();
    app.add_option("--camera", camera, "sim")->capture_default_str();
    app.add_option("--sample", sample, "sim: built-in sample")
        ->capture_default_str();
    app.add_option("--average", options.average, "photos averaged per pattern")
        ->capture_default_str();
    app.add_option("--settle-ms", settle_ms,
                   "wait after showing a pattern, before the photo")
        ->capture_default_str();
    AddRenderOptions(&app, &render);
    if (const int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
    options.settle = std::chrono::milliseconds(settle_ms);
    Require(camera == "sim", "--camera",
            "'" + camera +
                "': only 'sim' so far (webcams, gphoto2 and full-screen "
                "display are issue 4's next steps)");
    const Setup setup = ReadSetup(setup_path);
    const Model model = ReadModel(model_path);
    RecordingDisplay display;
    SimulatedCamera cam(setup, MakeBuiltInSample(sample), render, display);
    const CaptureReport report =
        CaptureScan(out, model, setup, &display, &cam, options, stdout);
    std::printf("captured %d photos (%d kept from an earlier run) into %s\n",
                report.taken, report.resumed, out.c_str());
    return 0;
  });
}

}  // namespace mesoscan
