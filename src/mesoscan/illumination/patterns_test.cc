#include "mesoscan/illumination/patterns.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/illumination/screen_light.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {

mesoscan::Setup SmallTwoScreens() {
  TwoScreenOptions o;
  o.screen_width_px = 64;
  o.screen_height_px = 36;
  o.pixel_pitch_mm = 8.0;
  return MakeTwoScreenSetup(o);
}

TEST(PatternsTest, PixelsShowTheirLightsWeight) {
  const mesoscan::Setup setup = SmallTwoScreens();
  const Model m = CreateModel(ModelType::kGray, 8, 4);
  const LightGrid grid(setup, 8, 4);
  for (int p = 0; p < m.num_patterns(); ++p)
    for (int s = 0; s < 2; ++s) {
      const Plane<uint8_t> image = RenderPatternImage(m, &grid, setup, p, s);
      ASSERT_EQ(image.width(), 64);
      for (int y = 0; y < 36; y += 5)
        for (int x = 0; x < 64; x += 3)
          EXPECT_EQ(image(x, y),
                    m.multiplex(p, grid.LightAtPixel(s, x, y)) * 255);
    }
}

// The cell means computed from the light grid's runs and the phase lines
// equal those of the rendered images, for cells that cut lights and
// periods anywhere (5 px cells on 8 px lights; fractional periods).
TEST(PatternsTest, CellEmissionWithoutRenderingEqualsTheRenderedImages) {
  const mesoscan::Setup setup = SmallTwoScreens();
  std::array<float, 256> lut;
  for (int v = 0; v < 256; ++v) lut[v] = std::pow(v / 255.f, 2.2f);
  Model phase = CreatePhaseShiftModel({40, 7.3}, 3);
  phase.phase.value_min = 30;
  for (const Model& model :
       {CreateModel(ModelType::kGrayComplements, 16, 4), phase}) {
    std::vector<std::array<int, 5>> extents;
    ScreenCells(setup, 5, &extents);
    std::vector<std::vector<Plane<uint8_t>>> images =
        RenderPatternImages(model, setup);
    images.push_back(UniformScreenImages(setup, 255));
    const std::vector<float> expected = CellEmission(extents, images, lut);
    const std::vector<float> got =
        PatternCellEmission(model, setup, extents, lut);
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i)
      ASSERT_NEAR(got[i], expected[i], 1e-5) << model.name << " at " << i;
  }
}

TEST(PatternsTest, WritesEveryPatternAndAManifest) {
  const auto dir = FreshTempDir("patterns");
  const mesoscan::Setup setup = SmallTwoScreens();
  const Model m = CreateModel(ModelType::kCodedComplements, 4, 4);
  WritePatterns(dir, m, setup);
  const auto j = nlohmann::json::parse(ReadTextFile(dir / "manifest.json"));
  ASSERT_EQ(j["patterns"].size(), 10u);
  const std::string first = j["patterns"][0]["files"]["left"];
  EXPECT_EQ(ReadIntensity(dir / first)(10, 10), 65535);  // MSB: all on
  const std::string off = j["patterns"][5]["files"]["right"];
  EXPECT_EQ(ReadIntensity(dir / off)(10, 10), 0);  // its complement: all off
}

}  // namespace
}  // namespace mesoscan
