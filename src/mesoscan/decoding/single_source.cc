#include "mesoscan/decoding/single_source.h"

#include "mesoscan/util/check.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

SingleSourceAccumulator::SingleSourceAccumulator(
    int width, int height, const ThresholdOptions& options)
    : options_(options), map_(width, height), scratch_(width, height) {
  options_.Check();
}

void SingleSourceAccumulator::Add(int light, PlaneView<const float> intensity) {
  MESO_CHECK(intensity.width == map_.light.width() &&
             intensity.height == map_.light.height());
  const float low =
      std::max(static_cast<float>(options_.threshold),
               ImageMax(intensity) - static_cast<float>(options_.range));
  ParallelFor(0, intensity.height, [&](long y0, long y1) {
    for (long y = y0; y < y1; ++y) {
      const float* in = intensity.Row(static_cast<int>(y));
      int32_t* best_light = map_.light.Row(static_cast<int>(y));
      float* best = map_.strength.Row(static_cast<int>(y));
      for (int x = 0; x < intensity.width; ++x)
        if (in[x] >= low && in[x] > best[x]) {
          best[x] = in[x];
          best_light[x] = light;
        }
    }
  });
}

void SingleSourceAccumulator::Add(int light,
                                  PlaneView<const uint16_t> intensity) {
  MESO_CHECK(intensity.width == scratch_.width() &&
             intensity.height == scratch_.height());
  for (int y = 0; y < intensity.height; ++y) {
    const uint16_t* in = intensity.Row(y);
    float* out = scratch_.Row(y);
    for (int x = 0; x < intensity.width; ++x) out[x] = in[x] * (1.f / 65535.f);
  }
  Add(light, scratch_.View());
}

LightMap RecoverDecoded(const Eigen::MatrixXf& t,
                        const std::vector<PlaneView<const uint16_t>>& patterns,
                        const ThresholdOptions& options) {
  MESO_CHECK(!patterns.empty() &&
             t.cols() == static_cast<long>(patterns.size()));
  const int w = patterns[0].width, h = patterns[0].height;
  const int m = static_cast<int>(patterns.size());
  SingleSourceAccumulator accumulator(w, h, options);
  Plane<float> decoded(w, h);
  for (int l = 0; l < t.rows(); ++l) {
    ParallelFor(0, h, [&](long y0, long y1) {
      for (long y = y0; y < y1; ++y) {
        float* out = decoded.Row(static_cast<int>(y));
        std::fill(out, out + w, 0.f);
        for (int j = 0; j < m; ++j) {
          const float c = t(l, j) * (1.f / 65535.f);
          if (c == 0) continue;
          const uint16_t* in = patterns[j].Row(static_cast<int>(y));
          for (int x = 0; x < w; ++x) out[x] += c * in[x];
        }
      }
    });
    accumulator.Add(l, decoded.View());
  }
  return accumulator.TakeResult();
}

}  // namespace mesoscan
