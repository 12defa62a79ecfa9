#include <CLI/CLI.hpp>
#include <cstdio>
#include <sstream>

#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/evaluation/calibration_experiments.h"
#include "mesoscan/evaluation/experiments.h"
#include "mesoscan/evaluation/model_comparison.h"
#include "mesoscan/util/file.h"

namespace mesoscan {

int RunExperiments(int argc, char** argv) {
  CLI::App app(
      "Reproduce the thesis's chapter-6 tables (6.2, 6.3, 6.4/6.5) on the "
      "simulator "
      "and print them as Markdown.",
      "mesoscan experiments");
  std::string size = "640x480", samples = "wall,bumps", out;
  ExperimentOptions o;
  bool quick = false;
  bool pose = false, calibration = false, models = false;
  app.add_option("--size", size, "camera size")->capture_default_str();
  app.add_option("--samples", samples, "comma-separated built-in samples")
      ->capture_default_str();
  app.add_option("--out", out, "also write the tables to this Markdown file");
  app.add_flag(
      "--screen-pose-sensitivity", pose,
      "instead: the normal error a screen-pose error causes (first sample)");
  app.add_flag("--calibration-noise", calibration,
               "instead: screen-pose error of the mirror and ball "
               "calibrations against noise");
  app.add_flag("--models", models,
               "instead: binary, Gray, Gray + complements and phase-shift "
               "models at equal image counts on mirror, glossy and plastic "
               "samples (screen-image renderer; --size defaults to 320x240)");
  app.add_flag("--quick", quick,
               "skip the decoded table and the 4096 single-source images");
  AddRenderOptions(&app, &o.render);
  return RunParsed("experiments", &app, argc, argv, [&] {
    ParseSize(size, "--size", &o.setup.camera_width, &o.setup.camera_height);
    o.samples.clear();
    std::stringstream ss(samples);
    for (std::string s; std::getline(ss, s, ',');) o.samples.push_back(s);
    if (quick) {
      o.run_decoded = false;
      o.run_single_large = false;
    }
    if (models) {
      ModelComparisonOptions mo;
      if (app.count("--size"))
        ParseSize(size, "--size", &mo.setup.camera_width,
                  &mo.setup.camera_height);
      if (quick) {
        mo.mirror_samples = {"bumps"};
        mo.plastic_samples.clear();
      }
      const std::string report = RunModelComparison(mo, stderr);
      std::printf("%s", report.c_str());
      if (!out.empty()) WriteTextFile(out, report);
      return 0;
    }
    if (calibration) {
      CalibrationNoiseOptions co;
      if (quick) {
        co.trials = 3;
        co.ball_trials = 1;
      }
      const std::string report = RunCalibrationNoiseExperiments(co);
      std::printf("%s", report.c_str());
      if (!out.empty()) WriteTextFile(out, report);
      return 0;
    }
    const std::string report = pose
                                   ? ScreenPoseSensitivity(o.samples.front(), o)
                                   : RunThesisExperiments(o, stderr);
    std::printf("%s", report.c_str());
    if (!out.empty()) WriteTextFile(out, report);
    return 0;
  });
}

}  // namespace mesoscan
