// Light sources: the model's horizontal x vertical lights are blocks of
// screen pixels; a light's position is its block centre.
//
// Several screens: the screens form one row, in setup.json order, like an
// extended desktop. Light columns are split evenly between them (horizontal
// must be a multiple of the screen count); every screen has all `vertical`
// rows. Light index = row * horizontal + column, column counted across screens.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "mesoscan/geometry/setup.h"

namespace mesoscan {

class LightGrid {
 public:
  // Throws InputError when the counts are not positive, horizontal is not a
  // multiple of the screen count, or a screen has fewer pixels than blocks.
  LightGrid(const Setup& setup, int horizontal, int vertical);

  int horizontal() const { return horizontal_; }
  int vertical() const { return vertical_; }
  int num_lights() const { return horizontal_ * vertical_; }
  int columns_per_screen() const { return columns_per_screen_; }

  // Light lit by screen pixel (col, row) of screen `screen`.
  int LightAtPixel(int screen, int col, int row) const {
    const Screen& s = setup_->screens[screen];
    const int bc = static_cast<int>(static_cast<long>(col) *
                                    columns_per_screen_ / s.width_px);
    const int br =
        static_cast<int>(static_cast<long>(row) * vertical_ / s.height_px);
    return br * horizontal_ + screen * columns_per_screen_ + bc;
  }
  int ScreenOf(int light) const {
    return (light % horizontal_) / columns_per_screen_;
  }
  // Block centre of a light, in the camera frame (mm).
  const Eigen::Vector3d& Position(int light) const { return positions_[light]; }
  // Block centre in its screen's continuous pixel coordinates.
  Eigen::Vector2d CentrePx(int light) const;
  // Point at continuous light-grid coordinates (column across screens, row),
  // interpolated between block centres of one screen; false when the point
  // lies between two screens or off the grid.
  bool PositionAt(double column, double row, Eigen::Vector3d* position) const;

 private:
  const Setup* setup_;
  int horizontal_, vertical_, columns_per_screen_;
  std::vector<Eigen::Vector3d> positions_;
};

}  // namespace mesoscan
