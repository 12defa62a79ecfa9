#include <CLI/CLI.hpp>
#include <cstdio>

#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace fs = std::filesystem;

int RunRecover(int argc, char** argv) {
  CLI::App app(
      "Decode a capture folder into normals.npy (HxWx3 float32, camera "
      "frame, NaN where none), normals.png (16-bit, sample frame, eq. 5.7), "
      "mask.png, confidence.png, slopes.npy (HxWx2: dz/dx, dz/dy in the "
      "sample frame), screen_points.npy (HxWx3: the camera-frame screen "
      "point each pixel sees, mm), screen_index.png (screen + 1; 0: none) "
      "and, for phase shifting, gloss.npy.",
      "mesoscan recover");
  std::string captures, out;
  int threads = 0;
  RecoverOptions options;
  RecoverFlags flags;
  app.add_option("--captures", captures, "capture folder with manifest.json")
      ->required();
  app.add_option("--out", out, "output folder")->required();
  app.add_option("--threads", threads, "worker threads (0 = all cores)")
      ->capture_default_str();
  AddRecoverOptions(&app, &options, &flags);
  return RunParsed("recover", &app, argc, argv, [&] {
    FinishRecoverOptions(flags, &options);
    SetNumThreads(threads);
    const Recovery r = RecoverCapture(captures, options);
    WriteRecovery(out, r);
    if (r.method == RecoveryMethod::kPhase)
      if (const std::string w =
              CoarseContrastWarning(r.positions, options.phase);
          !w.empty())
        std::fprintf(stderr, "recover: warning: %s\n", w.c_str());
    if (r.diffuse_removal.applied)
      std::printf(
          "diffuse removal (a dielectric: median diffuse share of the white "
          "level %.2f): %ld of %ld lit pixels refused (highlight below the "
          "prediction's uncertainty), %ld fitted with their own normal\n",
          r.diffuse_removal.diffuse_share, r.diffuse_removal.refused,
          r.diffuse_removal.lit, r.diffuse_removal.fitted);
    if (const std::string w = DielectricWarning(r); !w.empty())
      std::fprintf(stderr, "recover: warning: %s\n", w.c_str());
    if (r.linearised)
      std::printf("photos linearised with the setup's display response\n");
    if (r.method == RecoveryMethod::kPhase && options.correct_lobes)
      std::printf("lobe fit: display falloff cos^%.2f (%s)\n", r.lcd_falloff,
                  options.lobe.lcd_falloff < 0
                      ? "fitted; --lobe-falloff K to set"
                      : "--lobe-falloff");
    long found = 0, diffuse = 0;
    for (std::size_t i = 0; i < r.normals.size(); ++i) {
      found += HasNormal(r.normals.data()[i]);
      diffuse += !r.diffuse.empty() && r.diffuse.data()[i];
    }
    std::printf(
        "%s: %ld of %zu pixels have a normal (%.1f %%, %ld from the diffuse "
        "fallback); wrote %s/normals.npy, normals.png, mask.png, "
        "confidence.png, slopes.npy, screen_points.npy, screen_index.png%s\n",
        RecoveryMethodName(r.method).c_str(), found, r.normals.size(),
        100.0 * found / r.normals.size(), diffuse, out.c_str(),
        r.gloss.empty() ? "" : ", gloss.npy");
    const CaptureManifest manifest = ReadCaptureManifest(captures);
    NormalMap truth;
    if (!manifest.truth_normals.empty() && fs::exists(manifest.truth_normals))
      truth = ReadNormalsNpy(manifest.truth_normals);
    const bool has_truth = truth.width() == r.normals.width() &&
                           truth.height() == r.normals.height() &&
                           !truth.empty();
    const SampleCoverage c = CoverageOfSample(r, has_truth ? &truth : nullptr);
    std::printf(
        "sample coverage: %.1f %% of the sample's %ld pixels (%s) "
        "have a normal\n",
        c.percent(), c.sample_pixels,
        c.basis == "truth"  ? "from the simulator's truth"
        : c.basis == "mask" ? "those the mask lets get one"
                            : "the whole image");
    return 0;
  });
}

}  // namespace mesoscan
