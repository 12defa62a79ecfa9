#include "mesoscan/recovery/normals.h"

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

SurfacePoints::SurfacePoints(const Setup& setup)
    : width_(setup.camera.width),
      height_(setup.camera.height),
      cx_(static_cast<float>(setup.camera.K(0, 2))),
      cy_(static_cast<float>(setup.camera.K(1, 2))),
      inv_fx_(static_cast<float>(1 / setup.camera.K(0, 0))),
      inv_fy_(static_cast<float>(1 / setup.camera.K(1, 1))),
      skew_(static_cast<float>(setup.camera.K(0, 1) / setup.camera.K(1, 1))),
      normal_(setup.sample.normal.cast<float>()),
      offset_(static_cast<float>(setup.sample.normal.dot(setup.sample.point))) {
  if (setup.camera.HasDistortion()) rays_ = ComputeRayMap(setup.camera);
}

void SurfacePoints::Row(int y, float* __restrict px, float* __restrict py,
                        float* __restrict pz) const {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float ry = (y - cy_) * inv_fy_;
  for (int x = 0; x < width_; ++x) {
    float rx, ryy, rz;
    if (rays_.empty()) {
      rx = (x - cx_ - skew_ * (y - cy_)) * inv_fx_;
      ryy = ry;
      rz = 1.f;
    } else {
      rx = rays_(x, y).x();
      ryy = rays_(x, y).y();
      rz = rays_(x, y).z();
    }
    const float denom = normal_.x() * rx + normal_.y() * ryy + normal_.z() * rz;
    const float t = denom != 0 ? offset_ / denom : -1.f;
    px[x] = t > 0 ? t * rx : nan;
    py[x] = t > 0 ? t * ryy : nan;
    pz[x] = t > 0 ? t * rz : nan;
  }
}

namespace {

Eigen::Vector3f NormalFrom(const Eigen::Vector3f& light_position,
                           const Eigen::Vector3f& p) {
  const Eigen::Vector3f to_light =
      (light_position - p).normalized();                // eq. 5.4
  const Eigen::Vector3f to_camera = (-p).normalized();  // eq. 5.5
  return (to_light + to_camera).normalized();           // eq. 5.6
}

// Eq. 5.4-5.6 for a row of n pixels in structure-of-arrays form: the
// normal at surface point p that reflects light from l into the camera.
void NormalsOfRow(const float* __restrict lx, const float* __restrict ly,
                  const float* __restrict lz, const float* __restrict px,
                  const float* __restrict py, const float* __restrict pz, int n,
                  float* __restrict nx, float* __restrict ny,
                  float* __restrict nz) {
  for (int x = 0; x < n; ++x) {
    const float dx = lx[x] - px[x], dy = ly[x] - py[x], dz = lz[x] - pz[x];
    const float inv_l = 1.f / std::sqrt(dx * dx + dy * dy + dz * dz);
    const float inv_v =
        1.f / std::sqrt(px[x] * px[x] + py[x] * py[x] + pz[x] * pz[x]);
    const float hx = dx * inv_l - px[x] * inv_v,
                hy = dy * inv_l - py[x] * inv_v,
                hz = dz * inv_l - pz[x] * inv_v;
    // Divided, not multiplied by a reciprocal: unit to a float rounding,
    // which arccos of small angles is sensitive to.
    const float h = std::sqrt(hx * hx + hy * hy + hz * hz);
    nx[x] = hx / h;
    ny[x] = hy / h;
    nz[x] = hz / h;
  }
}

}  // namespace

NormalMap NormalsFromLights(const LightGrid& grid, const SurfacePoints& points,
                            const LightMap& map) {
  NormalMap normals = NormalsFromLights(grid, points, map.light.View());
  const int w = points.width();
  for (const LightMap::Refined& r : map.refined) {
    const int x = static_cast<int>(r.pixel % w),
              y = static_cast<int>(r.pixel / w);
    const Eigen::Vector3f p = points(x, y);
    if (map.light.data()[r.pixel] < 0 || !p.allFinite()) continue;
    Eigen::Vector3d position;
    normals.data()[r.pixel] = grid.PositionAt(r.column, r.row, &position)
                                  ? NormalFrom(position.cast<float>(), p)
                                  : NoNormal();
  }
  return normals;
}

