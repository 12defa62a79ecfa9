#include "mesoscan/illumination/screen_light.h"

#include <algorithm>
#include <cmath>

#include "mesoscan/util/check.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

void Emitters::Add(const Eigen::Vector3d& p, const Eigen::Vector3d& e,
                   double a) {
  x.push_back(p.x());
  y.push_back(p.y());
  z.push_back(p.z());
  ex.push_back(e.x());
  ey.push_back(e.y());
  ez.push_back(e.z());
  area.push_back(a);
}

Emitters ScreenCells(const Setup& setup, int c,
                     std::vector<std::array<int, 5>>* extents) {
  MESO_CHECK(c >= 1);
  Emitters cells;
  extents->clear();
  for (int s = 0; s < static_cast<int>(setup.screens.size()); ++s) {
    const Screen& sc = setup.screens[s];
    for (int y0 = 0; y0 < sc.height_px; y0 += c)
      for (int x0 = 0; x0 < sc.width_px; x0 += c) {
        const int x1 = std::min(x0 + c, sc.width_px),
                  y1 = std::min(y0 + c, sc.height_px);
        cells.Add(sc.PointInCamera(0.5 * (x0 + x1), 0.5 * (y0 + y1)),
                  sc.EmitDirection(),
                  (x1 - x0) * (y1 - y0) * sc.pixel_pitch_mm.x() *
                      sc.pixel_pitch_mm.y());
        extents->push_back({s, x0, y0, x1, y1});
      }
  }
  return cells;
}

std::vector<float> CellEmission(
    const std::vector<std::array<int, 5>>& extents,
    const std::vector<std::vector<Plane<uint8_t>>>& images,
    const std::array<float, 256>& lut) {
  const int m = static_cast<int>(images.size());
  const long n = static_cast<long>(extents.size());
  std::vector<float> emission(static_cast<std::size_t>(n) * m);
  ParallelFor(0, n, [&](long l0, long l1) {
    for (long l = l0; l < l1; ++l) {
      const auto& e = extents[l];
      for (int j = 0; j < m; ++j) {
        double sum = 0;
        for (int yy = e[2]; yy < e[4]; ++yy)
          for (int xx = e[1]; xx < e[3]; ++xx)
            sum += lut[images[j][e[0]](xx, yy)];
        emission[l * m + j] =
            static_cast<float>(sum / ((e[3] - e[1]) * (e[4] - e[2])));
      }
    }
  });
  return emission;
}

DiffuseBasis::DiffuseBasis(const Setup& setup, const Emitters& e,
                           const std::vector<float>& emission, int m, int step,
                           double lcd_falloff)
    : m_(m), step_(step) {
  MESO_CHECK(step >= 1 && m >= 1);
  MESO_CHECK(emission.size() == static_cast<std::size_t>(e.size()) * m);
  const int width = setup.camera.width, height = setup.camera.height;
  gw_ = (width - 1) / step + 2;
  gh_ = (height - 1) / step + 2;
  grid_.assign(static_cast<std::size_t>(gw_) * gh_ * m,
               Eigen::Vector3f::Zero());
  const float falloff = static_cast<float>(lcd_falloff);
  // Rays of the nodes alone (a ray map of a 13.5 MP camera is 162 MB).
  const int n = e.size();
  ParallelFor(0, gh_, [&](long g0, long g1) {
    for (long gy = g0; gy < g1; ++gy)
      for (int gx = 0; gx < gw_; ++gx) {
        const int px = std::min(gx * step, width - 1),
                  py = std::min(static_cast<int>(gy) * step, height - 1);
        const Eigen::Vector3d ray = setup.camera.PixelRay(px, py);
        const auto t = setup.RayToSample(ray);
        if (!t) continue;
        const Eigen::Vector3f p = (*t * ray).cast<float>();
        Eigen::Vector3f* d_out = &grid_[(gy * gw_ + gx) * m];
        for (int l = 0; l < n; ++l) {
          Eigen::Vector3f d(e.x[l] - p.x(), e.y[l] - p.y(), e.z[l] - p.z());
          const float dist = d.norm();
          d /= dist;
          const float ce =
              -(e.ex[l] * d.x() + e.ey[l] * d.y() + e.ez[l] * d.z());
          if (ce <= 0) continue;
          float w =
              static_cast<float>(1 / M_PI) * e.area[l] * ce / (dist * dist);
          if (falloff > 0) w *= std::pow(ce, falloff);
          for (int j = 0; j < m; ++j)
            d_out[j] += (w * emission[static_cast<std::size_t>(l) * m + j]) * d;
        }
      }
  });
}

Eigen::Vector3f DiffuseBasis::At(int x, int y, int j) const {
  const int gx = x / step_, gy = y / step_;
  const float fx = float(x - gx * step_) / step_,
              fy = float(y - gy * step_) / step_;
  auto at = [&](int ax, int ay) -> const Eigen::Vector3f& {
    return grid_[(static_cast<std::size_t>(ay) * gw_ + ax) * m_ + j];
  };
  return (1 - fy) * ((1 - fx) * at(gx, gy) + fx * at(gx + 1, gy)) +
         fy * ((1 - fx) * at(gx, gy + 1) + fx * at(gx + 1, gy + 1));
}

void DiffuseBasis::AllAt(int x, int y, float* out) const {
  const int gx = x / step_, gy = y / step_;
  const float fx = float(x - gx * step_) / step_,
              fy = float(y - gy * step_) / step_;
  auto node = [&](int ax, int ay) {
    return grid_[(static_cast<std::size_t>(ay) * gw_ + ax) * m_].data();
  };
  const float *a = node(gx, gy), *b = node(gx + 1, gy), *c = node(gx, gy + 1),
              *d = node(gx + 1, gy + 1);
  const float wa = (1 - fy) * (1 - fx), wb = (1 - fy) * fx, wc = fy * (1 - fx),
              wd = fy * fx;
  for (int i = 0; i < 3 * m_; ++i)
    out[i] = wa * a[i] + wb * b[i] + wc * c[i] + wd * d[i];
}

}  // namespace mesoscan
