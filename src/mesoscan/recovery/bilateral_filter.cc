#include "mesoscan/recovery/bilateral_filter.h"

#include <cmath>
#include <vector>

#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

void BilateralOptions::Check() const {
  Require(sigma_spatial > 0 && sigma_range > 0, "bilateral filter",
          "sigmas must be positive");
  Require(radius >= 0 && radius <= 50, "bilateral filter",
          "radius must be in [0, 50]");
  Require(min_neighbours >= 1, "bilateral filter",
          "min_neighbours must be >= 1");
}

NormalMap BilateralFilterNormals(const NormalMap& in,
                                 const BilateralOptions& o) {
  o.Check();
  const int radius = o.radius > 0
                         ? o.radius
                         : static_cast<int>(std::ceil(2 * o.sigma_spatial));
  const int side = 2 * radius + 1;
  std::vector<float> spatial(side * side);
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx)
      spatial[(dy + radius) * side + dx + radius] = static_cast<float>(std::exp(
          -(dx * dx + dy * dy) / (2 * o.sigma_spatial * o.sigma_spatial)));
  const float inv_range =
      static_cast<float>(1.0 / (2 * o.sigma_range * o.sigma_range));
  const int w = in.width(), h = in.height();
  NormalMap out(w, h);
  ParallelFor(0, h, [&](long y0, long y1) {
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      for (int x = 0; x < w; ++x) {
        const Eigen::Vector3f& c = in(x, y);
        const bool has = HasNormal(c);
        if (!has && !o.fill_holes) {
          out(x, y) = NoNormal();
          continue;
        }
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        int count = 0;
        for (int dy = -radius; dy <= radius; ++dy) {
          const int yy = y + dy;
          if (yy < 0 || yy >= h) continue;
          for (int dx = -radius; dx <= radius; ++dx) {
            const int xx = x + dx;
            if (xx < 0 || xx >= w) continue;
            const Eigen::Vector3f& q = in(xx, yy);
            if (!HasNormal(q)) continue;
            float weight = spatial[(dy + radius) * side + dx + radius];
            if (has) weight *= std::exp(-(q - c).squaredNorm() * inv_range);
            sum += weight * q;
            ++count;
          }
        }
        const bool enough = has || count >= o.min_neighbours;
        out(x, y) = enough && sum.norm() > 1e-12f
                        ? Eigen::Vector3f(sum.normalized())
                        : NoNormal();
      }
    }
  });
  return out;
}

}  // namespace mesoscan
