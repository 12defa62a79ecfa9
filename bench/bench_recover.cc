// End to end: `mesoscan recover` on 16-bit 4500x3000 PNG files, against
// merely decoding those files with the same threads (the floor): 13 files of
// a Gray model, and 34 of a SOFAST-like phase capture (4 + 4 periods in
// cycles x 4 steps, values 50..255 not pre-compensated, linearised by the
// setup's display response) at random screen positions, the same seen in a
// curved mirror (smooth positions and camera noise, as real photos), and the
// random one of a dielectric (with and without its diffuse removal); and
// the error estimate of a 4500x3000 normal map against one read of it.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <random>

#include "bench/bench_common.h"
#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/illumination/patterns.h"
#include "mesoscan/illumination/phase_shift.h"
#include "mesoscan/illumination/screen_light.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/recovery/error_estimate.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan::bench {
namespace {
namespace fs = std::filesystem;

// The manifest of a capture folder `d` of `model`'s pattern_NNNN.png files.
CaptureManifest PatternManifest(const fs::path& d, const Model& model) {
  CaptureManifest m;
  m.model = d / "model.xml";
  m.setup = d / "setup.json";
  for (int j = 0; j < model.num_patterns(); ++j) {
    char name[32];
    std::snprintf(name, sizeof(name), "pattern_%04d.png", j);
    m.images.push_back(d / name);
  }
  return m;
}

const fs::path& CaptureDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / "mesoscan_bench_recover";
    const Model model = CreateModel(ModelType::kGray, 64, 64);
    CaptureManifest m = PatternManifest(d, model);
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

// Every pixel sees a random screen position through a display of gamma 2.2
// that the setup's response table describes, with a random gain and black
// level. A mirror's pixels show that position's light; a dielectric's
// (`dielectric`) a quarter of it plus three quarters of white in diffuse
// light: the lit screens' reflection by a Lambertian base plane, as the
// diffuse removal predicts it (illumination/screen_light.h), which the
// removal then takes out again. With `smooth`, a curved mirror instead:
// positions and gain vary smoothly over the image, plus camera noise.
fs::path MakePhaseCapture(const std::string& name, bool dielectric,
                          bool smooth = false, bool precompensated = false) {
  const fs::path d = fs::temp_directory_path() / name;
  Setup setup = ThesisCameraSetup();
  for (int v = 0; v <= 255 && !precompensated; v += 15) {
    setup.response.values.push_back(v);
    setup.response.light.push_back(0.002 + std::pow(v / 255.0, 2.2));
  }
  Model model = CreatePhaseShiftModel({4096}, 4, precompensated ? 2.2 : 1.0,
                                      "sofast_like");
  model.phase.periods = {0.9, 3.9, 15.9, 63.9};
  model.phase.cycles = true;
  model.phase.value_min = 50;
  model.Check();
  CaptureManifest m = PatternManifest(d, model);
  m.black = d / "black.png";
  m.white = d / "white.png";
  if (fs::exists(d / "manifest.json")) return d;  // made by an earlier run
  fs::create_directories(d);
  WriteSetup(m.setup, setup);
  WriteModel(m.model, model);
  const PhaseAxisOnDesktop axes[2] = {PhaseAxisOf(model, setup, 0),
                                      PhaseAxisOf(model, setup, 1)};
  const int n = model.num_patterns();
  std::optional<DiffuseBasis> basis;
  if (dielectric) {
    std::vector<std::array<int, 5>> extents;
    const Emitters cells = ScreenCells(setup, 32, &extents);
    std::array<float, 256> emitted = ShownLight(model);
    for (int v = 0; v < 256 && !precompensated; ++v)
      emitted[v] = static_cast<float>(setup.response.ShareOfValue(v));
    basis.emplace(setup, cells,
                  PatternCellEmission(model, setup, extents, emitted), n + 1,
                  kWidth / 64, 0.0);
  }
  const Eigen::Vector3f normal = setup.sample.normal.cast<float>();
  const double specular = dielectric ? 0.25 : 1.0;
  std::vector<Plane<uint16_t>> images;
  for (int j = 0; j < n + 2; ++j) images.emplace_back(kWidth, kHeight);
  ParallelFor(0, kHeight, [&](long y0, long y1) {
    std::mt19937 rng(static_cast<unsigned>(y0));
    std::uniform_real_distribution<double> ux(0, axes[0].extent),
        uy(0, axes[1].extent), gain(20000, 60000), black(500, 3000);
    std::normal_distribution<double> noise(0, 40);
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      for (int x = 0; x < kWidth; ++x) {
        double u[2] = {ux(rng), uy(rng)}, g = gain(rng), b = black(rng);
        if (smooth) {
          const double sx = double(x) / kWidth, sy = double(y) / kHeight;
          u[0] = axes[0].extent * (0.05 + 0.9 * sx + 0.01 * std::sin(9 * sy));
          u[1] = axes[1].extent * (0.05 + 0.9 * sy + 0.01 * std::sin(7 * sx));
          g = 40000 -
              10000 * ((sx - 0.5) * (sx - 0.5) + (sy - 0.5) * (sy - 0.5));
          b = 1500;
        }
        const float white_diffuse =
            basis ? std::max(1e-6f, normal.dot(basis->At(x, y, n))) : 1.f;
        for (int j = 0; j < n; ++j) {
          const int a = PhasePatternOf(model, j).axis;
          const double w = PhaseWeight(axes[a], model, j, u[a]);
          const double v = model.phase.value_min +
                           (model.phase.value_max - model.phase.value_min) * w;
          double light =
              specular * (precompensated ? model.phase.Light(w)
                                         : setup.response.ShareOfValue(v));
          if (basis)
            light += (1 - specular) *
                     std::max(0.f, normal.dot(basis->At(x, y, j))) /
                     white_diffuse;
          images[j](x, y) = static_cast<uint16_t>(
              std::lround(b + g * light + (smooth ? noise(rng) : 0)));
        }
        images[n](x, y) =
            static_cast<uint16_t>(std::lround(b + (smooth ? noise(rng) : 0)));
        images[n + 1](x, y) = static_cast<uint16_t>(
            std::lround(b + g + (smooth ? noise(rng) : 0)));
      }
    }
  });
  ParallelFor(0, n + 2, [&](long b, long e) {
    for (long j = b; j < e; ++j)
      WriteGray16(j < n ? m.images[j] : (j == n ? m.black : m.white),
                  images[j]);
  });
  WriteCaptureManifest(d, m);
  return d;
}

