#include "mesoscan/surface/relight.h"

#include <algorithm>
#include <cmath>

#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

void RelightOptions::Check() const {
  const std::string w = "relight options";
  Require(light.allFinite() && light.norm() > 0, w,
          "the light direction must be a non-zero vector");
  Require(ambient >= 0 && diffuse >= 0 && specular >= 0, w,
          "ambient, diffuse and specular must be >= 0");
  Require(shininess >= 1, w, "shininess must be >= 1");
}

Plane<uint8_t> Relight(const NormalMap& normals, const RelightOptions& o) {
  o.Check();
  const Eigen::Vector3f l = o.light.normalized().cast<float>();
  const Eigen::Vector3f h = (l + Eigen::Vector3f::UnitZ()).normalized();
  Plane<uint8_t> out(normals.width(), normals.height(), 0);
  ParallelFor(0, normals.height(), [&](long y0, long y1) {
    for (long y = y0; y < y1; ++y)
      for (int x = 0; x < normals.width(); ++x) {
        const Eigen::Vector3f n = normals(x, static_cast<int>(y));
        if (!HasNormal(n)) continue;
        const double v =
            o.ambient + o.diffuse * std::max(0.f, n.dot(l)) +
            o.specular * std::pow(std::max(0.f, n.dot(h)), o.shininess);
        out(x, static_cast<int>(y)) =
            static_cast<uint8_t>(std::lround(255 * std::clamp(v, 0.0, 1.0)));
      }
  });
  return out;
}

}  // namespace mesoscan
