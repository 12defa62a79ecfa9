#include "mesoscan/simulation/samples.h"

#include <cmath>

#include "mesoscan/io/image_io.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/io/npy.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace fs = std::filesystem;
namespace {

// Smooth step 0..1 over [a, b].
double Smooth(double a, double b, double x) {
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

class WallSample : public HeightFieldSample {
 public:
  double HeightAt(double u, double v) const override {
    const double bw = 10, bh = 5, mortar = 0.8, depth = 0.9;
    const double row = std::floor(v / bh);
    const double shift = std::fmod(std::abs(row), 2.0) * bw / 2;
    const double x = u + shift - bw * std::floor((u + shift) / bw);  // [0, bw)
    const double y = v - bh * row;                                   // [0, bh)
    const double hw = (bw - mortar) / 2, hh = (bh - mortar) / 2;
    const double xn = (x - bw / 2) / hw, yn = (y - bh / 2) / hh;
    if (std::abs(xn) >= 1 || std::abs(yn) >= 1) return 0;
    return depth * (1 - xn * xn) * (1 - yn * yn);
  }
};

class BumpsSample : public HeightFieldSample {
 public:
  double HeightAt(double u, double v) const override {
    const double spacing = 8, sigma = 1.8, amplitude = 1.0;
    const double cu = spacing * std::round(u / spacing);
    const double cv = spacing * std::round(v / spacing);
    double h = 0;
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j) {
        const double du = u - cu - i * spacing, dv = v - cv - j * spacing;
        h += amplitude * std::exp(-(du * du + dv * dv) / (2 * sigma * sigma));
      }
    return h;
  }
};

class CoinSample : public HeightFieldSample {
 public:
  double HeightAt(double u, double v) const override {
    const double r = std::hypot(u, v);
    const double radius = 19;
    if (r >= radius) return 0;
    // Rim: a rounded ridge near the edge, on a field raised 0.4 mm whose
    // diagonal guilloche lines tilt it enough to catch the screens.
    const double edge = 0.4 * (1 - Smooth(radius - 0.6, radius, r));
    const double rim = 0.5 * std::exp(-std::pow((r - 17.2) / 0.7, 2));
    const double field =
        r < 16 ? 0.15 * std::sin(2 * M_PI * (0.866 * u + 0.5 * v) / 2.4) *
                     (1 - Smooth(14.5, 16, r))
               : 0;
    // Portrait: a head-like mound with a nose, and a ring of beads.
    const double head =
        2.0 *
        std::exp(-(std::pow((u + 1) / 6.0, 2) + std::pow((v - 1) / 7.5, 2)));
    const double nose = 0.6 * std::exp(-(std::pow((u - 5.2) / 1.2, 2) +
                                         std::pow((v - 0.5) / 1.6, 2)));
    const double ring = r > 13.5 && r < 15.5
                            ? 0.12 *
                                  std::pow(std::sin(M_PI * (r - 13.5) / 2), 2) *
                                  (0.5 + 0.5 * std::cos(24 * std::atan2(v, u)))
                            : 0;
    return edge + rim + field + head + nose + ring;
  }
};

class FlatSample : public Sample {
 public:
  Eigen::Vector3d NormalAt(double, double) const override {
    return Eigen::Vector3d::UnitZ();
  }
};

// Normals on a grid of `mm_per_pixel`, bilinearly interpolated.
class GridNormalSample : public Sample {
 public:
  GridNormalSample(int width, int height, double mm_per_pixel,
                   std::vector<Eigen::Vector3d> normals)
      : width_(width),
        height_(height),
        pitch_(mm_per_pixel),
        normals_(std::move(normals)) {}
  Eigen::Vector3d NormalAt(double u, double v) const override {
    // Pixel (x, y) centre at u = (x - (W-1)/2) pitch, v = -(y - (H-1)/2) pitch.
    const double x = u / pitch_ + (width_ - 1) / 2.0;
    const double y = -v / pitch_ + (height_ - 1) / 2.0;
    if (x < 0 || y < 0 || x > width_ - 1 || y > height_ - 1)
      return Eigen::Vector3d::UnitZ();
    const int x0 =
        std::min(static_cast<int>(x), width_ - 2 < 0 ? 0 : width_ - 2);
    const int y0 =
        std::min(static_cast<int>(y), height_ - 2 < 0 ? 0 : height_ - 2);
    const int x1 = std::min(x0 + 1, width_ - 1),
              y1 = std::min(y0 + 1, height_ - 1);
    const double fx = x - x0, fy = y - y0;
    const Eigen::Vector3d n =
        (1 - fy) * ((1 - fx) * At(x0, y0) + fx * At(x1, y0)) +
        fy * ((1 - fx) * At(x0, y1) + fx * At(x1, y1));
    return n.normalized();
  }

 private:
  const Eigen::Vector3d& At(int x, int y) const {
    return normals_[y * width_ + x];
  }
  int width_, height_;
  double pitch_;
  std::vector<Eigen::Vector3d> normals_;
};

}  // namespace

