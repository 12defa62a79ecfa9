#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>

#include "mesoscan/acquisition/capture.h"
#include "mesoscan/acquisition/display_check.h"
#include "mesoscan/acquisition/rig.h"
#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

std::atomic<bool> g_stop{false};

// First Ctrl-C: stop before the next photo, keeping what was taken; a
// second one kills the program as usual.
void OnInterrupt(int) {
  g_stop = true;
  std::signal(SIGINT, SIG_DFL);
}

// Ctrl-C handling for one capture, and back to the default after it.
struct InterruptGuard {
  InterruptGuard() {
    g_stop = false;
    std::signal(SIGINT, OnInterrupt);
  }
  ~InterruptGuard() { std::signal(SIGINT, SIG_DFL); }
};

}  // namespace

int RunCapture(int argc, char** argv) {
  CLI::App app(
      "Show every pattern full screen and photograph it into a capture "
      "folder that `mesoscan recover` reads (black, white, patterns). "
      "Ctrl-C or Escape stops; the same command resumes.",
      "mesoscan capture");
  std::string model_path, setup_path, out, settle = "200", profile_path;
  CaptureOptions options;
  RigOptions rig_options;
  long retry_wait_ms = 1000;
  RigFlags rig_flags;
  app.add_option("--model", model_path, "model XML")->required();
  app.add_option("--setup", setup_path, "setup.json")->required();
  app.add_option("--out", out, "capture folder (an unfinished one resumes)")
      ->required();
  AddRigOptions(&app, &rig_options, &rig_flags, true);
  app.add_option("--average", options.average, "photos averaged per pattern")
      ->capture_default_str();
  app.add_option("--settle-ms", settle,
                 "wait after showing a pattern before the photo, in ms, or "
                 "'auto' to measure it first (needs a mirror-like sample)")
      ->capture_default_str();
  app.add_option("--display-profile", profile_path,
                 "display.json from `mesoscan measure-display`: its settle "
                 "time unless --settle-ms is given");
  app.add_flag("--auto-exposure", options.auto_exposure,
               "step the camera's exposure until the white frame's "
               "highlights sit at 60-90 % (webcam, gphoto2, sim)");
  app.add_option("--retries", options.retries,
                 "retakes of a photo that failed (timeout, disconnect, wrong "
                 "size, black, all saturated) before the capture stops")
      ->capture_default_str();
  app.add_option("--retry-wait-ms", retry_wait_ms,
                 "wait before a retake (a camera reconnecting)")
      ->capture_default_str();
  app.add_option("--sim-faults", rig_options.sim_faults,
                 "sim: inject faults, e.g. timeout@3,disconnect@5x2,black@9,"
                 "saturated@11,wrong-size@12,display-lost@14 (N: the N-th "
                 "photo or shown image, xK: K in a row)");
  app.add_option("--bracket", options.bracket,
                 "exposures per frame, merged linearly (linear cameras)")
      ->capture_default_str();
  app.add_option("--bracket-stops", options.bracket_stops,
                 "stops between bracketed exposures")
      ->capture_default_str();
  return RunParsed("capture", &app, argc, argv, [&] {
    const bool settle_given = app.count("--settle-ms") > 0;
    options.retry_wait = std::chrono::milliseconds(retry_wait_ms);
    FinishRigOptions(rig_flags, &rig_options);
    rig_options.stop = &g_stop;
    options.stop = &g_stop;
    const Setup setup = ReadSetup(setup_path);
    const Model model = ReadModel(model_path);
    Rig rig(setup, rig_options);
    for (const std::string& w : rig.warnings())
      std::fprintf(stderr, "mesoscan capture: warning: %s\n", w.c_str());
    if (settle == "auto") {
      options.settle = MeasureSettle(rig.display(), rig.camera(), setup,
                                     DisplayCheckOptions{});
      std::printf("settle time measured: %ld ms\n",
                  static_cast<long>(options.settle.count()));
    } else {
      try {
        std::size_t used = 0;
        options.settle = std::chrono::milliseconds(std::stol(settle, &used));
        Require(used == settle.size(), "--settle-ms", "");
      } catch (const std::exception&) {
        throw InputError("--settle-ms: '" + settle +
                         "' is neither a number of ms nor 'auto'");
      }
      if (!profile_path.empty() && !settle_given) {
        const DisplayProfile profile = ReadDisplayProfile(profile_path);
        Require(profile.settle_ms >= 0, profile_path,
                "has no settle time; run mesoscan measure-display again");
        options.settle = std::chrono::milliseconds(profile.settle_ms);
      }
    }
    const InterruptGuard guard;
    const CaptureReport report = CaptureScan(out, model, setup, rig.display(),
                                             rig.camera(), options, stdout);
    std::printf("captured %d frames (%d kept from an earlier run) into %s\n",
                report.taken, report.resumed, out.c_str());
    return 0;
  });
}

}  // namespace mesoscan
