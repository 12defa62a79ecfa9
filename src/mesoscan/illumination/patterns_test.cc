#include "mesoscan/illumination/patterns.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mesoscan/geometry/default_setups.h"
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