NormalMap NormalsFromLights(const LightGrid& grid, const SurfacePoints& points,
                            PlaneView<const int32_t> light) {
  MESO_CHECK(light.width == points.width() && light.height == points.height());
  const int n = grid.num_lights();
  std::vector<float> lights_x(n), lights_y(n), lights_z(n);
  for (int l = 0; l < n; ++l) {
    lights_x[l] = static_cast<float>(grid.Position(l).x());
    lights_y[l] = static_cast<float>(grid.Position(l).y());
    lights_z[l] = static_cast<float>(grid.Position(l).z());
  }
  NormalMap normals(light.width, light.height);
  ParallelFor(0, light.height, [&](long y0, long y1) {
    const int w = light.width;  // local bound: the loops below vectorise
    std::vector<float> px(w), py(w), pz(w), lx(w), ly(w), lz(w), nx(w), ny(w),
        nz(w);
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      const int32_t* l = light.Row(y);
      for (int x = 0; x < w; ++x) {
        MESO_CHECK(l[x] < n);
        const int i = l[x] >= 0 ? l[x] : 0;
        lx[x] = lights_x[i];
        ly[x] = lights_y[i];
        lz[x] = lights_z[i];
      }
      points.Row(y, px.data(), py.data(), pz.data());
      NormalsOfRow(lx.data(), ly.data(), lz.data(), px.data(), py.data(),
                   pz.data(), w, nx.data(), ny.data(), nz.data());
      Eigen::Vector3f* out = normals.Row(y);
      for (int x = 0; x < w; ++x)
        out[x] = l[x] >= 0 ? Eigen::Vector3f(nx[x], ny[x], nz[x]) : NoNormal();
    }
  });
  return normals;
}

void NeighbourOptions::Check() const {
  Require(min_neighbours >= 0 && min_neighbours <= 8, "--min-neighbours",
          "must be 0 to 8");
  Require(max_degrees > 0 && max_degrees <= 180, "--neighbour-degrees",
          "must be in (0, 180]");
}

long RejectIsolatedNormals(const NeighbourOptions& options,
                           NormalMap* normals) {
  options.Check();
  if (options.min_neighbours == 0) return 0;
  const int w = normals->width(), h = normals->height();
  const float min_cos =
      static_cast<float>(std::cos(options.max_degrees * M_PI / 180));
  Plane<uint8_t> reject(w, h, 0);
  ParallelFor(0, h, [&](long y0, long y1) {
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      for (int x = 0; x < w; ++x) {
        const Eigen::Vector3f& n = (*normals)(x, y);
        if (!HasNormal(n)) continue;
        int count = 0, inside = 0;
        float best = -1;
        for (int v = std::max(0, y - 1); v <= std::min(h - 1, y + 1); ++v)
          for (int u = std::max(0, x - 1); u <= std::min(w - 1, x + 1); ++u) {
            if (u == x && v == y) continue;
            ++inside;
            const Eigen::Vector3f& m = (*normals)(u, v);
            if (!HasNormal(m)) continue;
            ++count;
            best = std::max(best, n.dot(m));
          }
        // At the image's border, the same share of the neighbours it has.
        const int needed = (options.min_neighbours * inside + 7) / 8;
        reject(x, y) = count < needed || best < min_cos;
      }
    }
  });
  long rejected = 0;
  for (std::size_t i = 0; i < reject.size(); ++i)
    if (reject.data()[i]) {
      normals->data()[i] = NoNormal();
      ++rejected;
    }
  return rejected;
}

ScreenPointMap::ScreenPointMap(int width, int height)
    : point(width, height, NoNormal()), screen(width, height, 0) {}

