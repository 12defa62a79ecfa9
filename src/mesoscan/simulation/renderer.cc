#include "mesoscan/simulation/renderer.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

void RenderOptions::Check() const {
  const std::string w = "render options";
  Require(phong_exponent >= 1 && std::isfinite(phong_exponent), w,
          "phong exponent must be >= 1");
  Require(specular >= 0 && diffuse_albedo >= 0 && ambient >= 0, w,
          "specular, diffuse albedo and ambient must be >= 0");
  Require(black_level >= 0 && black_level < 1, w,
          "black level must be in [0, 1)");
  Require(display_gamma > 0, w, "display gamma must be positive");
  Require(lcd_falloff >= 0, w, "LCD falloff exponent must be >= 0");
  Require(exposure >= 0 && std::isfinite(exposure), w,
          "exposure must be >= 0 (0 = auto)");
  Require(noise_sigma >= 0, w, "noise sigma must be >= 0");
  Require(bit_depth == 8 || bit_depth == 16, w, "bit depth must be 8 or 16");
  Require(cutoff > 0 && cutoff < 1, w, "cutoff must be in (0, 1)");
  Require(diffuse_step >= 1, w, "diffuse step must be >= 1");
  Require(footprint_samples >= 1 && footprint_samples <= 16, w,
          "footprint samples must be 1 to 16");
  Require(ggx_alpha >= 0 && ggx_alpha <= 1, w, "GGX alpha must be in [0, 1]");
  Require(lobe_samples >= 1 && lobe_samples <= 64, w,
          "lobe samples must be 1 to 64 per axis");
  Require(diffuse_cell_px >= 1, w, "diffuse cell size must be >= 1 pixel");
}

Renderer::Renderer(const Setup& setup, const LightGrid& grid,
                   const Sample& sample, const RenderOptions& options)
    : Renderer(setup, sample, options) {
  grid_ = &grid;
  const int n = grid.num_lights();
  for (int l = 0; l < n; ++l) {
    const Eigen::Vector3d p = grid.Position(l);
    const Screen& s = setup.screens[grid.ScreenOf(l)];
    const double block_w =
        s.width_px * s.pixel_pitch_mm.x() / grid.columns_per_screen();
    const double block_h = s.height_px * s.pixel_pitch_mm.y() / grid.vertical();
    lights_.Add(p, s.EmitDirection(), block_w * block_h);
  }
}

Renderer::Renderer(const Setup& setup, const Sample& sample,
                   const RenderOptions& options)
    : setup_(setup),
      grid_(nullptr),
      sample_(sample),
      options_(options),
      width_(setup.camera.width),
      height_(setup.camera.height) {
  options_.Check();
  cos_cutoff_ = std::pow(options_.cutoff, 1.0 / options_.phong_exponent);
  const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
  point_.assign(pixels, Eigen::Vector3f::Zero());
  mirror_.assign(pixels, Eigen::Vector3f::Zero());
  normals_ = NormalMap(width_, height_, NoNormal());
  sees_screen_ = Plane<uint8_t>(width_, height_, 0);
  const Plane<Eigen::Vector3f> rays = ComputeRayMap(setup.camera);
  sample_from_camera_ = setup.SampleFromCamera();
  heights_ = options_.relief_heights
                 ? dynamic_cast<const HeightFieldSample*>(&sample)
                 : nullptr;
  Require(!options_.relief_heights || heights_, "render options",
          "relief heights need a height-field sample, not a normal map");
  ParallelFor(0, height_, [&](long y0, long y1) {
    for (long y = y0; y < y1; ++y)
      for (int x = 0; x < width_; ++x) {
        const std::size_t i = y * width_ + x;
        const Eigen::Vector3d ray = rays(x, static_cast<int>(y)).cast<double>();
        Eigen::Vector3d p, n;
        if (!SurfaceAt(ray, &p, &n)) continue;
        const Eigen::Vector3d v = -ray;
        if (n.dot(v) <= 0) continue;
        const Eigen::Vector3d r = 2 * n.dot(v) * n - v;
        point_[i] = p.cast<float>();
        mirror_[i] = r.cast<float>();
        normals_.data()[i] = n.cast<float>();
        if (setup.TraceToScreens(p, r)) sees_screen_.data()[i] = 255;
      }
  });
}