const fs::path& PhaseCaptureDir() {
  static const fs::path dir =
      MakePhaseCapture("mesoscan_bench_recover_phase", false);
  return dir;
}

const fs::path& SmoothPhaseCaptureDir() {
  static const fs::path dir =
      MakePhaseCapture("mesoscan_bench_recover_smooth", false, true);
  return dir;
}
// A dielectric's capture of pre-compensated patterns (gamma 2.2, no
// response to linearise by), with smooth positions: the diffuse removal
// fits each pixel's albedo x normal to its periods.
const fs::path& SmoothDielectricPhaseCaptureDir() {
  static const fs::path dir = MakePhaseCapture(
      "mesoscan_bench_recover_dielectric_smooth", true, true, true);
  return dir;
}
const fs::path& DielectricPhaseCaptureDir() {
  static const fs::path dir =
      MakePhaseCapture("mesoscan_bench_recover_dielectric", true);
  return dir;
}

// Reads and decodes every file the manifest lists, with all threads.
void DecodeFiles(const CaptureManifest& m) {
  std::vector<fs::path> paths = m.images;
  if (!m.black.empty()) paths.push_back(m.black);
  if (!m.white.empty()) paths.push_back(m.white);
  std::vector<Plane<uint16_t>> images(paths.size());
  ParallelFor(0, static_cast<long>(paths.size()), [&](long b, long e) {
    for (long i = b; i < e; ++i) images[i] = ReadIntensity(paths[i]);
  });
  benchmark::DoNotOptimize(images[0].data());
}

void BM_DecodePhasePngFiles(benchmark::State& state) {
  const CaptureManifest m = ReadCaptureManifest(PhaseCaptureDir());
  for (auto _ : state) DecodeFiles(m);
}

void RecoverPhase(benchmark::State& state, const RecoverOptions& options,
                  const fs::path& dir = PhaseCaptureDir()) {
  long with_normal = 0;
  for (auto _ : state) {
    Recovery r = RecoverCapture(dir, options);
    benchmark::DoNotOptimize(r.normals.data());
    with_normal = 0;
    for (std::size_t i = 0; i < r.normals.size(); ++i)
      with_normal += HasNormal(r.normals.data()[i]);
  }
  state.counters["normals_share"] = double(with_normal) / (kWidth * kHeight);
}

// The same recoveries without each normal's error estimate.
void BM_RecoverSmoothPhaseCaptureWithoutErrorEstimate(benchmark::State& state) {
  RecoverOptions options;
  options.estimate_errors = false;
  RecoverPhase(state, options, SmoothPhaseCaptureDir());
}