namespace {

// A row's structure-of-arrays scratch for NormalsOfScreenPointRow.
struct NormalRowBuffers {
  std::vector<float> px, py, pz, lx, ly, lz, nx, ny, nz;
  explicit NormalRowBuffers(int w)
      : px(w), py(w), pz(w), lx(w), ly(w), lz(w), nx(w), ny(w), nz(w) {}
};

// Row y's normals from its screen points `q` (on screen `screen`, 0: none)
// into `out`; `z` (null: on the plane) the heights, `c` the base plane's
// P0 . n. A point t r with (t r - P0) . n = z is the plane point scaled by
// (z + c) / c.
void NormalsOfScreenPointRow(const SurfacePoints& points, int y,
                             const Eigen::Vector3f* q, const uint8_t* screen,
                             const float* z, float c, NormalRowBuffers* b,
                             Eigen::Vector3f* out) {
  const int w = points.width();
  for (int x = 0; x < w; ++x) {
    b->lx[x] = q[x].x();
    b->ly[x] = q[x].y();
    b->lz[x] = q[x].z();
  }
  points.Row(y, b->px.data(), b->py.data(), b->pz.data());
  if (z)
    for (int x = 0; x < w; ++x) {
      const float k = std::isfinite(z[x]) ? (z[x] + c) / c : 1.f;
      b->px[x] *= k;
      b->py[x] *= k;
      b->pz[x] *= k;
    }
  NormalsOfRow(b->lx.data(), b->ly.data(), b->lz.data(), b->px.data(),
               b->py.data(), b->pz.data(), w, b->nx.data(), b->ny.data(),
               b->nz.data());
  for (int x = 0; x < w; ++x)
    out[x] = screen[x] && std::isfinite(b->px[x])
                 ? Eigen::Vector3f(b->nx[x], b->ny[x], b->nz[x])
                 : NoNormal();
}

}  // namespace

ScreenPointMap ScreenPointsFromPositions(const Setup& setup,
                                         const PhaseMap& map,
                                         const SurfacePoints* points,
                                         NormalMap* normals) {
  const int w = map.x.width(), h = map.x.height();
  MESO_CHECK(!normals ||
             (points && points->width() == w && points->height() == h));
  if (normals) *normals = NormalMap(w, h);
  const float c =
      static_cast<float>(setup.sample.point.dot(setup.sample.normal));
  // A flat screen's point is affine in the position: its origin and the
  // steps of one pixel along x and y, in the camera frame (float: 1e-4 mm
  // at desk distances).
  struct Span {
    float lo, width;
    Eigen::Vector3f origin, ex, ey;
    bool shaped;
  };
  std::vector<Span> spans;
  int at = 0;
  for (const Screen& screen : setup.screens) {
    const Eigen::Matrix3d rotation = screen.camera_from_screen.linear();
    spans.push_back(
        {float(at), float(screen.width_px),
         screen.camera_from_screen.translation().cast<float>(),
         (rotation.col(0) * screen.pixel_pitch_mm.x()).cast<float>(),
         (rotation.col(1) * screen.pixel_pitch_mm.y()).cast<float>(),
         screen.HasShape()});
    at += screen.width_px;
  }
  MESO_CHECK(spans.size() < 255);
  ScreenPointMap out;
  out.point = Plane<Eigen::Vector3f>(w, h);
  out.screen = Plane<uint8_t>(w, h);
  ParallelFor(0, h, [&](long y0, long y1) {
    std::optional<NormalRowBuffers> buffers;
    if (normals) buffers.emplace(w);
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      const float* xs = map.x.Row(y);
      const float* ys = map.y.Row(y);
      Eigen::Vector3f* point = out.point.Row(y);
      uint8_t* screen = out.screen.Row(y);
      for (int x = 0; x < w; ++x) {
        Eigen::Vector3f q = NoNormal();
        uint8_t on = 0;
        if (std::isfinite(ys[x]))
          for (std::size_t s = 0; s < spans.size(); ++s) {
            const Span& span = spans[s];
            const float local = xs[x] - span.lo;
            if (!(local >= 0 && local < span.width)) continue;
            q = span.shaped ? Eigen::Vector3f(setup.screens[s]
                                                  .PointInCamera(local, ys[x])
                                                  .cast<float>())
                            : Eigen::Vector3f(span.origin + local * span.ex +
                                              ys[x] * span.ey);
            on = static_cast<uint8_t>(s + 1);
            break;
          }
        point[x] = q;
        screen[x] = on;
      }
      if (normals)
        NormalsOfScreenPointRow(*points, y, point, screen, nullptr, c,
                                &*buffers, normals->Row(y));
    }
  });
  return out;
}