bool Renderer::SurfaceAt(const Eigen::Vector3d& ray, Eigen::Vector3d* p,
                         Eigen::Vector3d* n) const {
  const auto t = setup_.RayToSample(ray);
  if (!t) return false;
  *p = *t * ray;
  Eigen::Vector3d uv = sample_from_camera_ * (*p - setup_.sample.point);
  if (heights_) {
    // The ray's point at the relief's height: (p - P0) . n = h(u, v), by
    // fixed-point steps (the relief is shallow against the distance).
    const double c = setup_.sample.point.dot(setup_.sample.normal);
    const double rn = ray.dot(setup_.sample.normal);
    for (int k = 0; k < 8; ++k) {
      *p = ((heights_->HeightAt(uv.x(), uv.y()) + c) / rn) * ray;
      uv = sample_from_camera_ * (*p - setup_.sample.point);
    }
  }
  *n = sample_from_camera_.transpose() * sample_.NormalAt(uv.x(), uv.y());
  return true;
}

float Renderer::Specular(int l, float cos_rl, float dx, float dy, float dz,
                         float d) const {
  float c = static_cast<float>(options_.specular *
                               std::pow(cos_rl, options_.phong_exponent));
  if (options_.lcd_falloff > 0) {
    const float ce =
        -(lights_.ex[l] * dx + lights_.ey[l] * dy + lights_.ez[l] * dz) / d;
    c *= ce > 0 ? std::pow(ce, static_cast<float>(options_.lcd_falloff)) : 0.f;
  }
  if (options_.inverse_distance) c /= d;
  return c;
}

double Renderer::Emission(double weight) const {
  const double w = std::clamp(weight, 0.0, 1.0);
  const double on =
      w <= 0 ? 0.0 : (w >= 1 ? 1.0 : std::pow(w, options_.display_gamma));
  return options_.black_level + (1 - options_.black_level) * on;
}

std::vector<Plane<float>> Renderer::RenderPatterns(
    const Eigen::MatrixXf& s) const {
  MESO_CHECK(grid_ && s.cols() == grid_->num_lights());
  const int m = static_cast<int>(s.rows()), n = grid_->num_lights();
  std::vector<Plane<float>> out;
  for (int j = 0; j < m; ++j) out.emplace_back(width_, height_, 0.f);
  // Emission of every (pattern, light), light-major for the inner loop.
  std::vector<float> emission(static_cast<std::size_t>(n) * m);
  for (int l = 0; l < n; ++l)
    for (int j = 0; j < m; ++j)
      emission[l * m + j] = static_cast<float>(Emission(s(j, l)));
  const float cos_cut2 = static_cast<float>(cos_cutoff_ * cos_cutoff_);
  ParallelFor(0, height_, [&](long y0, long y1) {
    std::vector<float> sums(m);
    for (long y = y0; y < y1; ++y)
      for (int x = 0; x < width_; ++x) {
        const std::size_t i = y * width_ + x;
        const Eigen::Vector3f& n_px = normals_.data()[i];
        if (!HasNormal(n_px) || options_.specular == 0) continue;
        const Eigen::Vector3f& p = point_[i];
        const Eigen::Vector3f& r = mirror_[i];
        std::fill(sums.begin(), sums.end(), 0.f);
        for (int l = 0; l < n; ++l) {
          const float dx = lights_.x[l] - p.x(), dy = lights_.y[l] - p.y(),
                      dz = lights_.z[l] - p.z();
          const float dot = r.x() * dx + r.y() * dy + r.z() * dz;
          const float d2 = dx * dx + dy * dy + dz * dz;
          if (dot <= 0 || dot * dot < cos_cut2 * d2) continue;
          const float d = std::sqrt(d2);
          if (n_px.x() * dx + n_px.y() * dy + n_px.z() * dz <= 0)
            continue;  // self shadow
          const float c = Specular(l, dot / d, dx, dy, dz, d);
          const float* e = &emission[static_cast<std::size_t>(l) * m];
          for (int j = 0; j < m; ++j) sums[j] += c * e[j];
        }
        for (int j = 0; j < m; ++j) out[j].data()[i] = sums[j];
      }
  });
  AddDiffuse(lights_, emission, &out);
  AddAmbient(&out);
  return out;
}

