// Normal integration of a 4500x3000 map (the aim: seconds): the FFT
// (Frankot-Chellappa), the full-grid discrete Poisson by cosine transforms,
// the masked least squares (conjugate gradients from the DCT start) and, as
// the floor, one pass that only reads the gradients.
#include <benchmark/benchmark.h>

#include <cmath>

#include "mesoscan/surface/integrate.h"

namespace mesoscan {
namespace {

constexpr int kWidth = 4500, kHeight = 3000;

// A relief of bumps over a disc-shaped domain with a hole: the masked case.
const Gradients& Field() {
  static const Gradients g = [] {
    Gradients f;
    f.mm_per_pixel = 0.01;
    f.dx = Plane<float>(kWidth, kHeight, NAN);
    f.dy = Plane<float>(kWidth, kHeight, NAN);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const double r = std::hypot(x - kWidth / 2.0, y - kHeight / 2.0);
        if (r > 1450 || std::hypot(x - 3000.0, y - 1000.0) < 100) continue;
        f.dx(x, y) = float(0.002 * std::cos(x / 40.0) * std::cos(y / 55.0));
        f.dy(x, y) =
            float(-0.002 * 40 / 55 * std::sin(x / 40.0) * std::sin(y / 55.0));
      }
    return f;
  }();
  return g;
}

void BM_ReadGradients(benchmark::State& state) {
  const Gradients& g = Field();
  for (auto _ : state) {
    double sum = 0;
    for (std::size_t i = 0; i < g.dx.size(); ++i)
      if (std::isfinite(g.dx.data()[i])) sum += g.dx.data()[i] + g.dy.data()[i];
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_ReadGradients)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Integrate(benchmark::State& state) {
  const Gradients& g = Field();
  IntegrateOptions o;
  o.method = static_cast<IntegrateOptions::Method>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(IntegrateGradients(g, o));
  state.SetLabel(IntegrationMethodName(o.method));
}
BENCHMARK(BM_Integrate)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({3, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
}  // namespace mesoscan

BENCHMARK_MAIN();
