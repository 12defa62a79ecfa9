#include "mesoscan/evaluation/visualize.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace mesoscan {

std::vector<uint8_t> ErrorMapRgb(const NormalMap& recovered,
                                 const NormalMap& truth, double max_deg) {
  std::vector<uint8_t> rgb(recovered.size() * 3, 0);
  for (std::size_t i = 0; i < recovered.size(); ++i) {
    const Eigen::Vector3f& a = recovered.data()[i];
    const Eigen::Vector3f& b = truth.data()[i];
    if (!HasNormal(a) || !HasNormal(b)) continue;
    const double deg = std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI;
    const double t = deg / max_deg;
    uint8_t* p = &rgb[3 * i];
    if (t > 1) {
      p[0] = p[1] = p[2] = 255;
      continue;
    }
    // blue -> cyan -> yellow -> red
    const double r = std::clamp(2 * t - 0.5, 0.0, 1.0),
                 g = std::clamp(1.5 - std::abs(4 * t - 2) * 0.75, 0.0, 1.0),
                 bl = std::clamp(1.2 - 2 * t, 0.0, 1.0);
    p[0] = static_cast<uint8_t>(255 * r);
    p[1] = static_cast<uint8_t>(255 * g);
    p[2] = static_cast<uint8_t>(255 * bl);
  }
  return rgb;
}

std::vector<uint8_t> ShadeGray(const NormalMap& normals,
                               const Eigen::Vector3f& to_light) {
  const Eigen::Vector3f l = to_light.normalized();
  std::vector<uint8_t> out(normals.size(), 0);
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const Eigen::Vector3f& n = normals.data()[i];
    if (!HasNormal(n)) continue;
    out[i] = static_cast<uint8_t>(std::lround(
        255 * std::clamp(0.15f + 0.85f * std::max(0.f, n.dot(l)), 0.f, 1.f)));
  }
  return out;
}

}  // namespace mesoscan
