#include "mesoscan/geometry/light_grid.h"

#include <gtest/gtest.h>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

TEST(LightGridTest, BlockCentresMapBackToTheirLight) {
  const mesoscan::Setup s = MakeTwoScreenSetup({});
  for (auto [h, v] : {std::pair{2, 2}, {64, 64}, {10, 7}}) {
    const LightGrid grid(s, h, v);
    for (int l = 0; l < grid.num_lights(); ++l) {
      const Eigen::Vector2d c = grid.CentrePx(l);
      EXPECT_EQ(grid.LightAtPixel(grid.ScreenOf(l), static_cast<int>(c.x()),
                                  static_cast<int>(c.y())),
                l);
    }
  }
}

TEST(LightGridTest, ColumnsSplitAcrossScreensInOrder) {
  const mesoscan::Setup s = MakeTwoScreenSetup({});
  const LightGrid grid(s, 4, 2);
  EXPECT_EQ(grid.columns_per_screen(), 2);
  EXPECT_EQ(grid.LightAtPixel(0, 0, 0), 0);
  EXPECT_EQ(grid.LightAtPixel(0, 1919, 0), 1);
  EXPECT_EQ(grid.LightAtPixel(1, 0, 0), 2);
  EXPECT_EQ(grid.LightAtPixel(1, 1919, 1079), 7);
  // 2x2-pixel-exact centre of the first block of the left screen.
  EXPECT_TRUE(grid.CentrePx(0).isApprox(Eigen::Vector2d(480, 270)));
  EXPECT_TRUE(grid.Position(0).isApprox(s.screens[0].PointInCamera(480, 270)));
}

TEST(LightGridTest, RejectsCountsThatDoNotFit) {
  const mesoscan::Setup s = MakeTwoScreenSetup({});
  EXPECT_THROW(LightGrid(s, 3, 4), InputError);  // 3 columns over 2 screens
  EXPECT_THROW(LightGrid(s, 0, 4), InputError);
  EXPECT_THROW(LightGrid(s, 4, 2000), InputError);
}

}  // namespace
}  // namespace mesoscan
