// Synthetic pattern images of the thesis's camera size (4500 x 3000, 13.5 MP)
// for the benchmarks: every pixel lit by a random light of a 64x64 Gray
// model, at a random highlight level over a dim floor.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/util/image.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan::bench {

constexpr int kWidth = 4500, kHeight = 3000;

// The thesis's two-screen setup with its camera's size.
inline Setup ThesisCameraSetup() {
  TwoScreenOptions o;
  o.camera_width = kWidth;
  o.camera_height = kHeight;
  return MakeTwoScreenSetup(o);
}

inline std::vector<Plane<uint16_t>> MakePatternImages(const Model& model,
                                                      int width = kWidth,
                                                      int height = kHeight) {
  std::vector<Plane<uint16_t>> images;
  for (int j = 0; j < model.num_patterns(); ++j)
    images.emplace_back(width, height);
  ParallelFor(0, height, [&](long y0, long y1) {
    std::mt19937 rng(static_cast<unsigned>(y0));
    std::uniform_int_distribution<int> light(0, model.num_lights() - 1),
        level(20000, 60000), floor(0, 3000);
    for (long y = y0; y < y1; ++y)
      for (int x = 0; x < width; ++x) {
        const int l = light(rng), v = level(rng), f = floor(rng);
        for (int j = 0; j < model.num_patterns(); ++j)
          images[j](x, static_cast<int>(y)) =
              static_cast<uint16_t>(f + (model.multiplex(j, l) > 0.5f ? v : 0));
      }
  });
  return images;
}

// The floor: every byte of the images read once, with the same threads.
inline uint64_t PlainRead(const std::vector<PlaneView<const uint16_t>>& views) {
  std::vector<uint64_t> sums(views[0].height, 0);
  ParallelFor(0, views[0].height, [&](long y0, long y1) {
    for (long y = y0; y < y1; ++y) {
      uint64_t s = 0;
      for (const auto& v : views) {
        const uint16_t* row = v.Row(static_cast<int>(y));
        for (int x = 0; x < v.width; ++x) s += row[x];
      }
      sums[y] = s;
    }
  });
  uint64_t total = 0;
  for (uint64_t s : sums) total += s;
  return total;
}

}  // namespace mesoscan::bench
