#include "mesoscan/geometry/light_grid.h"

#include <algorithm>

#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

// First pixel of block b of `blocks` over `pixels` (LightAtPixel's inverse).
long BlockStart(long b, long blocks, long pixels) {
  return (b * pixels + blocks - 1) / blocks;
}

}  // namespace

LightGrid::LightGrid(const Setup& setup, int horizontal, int vertical)
    : setup_(&setup), horizontal_(horizontal), vertical_(vertical) {
  const int screens = static_cast<int>(setup.screens.size());
  Require(horizontal > 0 && vertical > 0, "model",
          "horizontal and vertical light counts must be positive");
  Require(screens > 0, "setup", "no screens");
  Require(horizontal % screens == 0, "model",
          "horizontal lights (" + std::to_string(horizontal) +
              ") must be a multiple of the screen count (" +
              std::to_string(screens) + ")");
  columns_per_screen_ = horizontal / screens;
  for (const Screen& s : setup.screens)
    Require(s.width_px >= columns_per_screen_ && s.height_px >= vertical,
            "setup",
            "screen '" + s.name + "' has fewer pixels than light blocks");
  positions_.resize(num_lights());
  for (int l = 0; l < num_lights(); ++l) {
    const Eigen::Vector2d c = CentrePx(l);
    positions_[l] = setup.screens[ScreenOf(l)].PointInCamera(c.x(), c.y());
  }
}

bool LightGrid::PositionAt(double column, double row,
                           Eigen::Vector3d* position) const {
  if (!(column >= 0 && row >= 0 && column <= horizontal_ - 1 &&
        row <= vertical_ - 1))
    return false;
  const int c0 = std::min(static_cast<int>(column), horizontal_ - 1);
  const int r0 = std::min(static_cast<int>(row), vertical_ - 1);
  const int c1 = std::min(c0 + 1, horizontal_ - 1),
            r1 = std::min(r0 + 1, vertical_ - 1);
  const double fc = column - c0, fr = row - r0;
  if (fc > 0 && ScreenOf(c0) != ScreenOf(c1)) return false;
  auto at = [&](int c, int r) { return positions_[r * horizontal_ + c]; };
  *position = (1 - fr) * ((1 - fc) * at(c0, r0) + fc * at(c1, r0)) +
              fr * ((1 - fc) * at(c0, r1) + fc * at(c1, r1));
  return true;
}

Eigen::Vector2d LightGrid::CentrePx(int light) const {
  const int screen = ScreenOf(light);
  const Screen& s = setup_->screens[screen];
  const long bc = light % horizontal_ - screen * columns_per_screen_;
  const long br = light / horizontal_;
  const double x0 = BlockStart(bc, columns_per_screen_, s.width_px);
  const double x1 = BlockStart(bc + 1, columns_per_screen_, s.width_px);
  const double y0 = BlockStart(br, vertical_, s.height_px);
  const double y1 = BlockStart(br + 1, vertical_, s.height_px);
  return {0.5 * (x0 + x1), 0.5 * (y0 + y1)};
}

}  // namespace mesoscan
