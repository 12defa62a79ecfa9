// Simulating the 13 pattern images of 4096 lights at 800x600 with n = 200:
// with the cutoff (lights whose (V.R)^n is below 1e-7 are skipped) against
// summing every light in front of the surface.
#include <benchmark/benchmark.h>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/simulation/renderer.h"

namespace mesoscan {
namespace {

void Render(benchmark::State& state, double cutoff) {
  TwoScreenOptions o;
  o.camera_width = 800;
  o.camera_height = 600;
  const Setup setup = MakeTwoScreenSetup(o);
  const LightGrid grid(setup, 64, 64);
  const auto sample = MakeBuiltInSample("bumps");
  const Model model = CreateModel(ModelType::kGray, 64, 64);
  RenderOptions options;
  options.cutoff = cutoff;
  const Renderer renderer(setup, grid, *sample, options);
  for (auto _ : state) {
    auto images = renderer.RenderPatterns(model.multiplex);
    benchmark::DoNotOptimize(images[0].data());
  }
}

void BM_Simulate13Patterns4096Lights(benchmark::State& state) {
  Render(state, 1e-7);
}
void BM_Simulate13Patterns4096LightsNoCutoff(benchmark::State& state) {
  Render(state, 1e-300);
}

BENCHMARK(BM_Simulate13Patterns4096Lights)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(2);
BENCHMARK(BM_Simulate13Patterns4096LightsNoCutoff)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
}  // namespace mesoscan

BENCHMARK_MAIN();