void BM_RecoverPhaseCapture(benchmark::State& state) {
  RecoverPhase(state, RecoverOptions());
}

// A curved mirror's capture of the same size and model: positions and
// gains vary smoothly over the image as on a real sample, with camera noise.
void BM_DecodeSmoothPhasePngFiles(benchmark::State& state) {
  const CaptureManifest m = ReadCaptureManifest(SmoothPhaseCaptureDir());
  for (auto _ : state) DecodeFiles(m);
}

void BM_RecoverSmoothPhaseCapture(benchmark::State& state) {
  RecoverPhase(state, RecoverOptions(), SmoothPhaseCaptureDir());
}

// The same without the diffuse removal: what its test for a dielectric
// costs on a mirror capture (where it then removes nothing).
void BM_RecoverPhaseCaptureWithoutDiffuseRemoval(benchmark::State& state) {
  RecoverOptions options;
  options.diffuse_removal.enabled = false;
  RecoverPhase(state, options);
}

// A dielectric's capture of the same size: its files, and its recovery with
// and without the removal of its diffuse light.
void BM_DecodeDielectricPngFiles(benchmark::State& state) {
  const CaptureManifest m = ReadCaptureManifest(DielectricPhaseCaptureDir());
  for (auto _ : state) DecodeFiles(m);
}

void BM_RecoverDielectricPhaseCapture(benchmark::State& state) {
  RecoverPhase(state, RecoverOptions(), DielectricPhaseCaptureDir());
}

void BM_RecoverDielectricPhaseCaptureWithoutDiffuseRemoval(
    benchmark::State& state) {
  RecoverOptions options;
  options.diffuse_removal.enabled = false;
  RecoverPhase(state, options, DielectricPhaseCaptureDir());
}

// Both without the error estimate (which has nothing to estimate where the
// removal is off and every pixel is refused): the removal's own cost.
void BM_RecoverDielectricPhaseCaptureWithoutErrorEstimate(
    benchmark::State& state) {
  RecoverOptions options;
  options.estimate_errors = false;
  RecoverPhase(state, options, DielectricPhaseCaptureDir());
}

void BM_RecoverDielectricPhaseCaptureWithoutRemovalOrErrorEstimate(
    benchmark::State& state) {
  RecoverOptions options;
  options.estimate_errors = false;
  options.diffuse_removal.enabled = false;
  RecoverPhase(state, options, DielectricPhaseCaptureDir());
}

void BM_RecoverSmoothDielectricPhaseCapture(benchmark::State& state) {
  RecoverPhase(state, RecoverOptions(), SmoothDielectricPhaseCaptureDir());
}

// The worst case: every pixel fitted (as if none were where the base
// plane's prediction holds).
void BM_RecoverSmoothDielectricPhaseCaptureFittingEveryPixel(
    benchmark::State& state) {
  RecoverOptions options;
  options.diffuse_removal.consistent = -1;
  RecoverPhase(state, options, SmoothDielectricPhaseCaptureDir());
}

// The same with the base plane's prediction instead of each pixel's fit.
void BM_RecoverSmoothDielectricPhaseCaptureWithoutNormalFit(
    benchmark::State& state) {
  RecoverOptions options;
  options.diffuse_removal.fit_normal = false;
  RecoverPhase(state, options, SmoothDielectricPhaseCaptureDir());
}

// Fitted only where the level test fails (not also where the base plane's
// prediction leaves periods that disagree).
void BM_RecoverSmoothDielectricPhaseCaptureWithoutUnwrapTest(
    benchmark::State& state) {
  RecoverOptions options;
  options.diffuse_removal.unwrap_test = false;
  RecoverPhase(state, options, SmoothDielectricPhaseCaptureDir());
}

void BM_RecoverSmoothDielectricPhaseCaptureWithoutDiffuseRemoval(
    benchmark::State& state) {
  RecoverOptions options;
  options.diffuse_removal.enabled = false;
  RecoverPhase(state, options, SmoothDielectricPhaseCaptureDir());
}

// A 4500 x 3000 normal map: a smooth field with 0.3 deg of noise, every
// tenth pixel without a normal (seeded).
const NormalMap& NoisyNormalMap() {
  static const NormalMap map = [] {
    const int w = 4500, h = 3000;
    NormalMap n(w, h);
    std::mt19937 rng(5);
    std::normal_distribution<float> noise(0, 0.3f * float(M_PI) / 180);
    std::uniform_int_distribution<int> hole(0, 9);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float tx = 0.1f * std::sin(x * 0.003f) + noise(rng),
                    ty = 0.1f * std::cos(y * 0.002f) + noise(rng);
        n(x, y) = hole(rng) == 0 ? NoNormal()
                                 : Eigen::Vector3f(tx, ty, -1).normalized();
      }
    return n;
  }();
  return map;
}

