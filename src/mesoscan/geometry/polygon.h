// Point-in-polygon by the even-odd rule (any winding): the image masks drawn
// by the user and the outlines of measurable tilts.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace mesoscan {

bool InsidePolygon(const std::vector<Eigen::Vector2d>& polygon,
                   const Eigen::Vector2d& p);

}  // namespace mesoscan
