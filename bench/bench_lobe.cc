// The glossy-lobe fit: `recover` of a simulated glossy capture (Phong n = 30,
// 320x240, hierarchical phase shift) with and without it, in one run; the
// fit's cost per pixel it traces.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/simulation/samples.h"
#include "mesoscan/simulation/simulated_capture.h"

namespace mesoscan::bench {
namespace {
namespace fs = std::filesystem;

const fs::path& CaptureDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / "mesoscan_bench_lobe";
    if (fs::exists(d / "manifest.json")) return d;  // made by an earlier run
    TwoScreenOptions o;
    o.camera_width = 320;
    o.camera_height = 240;
    SimulateOptions options;
    options.render.phong_exponent = 30;
    options.render.noise_sigma = 0.002;
    fs::create_directories(d);
    WriteSimulatedCapture(d, MakeTwoScreenSetup(o),
                          CreatePhaseShiftModel({4096, 256, 32}, 4),
                          *MakeBuiltInSample("bumps"), options);
    return d;
  }();
  return dir;
}

// Arg: lobe samples per axis; 0: no lobe fit.
void BM_RecoverGlossy(benchmark::State& state) {
  RecoverOptions options;
  options.correct_lobes = state.range(0) > 0;
  if (options.correct_lobes) options.lobe.lobe_samples = state.range(0);
  const fs::path& dir = CaptureDir();  // made before the clock runs
  long fitted = 0;
  for (auto _ : state) {
    Recovery r = RecoverCapture(dir, options);
    fitted = 0;
    if (options.correct_lobes)
      for (std::size_t i = 0; i < r.gloss.size(); ++i)
        fitted += std::isfinite(r.gloss.data()[i]) &&
                  std::isfinite(r.positions.x.data()[i]) &&
                  r.positions.blur.data()[i] >= options.lobe.min_blur;
    benchmark::DoNotOptimize(r.normals.data());
  }
  state.counters["fitted_px"] = static_cast<double>(fitted);
}

BENCHMARK(BM_RecoverGlossy)
    ->Arg(0)
    ->Arg(8)
    ->Arg(12)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3);

}  // namespace
}  // namespace mesoscan::bench

BENCHMARK_MAIN();