void Renderer::AddDiffuse(const Emitters& e, const std::vector<float>& emission,
                          std::vector<Plane<float>>* out) const {
  if (options_.diffuse_albedo <= 0) return;
  // The per-light clamp of N.L is dropped: the screens lie in front of the
  // sample, so N.L < 0 only happens at very steep normals.
  const int m = static_cast<int>(out->size());
  const DiffuseBasis basis(setup_, e, emission, m, options_.diffuse_step,
                           options_.lcd_falloff);
  const float albedo = static_cast<float>(options_.diffuse_albedo);
  ForEachSurfacePixel([&](int x, int y, std::size_t i) {
    const Eigen::Vector3f& n_px = normals_.data()[i];
    for (int j = 0; j < m; ++j)
      (*out)[j].data()[i] +=
          albedo * std::max(0.f, n_px.dot(basis.At(x, y, j)));
  });
}

void Renderer::AddAmbient(std::vector<Plane<float>>* out) const {
  if (options_.ambient > 0)
    for (auto& image : *out)
      for (std::size_t i = 0; i < image.size(); ++i)
        image.data()[i] += static_cast<float>(options_.ambient);
}

Plane<float> Renderer::RenderSingle(int light) const {
  MESO_CHECK(grid_ && light >= 0 && light < grid_->num_lights());
  Eigen::MatrixXf s = Eigen::MatrixXf::Zero(1, grid_->num_lights());
  s(0, light) = 1;
  if (options_.black_level > 0 || options_.diffuse_albedo > 0) {
    return std::move(RenderPatterns(s)[0]);
  }
  // Fast path: one light, no light from the others.
  Plane<float> out(width_, height_, static_cast<float>(options_.ambient));
  const Eigen::Vector3f pos(lights_.x[light], lights_.y[light],
                            lights_.z[light]);
  ForEachSurfacePixel([&](int, int, std::size_t i) {
    const Eigen::Vector3f& n_px = normals_.data()[i];
    const Eigen::Vector3f d = pos - point_[i];
    const float dist = d.norm();
    const float dot = mirror_[i].dot(d) / dist;
    if (dot < cos_cutoff_ || n_px.dot(d) <= 0) return;
    out.data()[i] += Specular(light, dot, d.x(), d.y(), d.z(), dist);
  });
  return out;
}

Plane<float> Renderer::RenderUniform(double weight) const {
  MESO_CHECK(grid_);
  Eigen::MatrixXf s = Eigen::MatrixXf::Constant(1, grid_->num_lights(),
                                                static_cast<float>(weight));
  return std::move(RenderPatterns(s)[0]);
}

namespace {

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double UnitFromBits(uint64_t bits) { return (bits >> 11) * 0x1.0p-53; }

}  // namespace

std::array<float, 256> Renderer::EmissionTable() const {
  std::array<float, 256> lut;
  // The setup's measured response, if it has one, else the options' gamma.
  for (int v = 0; v < 256; ++v)
    lut[v] = static_cast<float>(setup_.response.empty()
                                    ? Emission(v / 255.0)
                                    : options_.black_level +
                                          (1 - options_.black_level) *
                                              setup_.response.ShareOfValue(v));
  return lut;
}

