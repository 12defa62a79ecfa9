#include "mesoscan/decoding/codify.h"

#include <gtest/gtest.h>

#include <random>

#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

// Pattern images of highlights: pixel i lit by light truth[i] at `level`,
// plus `floor` everywhere, plus seeded noise.
std::vector<Plane<uint16_t>> Render(const Model& model,
                                    const std::vector<int>& truth, int w, int h,
                                    double level, double floor, double noise,
                                    unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, noise);
  std::vector<Plane<uint16_t>> out;
  for (int j = 0; j < model.num_patterns(); ++j) {
    Plane<uint16_t> p(w, h);
    for (int i = 0; i < w * h; ++i) {
      double v = floor +
                 (truth[i] >= 0 ? level * model.multiplex(j, truth[i]) : 0) +
                 n(rng);
      p.data()[i] =
          static_cast<uint16_t>(std::lround(std::clamp(v, 0.0, 1.0) * 65535));
    }
    out.push_back(std::move(p));
  }
  return out;
}

class CodifyTest : public ::testing::TestWithParam<ModelType> {};

TEST_P(CodifyTest, DecodesEveryLightOfSeededRandomScenes) {
  const int w = 32, h = 16;
  for (auto [lh, lv] : {std::pair{4, 4}, {16, 8}, {5, 3}}) {
    const Model model = CreateModel(GetParam(), lh, lv);
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> light(-1, model.num_lights() - 1);
    std::vector<int> truth(w * h);
    for (int& t : truth) t = light(rng);
    const auto patterns = Render(model, truth, w, h, 0.6, 0.05, 0.01, 12);
    const Plane<uint16_t> black(w, h, static_cast<uint16_t>(0.05 * 65535));
    CodifyOptions options;
    options.threshold = 0.2;
    const LightMap map =
        Codify(model, ViewsOf(patterns), black.View(), options);
    for (int i = 0; i < w * h; ++i)
      ASSERT_EQ(map.light.data()[i], truth[i]) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(AllCodedTypes, CodifyTest,
                         ::testing::Values(ModelType::kCoded,
                                           ModelType::kCodedComplements,
                                           ModelType::kGray,
                                           ModelType::kGrayComplements));

TEST(CodifyThesisRuleTest, ThresholdAndRangeAsIn59) {
  // 4 lights, eq. 4.27; a pixel lit by light 2 (code 110) sees 0.8, 0.8, 0.
  const Model model = CreateModel(ModelType::kCoded, 2, 2);
  const std::vector<int> truth = {1, 3, -1, 0};
  const auto patterns = Render(model, truth, 4, 1, 0.8, 0.0, 0.0, 1);
  CodifyOptions options;
  options.rule = CodifyOptions::Rule::kThesis;
  options.threshold = 0.1;
  const LightMap map = Codify(model, ViewsOf(patterns), {}, options);
  EXPECT_EQ(map.light(0, 0), 1);
  EXPECT_EQ(map.light(1, 0), 3);
  EXPECT_EQ(map.light(2, 0), -1);
  EXPECT_EQ(map.light(3, 0), 0);
}

TEST(CodifyTest, ContrastCheckRejectsAmbiguousBits) {
  // A highlight split evenly between lights 1 and 2 (a stripe edge): with the
  // contrast check on, the pixel is rejected rather than given a wrong light.
  const Model model = CreateModel(ModelType::kCodedComplements, 4, 1);
  std::vector<Plane<uint16_t>> patterns;
  for (int j = 0; j < model.num_patterns(); ++j) {
    const double v = 0.4 * (model.multiplex(j, 1) + model.multiplex(j, 2));
    patterns.emplace_back(1, 1, static_cast<uint16_t>(std::lround(v * 65535)));
  }
  CodifyOptions options;
  options.min_bit_contrast = 0.2;
  EXPECT_EQ(Codify(model, ViewsOf(patterns), {}, options).light(0, 0), -1);
}

TEST(CodifyTest, RejectsBadOptions) {
  CodifyOptions o;
  o.threshold = 2;
  EXPECT_THROW(o.Check(), InputError);
  const Model model = CreateModel(ModelType::kGrayComplements, 2, 2);
  std::vector<Plane<uint16_t>> patterns;
  for (int j = 0; j < model.num_patterns(); ++j) patterns.emplace_back(1, 1, 0);
  CodifyOptions thesis;
  thesis.rule = CodifyOptions::Rule::kThesis;
  EXPECT_THROW(Codify(model, ViewsOf(patterns), {}, thesis), InputError);
}

}  // namespace
}  // namespace mesoscan
