// End to end: `mesoscan recover` on 13 16-bit 4500x3000 PNG files, against
// merely decoding those files with the same threads (the floor).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>

#include "bench/bench_common.h"
#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/recovery/capture_recovery.h"

namespace mesoscan::bench {
namespace {
namespace fs = std::filesystem;

const fs::path& CaptureDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / "mesoscan_bench_recover";
    const Model model = CreateModel(ModelType::kGray, 64, 64);
    CaptureManifest m;
    m.model = d / "model.xml";
    m.setup = d / "setup.json";
    for (int j = 0; j < model.num_patterns(); ++j) {
      char name[32];
      std::snprintf(name, sizeof(name), "pattern_%04d.png", j);
      m.images.push_back(d / name);
    }
    if (fs::exists(d / "manifest.json")) return d;  // made by an earlier run
    fs::create_directories(d);
    WriteSetup(m.setup, ThesisCameraSetup());
    WriteModel(m.model, model);
    const auto images = MakePatternImages(model);
    ParallelFor(0, model.num_patterns(), [&](long b, long e) {
      for (long j = b; j < e; ++j) WriteGray16(m.images[j], images[j]);
    });
    WriteCaptureManifest(d, m);
    return d;
  }();
  return dir;
}

void BM_DecodePngFiles(benchmark::State& state) {
  const CaptureManifest m = ReadCaptureManifest(CaptureDir());
  for (auto _ : state) {
    std::vector<Plane<uint16_t>> images(m.images.size());
    ParallelFor(0, static_cast<long>(m.images.size()), [&](long b, long e) {
      for (long i = b; i < e; ++i) images[i] = ReadIntensity(m.images[i]);
    });
    benchmark::DoNotOptimize(images[0].data());
  }
}

void BM_RecoverCapture(benchmark::State& state) {
  const fs::path dir = CaptureDir();
  for (auto _ : state) {
    Recovery r = RecoverCapture(dir, RecoverOptions());
    benchmark::DoNotOptimize(r.normals.data());
  }
}

BENCHMARK(BM_DecodePngFiles)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);
BENCHMARK(BM_RecoverCapture)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);

}  // namespace
}  // namespace mesoscan::bench

BENCHMARK_MAIN();
