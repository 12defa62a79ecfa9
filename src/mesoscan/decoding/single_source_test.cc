#include "mesoscan/decoding/single_source.h"

#include <gtest/gtest.h>

#include <random>

#include "mesoscan/illumination/model.h"

namespace mesoscan {
namespace {

// Synthetic highlights: pixel i is lit by light truth[i] with intensity
// 0.5..1, plus a weak diffuse floor from every light.
struct Scene {
  int w = 16, h = 8, n = 16;
  std::vector<int> truth;
  std::vector<Plane<float>> singles;
  explicit Scene(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> light(0, n - 1);
    std::uniform_real_distribution<float> level(0.5f, 1.f);
    truth.resize(w * h);
    for (int& t : truth) t = light(rng);
    for (int l = 0; l < n; ++l) singles.emplace_back(w, h, 0.01f);
    for (int i = 0; i < w * h; ++i) singles[truth[i]].data()[i] = level(rng);
  }
};

TEST(SingleSourceTest, PicksTheBrightestLightStreaming) {
  const Scene scene(3);
  ThresholdOptions options;
  options.threshold = 0.2;
  SingleSourceAccumulator acc(scene.w, scene.h, options);
  for (int l = 0; l < scene.n; ++l) acc.Add(l, scene.singles[l].View());
  for (int i = 0; i < scene.w * scene.h; ++i)
    EXPECT_EQ(acc.result().light.data()[i], scene.truth[i]);
}

TEST(SingleSourceTest, BelowThresholdGivesNoLight) {
  const Scene scene(4);
  ThresholdOptions options;
  options.threshold = 0.99;  // no highlight reaches it... but one might
  SingleSourceAccumulator acc(scene.w, scene.h, options);
  for (int l = 0; l < scene.n; ++l) acc.Add(l, scene.singles[l].View());
  for (int i = 0; i < scene.w * scene.h; ++i) {
    const bool bright = scene.singles[scene.truth[i]].data()[i] >= 0.99f;
    EXPECT_EQ(acc.result().light.data()[i], bright ? scene.truth[i] : -1);
  }
}

TEST(SingleSourceTest, DecodedEstimatesRecoverTheLights) {
  // Patterns a = S i from the single-source images, then i = T a.
  const Scene scene(5);
  const Model model = CreateModel(ModelType::kCoded, 4, 4);
  std::vector<Plane<uint16_t>> patterns;
  for (int j = 0; j < model.num_patterns(); ++j) {
    Plane<uint16_t> p(scene.w, scene.h);
    for (int i = 0; i < scene.w * scene.h; ++i) {
      double sum = 0;
      for (int l = 0; l < scene.n; ++l)
        sum += model.multiplex(j, l) * scene.singles[l].data()[i];
      p.data()[i] =
          static_cast<uint16_t>(std::lround(std::min(1.0, sum / 2) * 65535));
    }
    patterns.push_back(std::move(p));
  }
  const std::vector<PlaneView<const uint16_t>> views = ViewsOf(patterns);
  ThresholdOptions options;
  options.threshold = 0.1;
  const LightMap map = RecoverDecoded(model.demultiplex, views, options);
  int right = 0;
  for (int i = 0; i < scene.w * scene.h; ++i)
    right += map.light.data()[i] == scene.truth[i];
  // The diffuse floor, summed 16 times, is what the thesis calls loss of
  // information (table 6.2); at 0.01 per light it costs nothing here.
  EXPECT_EQ(right, scene.w * scene.h);
}

}  // namespace
}  // namespace mesoscan