Eigen::Vector3d HeightFieldSample::NormalAt(double u, double v) const {
  const double e = 1e-4;
  const double hu = (HeightAt(u + e, v) - HeightAt(u - e, v)) / (2 * e);
  const double hv = (HeightAt(u, v + e) - HeightAt(u, v - e)) / (2 * e);
  return Eigen::Vector3d(-hu, -hv, 1).normalized();
}

std::vector<std::string> BuiltInSampleNames() {
  return {"wall", "bumps", "coin", "flat"};
}

std::unique_ptr<Sample> MakeBuiltInSample(const std::string& name) {
  if (name == "wall") return std::make_unique<WallSample>();
  if (name == "bumps") return std::make_unique<BumpsSample>();
  if (name == "coin") return std::make_unique<CoinSample>();
  if (name == "flat") return std::make_unique<FlatSample>();
  throw InputError("sample '" + name +
                   "': unknown; built-in samples are wall, bumps, coin, flat");
}

std::unique_ptr<Sample> LoadNormalMapSample(const fs::path& path,
                                            double mm_per_pixel) {
  Require(mm_per_pixel > 0 && std::isfinite(mm_per_pixel), path.string(),
          "mm per pixel must be positive");
  const NormalMap map = ReadNormalsPng(path);
  std::vector<Eigen::Vector3d> normals(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    const Eigen::Vector3f& n = map.data()[i];
    normals[i] = HasNormal(n) ? Eigen::Vector3d(n.cast<double>())
                              : Eigen::Vector3d::UnitZ();
    Require(normals[i].z() > 0, path.string(),
            "normal at pixel " + std::to_string(i % map.width()) + "," +
                std::to_string(i / map.width()) + " faces away (blue < 0.5)");
  }
  return std::make_unique<GridNormalSample>(map.width(), map.height(),
                                            mm_per_pixel, std::move(normals));
}

Plane<float> BuiltInHeightMap(const std::string& name, int width, int height,
                              double mm_per_pixel) {
  const std::unique_ptr<Sample> sample = MakeBuiltInSample(name);
  Require(width >= 2 && height >= 2 && width <= 16384 && height <= 16384,
          "height map", "size must be 2x2 to 16384x16384");
  Require(mm_per_pixel > 0 && std::isfinite(mm_per_pixel), "height map",
          "mm per pixel must be positive");
  const auto* field = dynamic_cast<const HeightFieldSample*>(sample.get());
  Plane<float> map(width, height, 0.f);
  if (!field) return map;  // the flat sample
  ParallelFor(0, height, [&](long y0, long y1) {
    for (long y = y0; y < y1; ++y)
      for (int x = 0; x < width; ++x)
        map(x, static_cast<int>(y)) = static_cast<float>(
            field->HeightAt((x - (width - 1) / 2.0) * mm_per_pixel,
                            -(y - (height - 1) / 2.0) * mm_per_pixel));
  });
  return map;
}

std::unique_ptr<Sample> LoadHeightMapSample(const fs::path& path,
                                            double mm_per_pixel,
                                            double mm_per_unit) {
  const std::string where = path.string();
  Require(mm_per_pixel > 0 && std::isfinite(mm_per_pixel), where,
          "mm per pixel must be positive");
  Require(mm_per_unit > 0 && std::isfinite(mm_per_unit), where,
          "height scale (mm per unit) must be positive");
  int width = 0, height = 0;
  std::vector<float> h;
  if (path.extension() == ".npy") {
    NpyArray a = ReadNpy(path);
    Require(a.shape.size() == 2, where, "height map must be a 2-D HxW array");
    height = static_cast<int>(a.shape[0]);
    width = static_cast<int>(a.shape[1]);
    h = std::move(a.values);
  } else {
    const Plane<uint16_t> image = ReadIntensity(path);
    width = image.width();
    height = image.height();
    h.assign(image.data(), image.data() + image.size());
  }
  Require(width >= 2 && height >= 2, where, "height map must be at least 2x2");
  for (float v : h)
    Require(std::isfinite(v), where, "height map has NaN or infinity");
  auto at = [&](int x, int y) {
    x = std::clamp(x, 0, width - 1);
    y = std::clamp(y, 0, height - 1);
    return static_cast<double>(h[y * width + x]) * mm_per_unit;
  };
  std::vector<Eigen::Vector3d> normals(h.size());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      // Image rows go down while v goes up: dh/dv = -(dh/drow).
      const double hu = (at(x + 1, y) - at(x - 1, y)) / (2 * mm_per_pixel);
      const double hv = -(at(x, y + 1) - at(x, y - 1)) / (2 * mm_per_pixel);
      normals[y * width + x] = Eigen::Vector3d(-hu, -hv, 1).normalized();
    }
  return std::make_unique<GridNormalSample>(width, height, mm_per_pixel,
                                            std::move(normals));
}

}  // namespace mesoscan