// The floor: one read of every normal.
void BM_ReadNormalMap(benchmark::State& state) {
  const NormalMap& n = NoisyNormalMap();
  for (auto _ : state) {
    ParallelFor(0, n.height(), [&](long y0, long y1) {
      float sum = 0;
      for (long y = y0; y < y1; ++y)
        for (const Eigen::Vector3f* p = n.Row(static_cast<int>(y));
             p != n.Row(static_cast<int>(y)) + n.width(); ++p)
          if (HasNormal(*p)) sum += p->z();
      benchmark::DoNotOptimize(sum);
    });
  }
}

void BM_EstimateNormalErrors(benchmark::State& state) {
  const NormalMap& n = NoisyNormalMap();
  for (auto _ : state) {
    const ErrorEstimate e =
        EstimateNormalErrors(n, Plane<float>(), ErrorEstimateOptions());
    benchmark::DoNotOptimize(e.within.data());
  }
}

void BM_DecodePngFiles(benchmark::State& state) {
  const CaptureManifest m = ReadCaptureManifest(CaptureDir());
  for (auto _ : state) DecodeFiles(m);
}

void BM_RecoverCapture(benchmark::State& state) {
  const fs::path dir = CaptureDir();
  for (auto _ : state) {
    Recovery r = RecoverCapture(dir, RecoverOptions());
    benchmark::DoNotOptimize(r.normals.data());
  }
}

void BM_RecoverCaptureWithoutErrorEstimate(benchmark::State& state) {
  const fs::path dir = CaptureDir();
  RecoverOptions options;
  options.estimate_errors = false;
  for (auto _ : state) {
    Recovery r = RecoverCapture(dir, options);
    benchmark::DoNotOptimize(r.normals.data());
  }
}

BENCHMARK(BM_ReadNormalMap)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EstimateNormalErrors)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RecoverCaptureWithoutErrorEstimate)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);
BENCHMARK(BM_RecoverSmoothPhaseCaptureWithoutErrorEstimate)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);
BENCHMARK(BM_DecodePngFiles)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);
BENCHMARK(BM_RecoverCapture)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);
BENCHMARK(BM_DecodePhasePngFiles)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);
BENCHMARK(BM_RecoverPhaseCapture)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);
BENCHMARK(BM_DecodeSmoothPhasePngFiles)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);
BENCHMARK(BM_RecoverSmoothPhaseCapture)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);
BENCHMARK(BM_RecoverPhaseCaptureWithoutDiffuseRemoval)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);
BENCHMARK(BM_DecodeDielectricPngFiles)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);
// One recovery first (fresh pages) that the mean leaves out.
BENCHMARK(BM_RecoverDielectricPhaseCapture)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinWarmUpTime(1)
    ->MinTime(5);
BENCHMARK(BM_RecoverDielectricPhaseCaptureWithoutDiffuseRemoval)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinWarmUpTime(1)
    ->MinTime(5);
BENCHMARK(BM_RecoverDielectricPhaseCaptureWithoutErrorEstimate)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinWarmUpTime(1)
    ->MinTime(5);
BENCHMARK(BM_RecoverDielectricPhaseCaptureWithoutRemovalOrErrorEstimate)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinWarmUpTime(1)
    ->MinTime(5);
BENCHMARK(BM_RecoverSmoothDielectricPhaseCapture)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinWarmUpTime(1)
    ->MinTime(5);
BENCHMARK(BM_RecoverSmoothDielectricPhaseCaptureWithoutUnwrapTest)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinWarmUpTime(1)
    ->MinTime(5);
BENCHMARK(BM_RecoverSmoothDielectricPhaseCaptureFittingEveryPixel)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinWarmUpTime(1)
    ->MinTime(5);
BENCHMARK(BM_RecoverSmoothDielectricPhaseCaptureWithoutNormalFit)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinWarmUpTime(1)
    ->MinTime(5);
BENCHMARK(BM_RecoverSmoothDielectricPhaseCaptureWithoutDiffuseRemoval)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinWarmUpTime(1)
    ->MinTime(5);

}  // namespace
}  // namespace mesoscan::bench

BENCHMARK_MAIN();
