// The capture sequence's own cost at the thesis's camera size (4500 x 3000
// 16-bit): `mesoscan capture` with a camera that returns a prepared photo
// at once and a display that shows nothing, against only writing the same
// photos as PNG (the floor: a capture must write them), and the peak memory
// (max RSS), which must not grow with the number of frames.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <filesystem>

#include "bench/bench_common.h"
#include "mesoscan/acquisition/capture.h"
#include "mesoscan/acquisition/devices.h"
#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/simulation/samples.h"
#include "mesoscan/simulation/simulated_capture.h"

namespace mesoscan::bench {
namespace {
namespace fs = std::filesystem;

class InstantCamera : public Camera16 {
 public:
  explicit InstantCamera(const Plane<uint16_t>* photo) : photo_(photo) {}
  Plane<uint16_t> Grab() override { return photo_->Clone(); }
  std::string Describe() const override { return "instant"; }

 private:
  const Plane<uint16_t>* photo_;
};

class BlankDisplay : public Display {
 public:
  void Show(const std::vector<Plane<uint8_t>>&) override {}
};

const Plane<uint16_t>& Photo() {
  static const Plane<uint16_t> photo =
      std::move(MakePatternImages(CreateModel(ModelType::kGray, 64, 64))[0]);
  return photo;
}

double MaxRssMb() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// Frames per scan: 2 + the patterns of a Gray + complements model.
void BM_WritePngOnly(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / "mesoscan_bench_write";
  fs::create_directories(dir);
  const Plane<uint16_t>& photo = Photo();
  const int frames = static_cast<int>(state.range(0));
  for (auto _ : state)
    for (int f = 0; f < frames; ++f)
      WriteGray16(dir / ("frame_" + std::to_string(f) + ".png"), photo);
  state.counters["frames"] = frames;
  state.counters["max_rss_MB"] = MaxRssMb();
  fs::remove_all(dir);
}

void BM_CaptureScan(benchmark::State& state) {
  const Setup setup = ThesisCameraSetup();
  const int lights = static_cast<int>(state.range(1));
  const Model model = CreateModel(ModelType::kGrayComplements, lights, lights);
  InstantCamera camera(&Photo());
  BlankDisplay display;
  CaptureOptions o;
  o.settle = std::chrono::milliseconds(0);
  for (auto _ : state) {
    state.PauseTiming();
    const fs::path dir = fs::temp_directory_path() / "mesoscan_bench_capture";
    fs::remove_all(dir);
    state.ResumeTiming();
    CaptureScan(dir, model, setup, &display, &camera, o);
  }
  state.counters["frames"] = model.num_patterns() + 2;
  state.counters["max_rss_MB"] = MaxRssMb();
  fs::remove_all(fs::temp_directory_path() / "mesoscan_bench_capture");
}

// The dry run: `capture --camera sim` against `simulate` of the same 26
// frames (PHASESHIFT 4096, 256, 32 px x 4 steps, plus black and white) of
// the built-in coin in the two-screen setup at range(0) x 3/4 range(0) pixels,
// the renderer's default footprint and lobe. Both write the PNGs; the sim
// camera traces each pixel's screen samples once and renders every photo
// from them (samples_MB: what it keeps).
Setup DryRunSetup(int width) {
  TwoScreenOptions o;
  o.camera_width = width;
  o.camera_height = width * 3 / 4;
  return MakeTwoScreenSetup(o);
}

const Model& DryRunModel() {
  static const Model model = CreatePhaseShiftModel({4096, 256, 32}, 4);
  return model;
}

void BM_SimulateDryRun(benchmark::State& state) {
  const Setup setup = DryRunSetup(static_cast<int>(state.range(0)));
  const fs::path dir = fs::temp_directory_path() / "mesoscan_bench_simulate";
  const std::unique_ptr<Sample> coin = MakeBuiltInSample("coin");
  for (auto _ : state) {
    fs::remove_all(dir);
    WriteSimulatedCapture(dir, setup, DryRunModel(), *coin, SimulateOptions());
  }
  state.counters["max_rss_MB"] = MaxRssMb();
  fs::remove_all(dir);
}

void BM_SimCameraDryRun(benchmark::State& state) {
  const Setup setup = DryRunSetup(static_cast<int>(state.range(0)));
  const fs::path dir = fs::temp_directory_path() / "mesoscan_bench_simcamera";
  CaptureOptions o;
  o.settle = std::chrono::milliseconds(0);
  double samples_mb = 0;
  for (auto _ : state) {
    fs::remove_all(dir);
    RecordingDisplay display;
    SimulatedCamera camera(setup, MakeBuiltInSample("coin"), RenderOptions(),
                           display);
    samples_mb = camera.cache_bytes() / double(1 << 20);
    CaptureScan(dir, DryRunModel(), setup, &display, &camera, o);
  }
  state.counters["samples_MB"] = samples_mb;
  state.counters["max_rss_MB"] = MaxRssMb();
  fs::remove_all(dir);
}

BENCHMARK(BM_SimulateDryRun)
    ->Arg(160)
    ->Arg(320)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK(BM_SimCameraDryRun)
    ->Arg(160)
    ->Arg(320)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

// 28 frames (64x64 lights) and 36 (256x256): the writing floor for each
// count, then the capture. Run each filter in its own process for max RSS.
BENCHMARK(BM_WritePngOnly)->Arg(28)->Arg(36)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CaptureScan)
    ->Args({0, 64})
    ->Args({0, 256})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mesoscan::bench

BENCHMARK_MAIN();