template <typename PixelFn>
void Renderer::TraceScreenSamples(PixelFn&& fn) const {
  const int num_screens = static_cast<int>(setup_.screens.size());
  std::vector<ScreenFrame<float>> frames;
  for (const Screen& s : setup_.screens) frames.emplace_back(s);
  const int f = options_.footprint_samples;
  const int q = options_.perfect_mirror ? 1 : options_.lobe_samples;
  const float weight = DefaultSampleWeight();
  const float falloff = static_cast<float>(options_.lcd_falloff);
  const double exponent = 1.0 / (options_.phong_exponent + 1);
  if (options_.specular <= 0) return;
  ParallelFor(0, height_, [&](long y0, long y1) {
    std::vector<ScreenSample> hits;
    hits.reserve(f * f * q * q);
    for (long y = y0; y < y1; ++y)
      for (int x = 0; x < width_; ++x) {
        const std::size_t i = y * width_ + x;
        if (!HasNormal(normals_.data()[i])) continue;
        hits.clear();
        for (int a = 0; a < f * f; ++a) {
          const Eigen::Vector3d ray = setup_.camera.PixelRay(
              x - 0.5 + (a % f + 0.5) / f, y - 0.5 + (a / f + 0.5) / f);
          Eigen::Vector3d p, n;
          if (!SurfaceAt(ray, &p, &n)) continue;
          const double nv = -n.dot(ray);
          if (nv <= 0) continue;
          const Eigen::Vector3d r = 2 * nv * n + ray;
          const bool ggx = options_.ggx_alpha > 0;
          Eigen::Vector3d t1, t2;
          FrameAbout(ggx ? n : r, &t1, &t2);
          const uint64_t h = SplitMix64(options_.seed ^ SplitMix64(i * 64 + a));
          const double o1 = UnitFromBits(h), o2 = UnitFromBits(SplitMix64(h));
          const Eigen::Vector3f pf = p.cast<float>();
          for (int k = 0; k < q * q; ++k) {
            Eigen::Vector3d dir = r;
            if (!options_.perfect_mirror) {
              // Importance sampling on a rotated q x q grid: Phong about R,
              // or GGX half vectors about N.
              const double u1 = std::fmod((k % q + 0.5) / q + o1, 1.0);
              const double u2 = std::fmod((k / q + 0.5) / q + o2, 1.0);
              const double phi = 2 * M_PI * u2;
              if (ggx) {
                const double a2 = options_.ggx_alpha * options_.ggx_alpha;
                const double tan2 = a2 * u1 / std::max(1e-12, 1 - u1);
                const double cos_h = 1 / std::sqrt(1 + tan2);
                const double sin_h =
                    std::sqrt(std::max(0.0, 1 - cos_h * cos_h));
                const Eigen::Vector3d hv =
                    cos_h * n +
                    sin_h * (std::cos(phi) * t1 + std::sin(phi) * t2);
                dir = ray - 2 * ray.dot(hv) * hv;
              } else {
                const double cos_a = std::pow(u1, exponent);
                const double sin_a =
                    std::sqrt(std::max(0.0, 1 - cos_a * cos_a));
                dir = cos_a * r +
                      sin_a * (std::cos(phi) * t1 + std::sin(phi) * t2);
              }
              if (dir.dot(n) <= 0) continue;  // below the surface
            }
            const Eigen::Vector3f df = dir.cast<float>();
            // Nearest screen along dir.
            int best = -1;
            float best_t = std::numeric_limits<float>::infinity(), bx = 0,
                  by = 0, bz = 0;
            for (int s = 0; s < num_screens; ++s) {
              const ScreenFrame<float>& fr = frames[s];
              const Eigen::Vector3f o = fr.PointInScreen(pf);
              const Eigen::Vector3f d = fr.screen_from_camera * df;
              float sx, sy, tt;
              bool hit = false;
              if (fr.shaped) {
                double t = 0;
                const std::optional<Eigen::Vector2d> h =
                    setup_.screens[s].Trace(p, dir, &t);
                hit = h.has_value();
                if (hit) {
                  sx = static_cast<float>(h->x());
                  sy = static_cast<float>(h->y());
                  tt = static_cast<float>(t);
                }
              } else {
                hit = HitScreenFrame<float>(o, d, fr.pitch_x, fr.pitch_y,
                                            fr.width, fr.height, &sx, &sy, &tt);
              }
              if (hit && tt < best_t) {
                best = s;
                best_t = tt;
                bx = sx;
                by = sy;
                bz = d.z();
              }
            }
            if (best < 0) continue;
            float c = weight;
            if (falloff > 0) c *= std::pow(bz, falloff);
            const int col =
                std::min(static_cast<int>(bx), frames[best].width - 1);
            const int row =
                std::min(static_cast<int>(by), frames[best].height - 1);
            hits.push_back(
                {static_cast<uint32_t>(row * frames[best].width + col),
                 static_cast<uint32_t>(best), c});
          }
        }
        fn(i, hits);
      }
  });
}

