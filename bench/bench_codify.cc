// One-pass recovery from 13 16-bit 4500x3000 images in memory, against a
// plain read of the same bytes, and OpenCV contrib's Gray-code decoder
// (GrayCodePattern::getProjPixel, one call per pixel) on the same code.
#include <benchmark/benchmark.h>

#include <opencv2/structured_light.hpp>

#include "bench/bench_common.h"
#include "mesoscan/decoding/codify.h"
#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/recovery/normals.h"

namespace mesoscan::bench {
namespace {

const Model& GrayModel() {
  static const Model model = CreateModel(ModelType::kGray, 64, 64);
  return model;
}
const Model& GrayComplementsModel() {
  static const Model model = CreateModel(ModelType::kGrayComplements, 64, 64);
  return model;
}
const std::vector<Plane<uint16_t>>& Images() {
  static const std::vector<Plane<uint16_t>> images =
      MakePatternImages(GrayModel());
  return images;
}
const std::vector<Plane<uint16_t>>& ComplementImages() {
  static const std::vector<Plane<uint16_t>> images =
      MakePatternImages(GrayComplementsModel());
  return images;
}

void SetBytes(benchmark::State& state,
              const std::vector<Plane<uint16_t>>& images) {
  state.SetBytesProcessed(state.iterations() * images.size() *
                          images[0].size() * 2);
  state.counters["ns_per_pixel"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * images[0].size(),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_PlainRead13(benchmark::State& state) {
  const auto views = ViewsOf(Images());
  for (auto _ : state) benchmark::DoNotOptimize(PlainRead(views));
  SetBytes(state, Images());
}

void BM_Codify13(benchmark::State& state) {
  const auto views = ViewsOf(Images());
  LightMap map;
  Codify(GrayModel(), views, {}, CodifyOptions(),
         &map);  // first touch of the output
  for (auto _ : state) {
    Codify(GrayModel(), views, {}, CodifyOptions(), &map);
    benchmark::DoNotOptimize(map.light.data());
  }
  SetBytes(state, Images());
}

// Codification plus the normal of every pixel (the whole one-pass recovery).
void BM_CodifyAndNormals13(benchmark::State& state) {
  const auto views = ViewsOf(Images());
  const Setup setup = ThesisCameraSetup();
  const LightGrid grid(setup, 64, 64);
  const SurfacePoints points(setup);
  LightMap map;
  Codify(GrayModel(), views, {}, CodifyOptions(), &map);
  for (auto _ : state) {
    Codify(GrayModel(), views, {}, CodifyOptions(), &map);
    NormalMap normals = NormalsFromLights(grid, points, map);
    benchmark::DoNotOptimize(normals.data());
  }
  SetBytes(state, Images());
}

void BM_PlainRead26(benchmark::State& state) {
  const auto views = ViewsOf(ComplementImages());
  for (auto _ : state) benchmark::DoNotOptimize(PlainRead(views));
  SetBytes(state, ComplementImages());
}

void BM_Codify26Complements(benchmark::State& state) {
  const auto views = ViewsOf(ComplementImages());
  LightMap map;
  Codify(GrayComplementsModel(), views, {}, CodifyOptions(), &map);
  for (auto _ : state) {
    Codify(GrayComplementsModel(), views, {}, CodifyOptions(), &map);
    benchmark::DoNotOptimize(map.light.data());
  }
  SetBytes(state, ComplementImages());
}

// OpenCV wants 8-bit (pattern, inverse) pairs, column bits then row bits:
// our complement model's pairs without the all-on/all-off pair, scaled to 8
// bits. Decoding all 13.5 MP this way takes minutes, so it times a band of
// rows and reports ns per pixel.
void BM_OpenCVGetProjPixel(benchmark::State& state) {
  const Model& model = GrayComplementsModel();
  const auto& images = ComplementImages();
  const int k = model.num_code_bits(), rows = 20;
  std::vector<cv::Mat> pattern_images;
  for (int j = 1; j < k; ++j)
    for (int which : {j, j + k}) {
      cv::Mat m(kHeight, kWidth, CV_8U);
      for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
          m.at<uint8_t>(y, x) = images[which](x, y) >> 8;
      pattern_images.push_back(m);
    }
  cv::structured_light::GrayCodePattern::Params params;
  params.width = 64;
  params.height = 64;
  auto decoder = cv::structured_light::GrayCodePattern::create(params);
  decoder->setWhiteThreshold(5);
  long decoded = 0;
  for (auto _ : state) {
    for (int y = 0; y < rows; ++y)
      for (int x = 0; x < kWidth; ++x) {
        cv::Point p;
        decoded += !decoder->getProjPixel(pattern_images, x, y, p);
      }
  }
  benchmark::DoNotOptimize(decoded);
  state.counters["ns_per_pixel"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * rows * kWidth,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_PlainRead13)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Codify13)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CodifyAndNormals13)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlainRead26)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Codify26Complements)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OpenCVGetProjPixel)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace mesoscan::bench

BENCHMARK_MAIN();
