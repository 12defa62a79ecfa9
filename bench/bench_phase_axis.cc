// One axis of phase decoding over a 4500-pixel row of four periods (the
// SOFAST-like capture's 0.9, 3.9, 15.9, 63.9 cycles on 2560 px): the row
// kernel (DecodeAxisRow) against the scalar decoder per pixel (DecodeAxis,
// its inputs converted to double as the decoder does) and against a plain
// read of the same inputs (the floor).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "mesoscan/decoding/phase_axis.h"

namespace mesoscan::bench {
namespace {

constexpr int kPixels = 4500;

struct AxisRow {
  PhaseAxisOnDesktop axis;
  std::vector<std::vector<float>> wrapped, amplitude;
  std::vector<const float*> w, a;
  std::vector<float> to_relative;
  AxisRow() {
    axis.extent = 2560;
    for (double cycles : {0.9, 3.9, 15.9, 63.9})
      axis.periods.push_back(2560 / cycles);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> place(0, axis.extent), sigma(0, 1.5);
    const int nf = static_cast<int>(axis.periods.size());
    wrapped.assign(nf, std::vector<float>(kPixels));
    amplitude.assign(nf, std::vector<float>(kPixels));
    to_relative.assign(kPixels, 2.f);  // level 1
    for (int x = 0; x < kPixels; ++x) {
      const double u = place(rng), s = sigma(rng);
      for (int f = 0; f < nf; ++f) {
        const double p = axis.periods[f];
        wrapped[f][x] = static_cast<float>(std::fmod(u, p));
        amplitude[f][x] = static_cast<float>(
            0.5 * 0.95 * std::exp(-2 * M_PI * M_PI * s * s / (p * p)));
      }
    }
    for (int f = 0; f < nf; ++f) {
      w.push_back(wrapped[f].data());
      a.push_back(amplitude[f].data());
    }
  }
};

const AxisRow& Row() {
  static const AxisRow row;
  return row;
}

void BM_ReadAxisInputs(benchmark::State& state) {
  const AxisRow& row = Row();
  std::vector<float> sum(kPixels);
  for (auto _ : state) {
    std::fill(sum.begin(), sum.end(), 0.f);
    for (std::size_t f = 0; f < row.w.size(); ++f) {
      const float* w = row.w[f];
      const float* a = row.a[f];
      for (int x = 0; x < kPixels; ++x) sum[x] += w[x] + a[x];
    }
    benchmark::DoNotOptimize(sum.data());
  }
  state.SetItemsProcessed(state.iterations() * kPixels);
}

void BM_DecodeAxisScalar(benchmark::State& state) {
  const AxisRow& row = Row();
  const AxisPlan plan(row.axis);
  const PhaseDecodeOptions options;
  PixelLevels levels;
  levels.level = 1;
  const int nf = static_cast<int>(row.w.size());
  std::vector<double> w(nf), r(nf);
  std::vector<std::pair<double, double>> scratch;
  long settled = 0;
  for (auto _ : state) {
    settled = 0;
    for (int x = 0; x < kPixels; ++x) {
      for (int f = 0; f < nf; ++f) {
        w[f] = row.w[f][x];
        r[f] = double(row.a[f][x]) * row.to_relative[x];
      }
      const AxisResult out =
          DecodeAxis(plan, w.data(), r.data(), levels, options, &scratch);
      settled += std::isfinite(out.position);
    }
    benchmark::DoNotOptimize(settled);
  }
  state.counters["settled"] = double(settled) / kPixels;
  state.SetItemsProcessed(state.iterations() * kPixels);
}

void BM_DecodeAxisRow(benchmark::State& state) {
  const AxisRow& row = Row();
  const AxisPlan plan(row.axis);
  const PhaseDecodeOptions options;
  std::vector<float> position(kPixels), modulation(kPixels), blur(kPixels);
  std::vector<uint8_t> ok(kPixels);
  long settled = 0;
  for (auto _ : state) {
    DecodeAxisRow(plan, row.w.data(), row.a.data(), row.to_relative.data(), 0,
                  options, kPixels, position.data(), modulation.data(),
                  blur.data(), ok.data());
    benchmark::DoNotOptimize(position.data());
    settled = 0;
    for (uint8_t o : ok) settled += o;
  }
  state.counters["settled"] = double(settled) / kPixels;
  state.SetItemsProcessed(state.iterations() * kPixels);
}

BENCHMARK(BM_ReadAxisInputs);
BENCHMARK(BM_DecodeAxisScalar);
BENCHMARK(BM_DecodeAxisRow);

}  // namespace
}  // namespace mesoscan::bench

BENCHMARK_MAIN();