namespace {

// The emission of every desktop pixel (screens one after the other, row by
// row) for one shown image: the table entry of its value.
std::vector<float> DesktopEmission(const std::vector<Plane<uint8_t>>& shown,
                                   const std::array<float, 256>& lut) {
  std::size_t n = 0;
  for (const Plane<uint8_t>& p : shown) n += p.size();
  std::vector<float> e(n);
  std::size_t k = 0;
  for (const Plane<uint8_t>& p : shown)
    for (std::size_t i = 0; i < p.size(); ++i) e[k++] = lut[p.data()[i]];
  return e;
}

// Desktop index of each screen's pixel (0, 0): screens one after the other.
std::vector<uint32_t> DesktopStarts(const Setup& setup) {
  std::vector<uint32_t> first;
  uint32_t next = 0;
  for (const Screen& s : setup.screens) {
    first.push_back(next);
    next += static_cast<uint32_t>(s.width_px * s.height_px);
  }
  return first;
}

}  // namespace

void Renderer::CheckScreenImage(
    const std::vector<Plane<uint8_t>>& per_screen) const {
  MESO_CHECK(per_screen.size() == setup_.screens.size());
  for (std::size_t s = 0; s < per_screen.size(); ++s)
    MESO_CHECK(per_screen[s].width() == setup_.screens[s].width_px &&
               per_screen[s].height() == setup_.screens[s].height_px);
}

std::vector<Plane<float>> Renderer::RenderScreenImages(
    const std::vector<std::vector<Plane<uint8_t>>>& images) const {
  for (const auto& per_screen : images) CheckScreenImage(per_screen);
  const int m = static_cast<int>(images.size());
  const std::array<float, 256> lut = EmissionTable();
  std::vector<Plane<float>> out;
  for (int j = 0; j < m; ++j) out.emplace_back(width_, height_, 0.f);
  TraceScreenSamples([&](std::size_t i, const std::vector<ScreenSample>& hits) {
    for (int j = 0; j < m; ++j) {
      float sum = 0;
      for (const ScreenSample& h : hits)
        sum += h.weight * lut[images[j][h.screen].data()[h.index]];
      out[j].data()[i] = sum;
    }
  });
  AddScreenDiffuseAndAmbient(images, lut, &out);
  return out;
}

void Renderer::AddScreenDiffuseAndAmbient(
    const std::vector<std::vector<Plane<uint8_t>>>& images,
    const std::array<float, 256>& lut, std::vector<Plane<float>>* out) const {
  if (options_.diffuse_albedo > 0) {
    MESO_CHECK(images.size() == out->size());
    // Screen cells as small emitters with their average emission.
    std::vector<std::array<int, 5>> extents;
    const Emitters cells =
        ScreenCells(setup_, options_.diffuse_cell_px, &extents);
    const std::vector<float> emission = CellEmission(extents, images, lut);
    AddDiffuse(cells, emission, out);
  }
  AddAmbient(out);
}

std::optional<ScreenSampleCache> Renderer::CacheScreenSamples(
    std::size_t max_bytes) const {
  ScreenSampleCache cache;
  cache.width = width_;
  cache.rows.resize(height_);
  const bool weighted = options_.lcd_falloff > 0;
  const std::vector<uint32_t> first = DesktopStarts(setup_);
  std::atomic<std::size_t> bytes{0};
  std::atomic<bool> over{false};
  TraceScreenSamples([&](std::size_t i, const std::vector<ScreenSample>& hits) {
    if (over) return;
    // A row's pixels come in order, from one thread.
    ScreenSampleCache::Row& row = cache.rows[i / width_];
    std::size_t add = hits.size() * (weighted ? 8 : 4);
    if (row.start.empty()) {
      row.start.assign(width_ + 1, 0);
      add += 4 * (width_ + 1);
    }
    row.start[i % width_ + 1] = static_cast<uint32_t>(hits.size());
    for (const ScreenSample& h : hits) {
      row.index.push_back(first[h.screen] + h.index);
      if (weighted) row.weight.push_back(h.weight);
    }
    if (bytes.fetch_add(add) + add > max_bytes) over = true;
  });
  if (over) return std::nullopt;
  for (ScreenSampleCache::Row& row : cache.rows)  // counts -> offsets
    for (std::size_t x = 1; x < row.start.size(); ++x)
      row.start[x] += row.start[x - 1];
  cache.weight = weighted ? 0.f : DefaultSampleWeight();
  cache.bytes = bytes;
  return cache;
}

