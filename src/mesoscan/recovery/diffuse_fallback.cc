#include "mesoscan/recovery/diffuse_fallback.h"

#include <Eigen/Cholesky>
#include <atomic>
#include <cmath>

#include "mesoscan/illumination/patterns.h"
#include "mesoscan/illumination/screen_light.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

void DiffuseFallbackOptions::Check() const {
  const std::string w = "diffuse fallback options";
  Require(min_level >= 0 && min_level < 1, w, "min level must be in [0, 1)");
  Require(max_misfit > 0, w, "max misfit must be positive");
  Require(cell_px >= 1 && step >= 1, w, "cell size and step must be >= 1");
  Require(lcd_falloff >= 0, w, "LCD falloff must be >= 0");
}

long DiffuseFallback(const Model& model, const Setup& setup,
                     const std::vector<PlaneView<const uint16_t>>& patterns,
                     PlaneView<const uint16_t> black,
                     const DiffuseFallbackOptions& o, NormalMap* normals,
                     Plane<uint8_t>* diffuse) {
  o.Check();
  const int m = model.num_patterns();
  MESO_CHECK(static_cast<int>(patterns.size()) == m);
  const int w = normals->width(), h = normals->height();
  // What each pattern emits, cell by cell.
  const std::array<float, 256> lut = ShownLight(model);
  std::vector<std::array<int, 5>> extents;
  const Emitters cells = ScreenCells(setup, o.cell_px, &extents);
  // (Its last column, the white frame's, goes unused.)
  const DiffuseBasis basis(setup, cells,
                           PatternCellEmission(model, setup, extents, lut),
                           m + 1, o.step, o.lcd_falloff);
  *diffuse = Plane<uint8_t>(w, h, 0);
  std::atomic<long> filled{0};
  constexpr double kScale = 1.0 / 65535.0;
  ParallelFor(0, h, [&](long y0, long y1) {
    std::vector<double> values(m);
    std::vector<Eigen::Vector3d> d(m);
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      for (int x = 0; x < w; ++x) {
        if (HasNormal((*normals)(x, y))) continue;
        double top = 0;
        for (int j = 0; j < m; ++j) {
          values[j] =
              (patterns[j](x, y) - (black.empty() ? 0 : black(x, y))) * kScale;
          top = std::max(top, values[j]);
        }
        if (top < o.min_level) continue;
        Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
        Eigen::Vector3d atb = Eigen::Vector3d::Zero();
        for (int j = 0; j < m; ++j) {
          d[j] = basis.At(x, y, j).cast<double>();
          ata += d[j] * d[j].transpose();
          atb += values[j] * d[j];
        }
        const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
        if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-6)) continue;
        const Eigen::Vector3d g = ldlt.solve(atb);
        double misfit = 0;
        for (int j = 0; j < m; ++j) {
          const double r = values[j] - g.dot(d[j]);
          misfit += r * r;
        }
        if (!(g.norm() > 0) || std::sqrt(misfit / m) > o.max_misfit * top)
          continue;
        const Eigen::Vector3f n = g.normalized().cast<float>();
        if (n.z() >= 0) continue;  // must face the camera (-z)
        (*normals)(x, y) = n;
        (*diffuse)(x, y) = 255;
        ++filled;
      }
    }
  });
  return filled;
}

}  // namespace mesoscan