NormalMap NormalsFromScreenPoints(const Setup& setup,
                                  const SurfacePoints& points,
                                  const ScreenPointMap& screen_points,
                                  const Plane<float>* height) {
  const int w = points.width(), h = points.height();
  MESO_CHECK(screen_points.point.width() == w &&
             screen_points.point.height() == h);
  MESO_CHECK(!height || (height->width() == w && height->height() == h));
  const float c =
      static_cast<float>(setup.sample.point.dot(setup.sample.normal));
  NormalMap normals(w, h);
  ParallelFor(0, h, [&](long y0, long y1) {
    NormalRowBuffers buffers(w);
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      NormalsOfScreenPointRow(
          points, y, screen_points.point.Row(y), screen_points.screen.Row(y),
          height ? height->Row(y) : nullptr, c, &buffers, normals.Row(y));
    }
  });
  return normals;
}

void KeepScreenPointsWithNormals(const NormalMap& normals,
                                 ScreenPointMap* map) {
  MESO_CHECK(normals.width() == map->point.width() &&
             normals.height() == map->point.height());
  ParallelFor(0, normals.height(), [&](long y0, long y1) {
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      const Eigen::Vector3f* n = normals.Row(y);
      Eigen::Vector3f* point = map->point.Row(y);
      uint8_t* screen = map->screen.Row(y);
      for (int x = 0; x < normals.width(); ++x)
        if (!HasNormal(n[x])) {
          point[x] = NoNormal();
          screen[x] = 0;
        }
    }
  });
}

ScreenPointMap ScreenPointsFromLights(const LightGrid& grid,
                                      const LightMap& map,
                                      const NormalMap& normals) {
  ScreenPointMap out(normals.width(), normals.height());
  ParallelFor(0, normals.height(), [&](long y0, long y1) {
    for (long y = y0; y < y1; ++y)
      for (int x = 0; x < normals.width(); ++x) {
        const int light = map.light(x, static_cast<int>(y));
        if (light < 0 || !HasNormal(normals(x, static_cast<int>(y)))) continue;
        out.point(x, static_cast<int>(y)) = grid.Position(light).cast<float>();
        out.screen(x, static_cast<int>(y)) =
            static_cast<uint8_t>(grid.ScreenOf(light) + 1);
      }
  });
  for (const LightMap::Refined& r : map.refined) {
    Eigen::Vector3d position;
    if (map.light.data()[r.pixel] >= 0 && HasNormal(normals.data()[r.pixel]) &&
        grid.PositionAt(r.column, r.row, &position))
      out.point.data()[r.pixel] = position.cast<float>();
  }
  return out;
}

std::vector<float> SlopesInSampleFrame(const Setup& setup,
                                       const NormalMap& normals) {
  const Eigen::Matrix3f sample_from_camera =
      setup.SampleFromCamera().cast<float>();
  std::vector<float> out(normals.size() * 2,
                         std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < normals.size(); ++i) {
    if (!HasNormal(normals.data()[i])) continue;
    const Eigen::Vector3f n = sample_from_camera * normals.data()[i];
    if (!(n.z() > 0)) continue;
    out[2 * i] = -n.x() / n.z();
    out[2 * i + 1] = -n.y() / n.z();
  }
  return out;
}

}  // namespace mesoscan