float Renderer::DefaultSampleWeight() const {
  const int f = options_.footprint_samples;
  const int q = options_.perfect_mirror ? 1 : options_.lobe_samples;
  return static_cast<float>(options_.specular) /
         static_cast<float>(f * f * q * q);
}

Plane<float> Renderer::RenderCachedScreenImage(
    const ScreenSampleCache& cache,
    const std::vector<Plane<uint8_t>>& per_screen) const {
  CheckScreenImage(per_screen);
  MESO_CHECK(cache.width == width_ &&
             static_cast<int>(cache.rows.size()) == height_);
  const std::array<float, 256> lut = EmissionTable();
  const std::vector<float> emission = DesktopEmission(per_screen, lut);
  std::vector<Plane<float>> out;
  out.emplace_back(width_, height_, 0.f);
  ParallelFor(0, height_, [&](long y0, long y1) {
    for (long y = y0; y < y1; ++y) {
      const ScreenSampleCache::Row& row = cache.rows[y];
      float* o = out[0].data() + y * width_;
      if (row.start.empty()) continue;
      for (int x = 0; x < width_; ++x) {
        float sum = 0;
        for (uint32_t k = row.start[x]; k < row.start[x + 1]; ++k)
          sum += (row.weight.empty() ? cache.weight : row.weight[k]) *
                 emission[row.index[k]];
        o[x] = sum;
      }
    }
  });
  // Only the diffuse term reads the images, as a set of one.
  std::vector<std::vector<Plane<uint8_t>>> images;
  if (options_.diffuse_albedo > 0) {
    images.emplace_back();
    for (const Plane<uint8_t>& p : per_screen) images[0].push_back(p.Clone());
  }
  AddScreenDiffuseAndAmbient(images, lut, &out);
  return std::move(out[0]);
}

double Renderer::ChooseExposure(const Plane<float>& brightest) const {
  if (options_.exposure > 0) return options_.exposure;
  std::vector<float> values(brightest.data(),
                            brightest.data() + brightest.size());
  const std::size_t k = std::min(
      values.size() - 1, static_cast<std::size_t>(values.size() * 0.999));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  const double high = values[k];
  return high > 0 ? 0.9 / high : 1.0;
}

double Renderer::PatternExposure(
    const std::vector<Plane<float>>& radiance) const {
  double exposure = std::numeric_limits<double>::infinity();
  for (const Plane<float>& r : radiance)
    exposure = std::min(exposure, ChooseExposure(r));
  return exposure;
}

double Renderer::SingleSourceExposure() const {
  if (options_.exposure > 0) return options_.exposure;
  return 0.9 / (options_.specular + options_.ambient);
}

Plane<uint16_t> Renderer::Expose(const Plane<float>& radiance, double exposure,
                                 uint64_t image_index) const {
  Plane<uint16_t> out(radiance.width(), radiance.height());
  const double levels = options_.bit_depth == 8 ? 255.0 : 65535.0;
  const double scale = options_.bit_depth == 8 ? 257.0 : 1.0;
  ParallelFor(0, radiance.height(), [&](long y0, long y1) {
    // One stream per row keeps results independent of the thread count.
    for (long y = y0; y < y1; ++y) {
      std::mt19937_64 rng(options_.seed * 0x9E3779B97F4A7C15ull +
                          image_index * 100003ull + y);
      std::normal_distribution<double> noise(0.0, options_.noise_sigma);
      for (int x = 0; x < radiance.width(); ++x) {
        double v = exposure * radiance(x, static_cast<int>(y));
        if (options_.noise_sigma > 0) v += noise(rng);
        v = std::clamp(v, 0.0, 1.0);
        out(x, static_cast<int>(y)) =
            static_cast<uint16_t>(std::lround(std::lround(v * levels) * scale));
      }
    }
  });
  return out;
}

}  // namespace mesoscan
