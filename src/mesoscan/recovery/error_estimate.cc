#include "mesoscan/recovery/error_estimate.h"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// P(|e| < b) for e ~ N((a, 0), I): the integral over x = b sin t of the
// normal density in x times the mass within +-sqrt(b^2 - x^2) in y, which
// is smooth in t.
double RiceWithinUnit(double a, double b) {
  if (b <= 0) return 0;
  constexpr int kSteps = 64;  // midpoint rule on a smooth periodic-like
                              // integrand: ~1e-6
  double sum = 0;
  for (int i = 0; i < kSteps; ++i) {
    const double t = -M_PI / 2 + M_PI * (i + 0.5) / kSteps;
    const double x = b * std::sin(t), half = b * std::cos(t);
    sum += std::exp(-0.5 * (x - a) * (x - a)) *
           std::erf(half / std::sqrt(2.0)) * half;
  }
  return std::clamp(sum * (M_PI / kSteps) / std::sqrt(2 * M_PI), 0.0, 1.0);
}

// RiceWithinUnit on a grid of a, b in [0, kTableEnd], bilinear between.
class RiceTable {
 public:
  static constexpr double kTableEnd = 10, kStep = 0.1, kInvStep = 10;
  static constexpr int kSize = 101;
  RiceTable() {
    for (int i = 0; i < kSize; ++i)
      for (int j = 0; j < kSize; ++j)
        table_[i * kSize + j] = RiceWithinUnit(i * kStep, j * kStep);
  }
  double operator()(double a, double b) const {
    if (!(b > 0)) return 0;
    if (a >= kTableEnd || b >= kTableEnd) {
      // Far from the origin the magnitude is close to normal about a.
      const auto phi = [](double z) {
        return 0.5 * std::erfc(-z / std::sqrt(2.0));
      };
      return std::clamp(phi(b - a) - phi(-b - a), 0.0, 1.0);
    }
    const double fi = a * kInvStep, fj = b * kInvStep;
    const int i = std::min(static_cast<int>(fi), kSize - 2),
              j = std::min(static_cast<int>(fj), kSize - 2);
    const double u = fi - i, v = fj - j;
    const double* row0 = &table_[i * kSize + j];
    const double* row1 = row0 + kSize;
    return (1 - u) * ((1 - v) * row0[0] + v * row0[1]) +
           u * ((1 - v) * row1[0] + v * row1[1]);
  }

 private:
  std::array<double, kSize * kSize> table_;
};

const RiceTable& Table() {
  static const RiceTable table;
  return table;
}

// The per-axis variance sigma^2 from draws q of sigma^2 times a chi-square
// of 2 degrees (an exponential of mean 2 sigma^2): their mean with each
// draw clipped at 4 times the median (a wrong normal's deviation must not
// set its neighbours' spread), which keeps 1 - exp(-4 ln 2) of the mean.
// Reorders `q`.
constexpr float kClip = 4;
const double kKept = 1 - std::exp(-kClip * std::log(2.0));
double RobustVariance(std::vector<float>* q) {
  const std::size_t half = q->size() / 2;
  std::nth_element(q->begin(), q->begin() + half, q->end());
  const double clip = kClip * (*q)[half];
  double sum = 0;
  for (float v : *q) sum += std::min(double(v), clip);
  return sum / q->size() / kKept / 2;
}

// The 8 neighbours' offsets.
constexpr int kAround[8][2] = {{-1, -1}, {0, -1}, {1, -1}, {-1, 0},
                               {1, 0},   {-1, 1}, {0, 1},  {1, 1}};

// The centre's value predicted from the neighbours a mask (bit j: offset j)
// has: least squares on the richest of a quadratic, a plane and a constant
// in the offsets that they determine with a prediction variance c (in units
// of one neighbour's, the sum of the squared weights) of at most 3. c = 0:
// no neighbour.
struct Predictor {
  float weight[8] = {};
  float c = 0;
};
std::array<Predictor, 256> MakePredictors() {
  std::array<Predictor, 256> out;
  for (int mask = 1; mask < 256; ++mask) {
    for (int terms : {6, 3, 1}) {
      std::vector<int> have;
      for (int j = 0; j < 8; ++j)
        if (mask & (1 << j)) have.push_back(j);
      if (static_cast<int>(have.size()) < terms) continue;
      Eigen::MatrixXd a(have.size(), terms);
      for (std::size_t i = 0; i < have.size(); ++i) {
        const double u = kAround[have[i]][0], v = kAround[have[i]][1];
        const double row[6] = {1, u, v, u * u, v * v, u * v};
        for (int t = 0; t < terms; ++t) a(i, t) = row[t];
      }
      const Eigen::MatrixXd normal = a.transpose() * a;
      Eigen::FullPivLU<Eigen::MatrixXd> lu(normal);
      if (lu.rank() < terms) continue;
      // Weights of the fit's value at the centre: a (a^T a)^-1 e0.
      const Eigen::VectorXd e0 = Eigen::VectorXd::Unit(terms, 0);
      const Eigen::VectorXd wts = a * lu.solve(e0);
      if (wts.squaredNorm() > 3) continue;
      for (std::size_t i = 0; i < have.size(); ++i)
        out[mask].weight[have[i]] = static_cast<float>(wts[i]);
      out[mask].c = static_cast<float>(wts.squaredNorm());
      break;
    }
  }
  return out;
}
const std::array<Predictor, 256>& Predictors() {
  static const std::array<Predictor, 256> predictors = MakePredictors();
  return predictors;
}

// Angle (degrees) between unit n and the direction of m (any length).
// Below 25 degrees from asin's series (to 1e-4 of the angle), which is
// cheaper than atan2.
float AngleDeg(const Eigen::Vector3f& n, const Eigen::Vector3f& m) {
  const float len2 = m.squaredNorm();
  if (!(len2 > 0)) return kNaN;
  const float s = n.cross(m).norm(), c = n.dot(m);
  if (c > 0 && s < 0.42f * c) {
    const float inv = 1 / std::sqrt(len2);
    const float x = s * inv, x2 = x * x;
    return static_cast<float>(x * (1 + x2 * (1.f / 6 + x2 * (3.f / 40))) *
                              kDeg);
  }
  return static_cast<float>(std::atan2(s, c) * kDeg);
}

// Pixel (x, y)'s deviation d (degrees) from its neighbours' prediction
// and the predictor's variance c; false without a normal or a neighbour.
bool DeviationAt(const NormalMap& normals, int x, int y, float* d, float* c) {
  const int w = normals.width(), h = normals.height();
  const Eigen::Vector3f& n = normals(x, y);
  if (!HasNormal(n)) return false;
  const Eigen::Vector3f* around[8];
  int mask = 0;
  for (int j = 0; j < 8; ++j) {
    const int u = x + kAround[j][0], v = y + kAround[j][1];
    around[j] = u >= 0 && v >= 0 && u < w && v < h && HasNormal(normals(u, v))
                    ? &normals(u, v)
                    : nullptr;
    if (around[j]) mask |= 1 << j;
  }
  const Predictor& p = Predictors()[mask];
  if (!(p.c > 0)) return false;
  Eigen::Vector3f m = Eigen::Vector3f::Zero();
  for (int j = 0; j < 8; ++j)
    if (around[j]) m += p.weight[j] * *around[j];
  *d = AngleDeg(n, m);
  *c = p.c;
  return std::isfinite(*d);
}

}  // namespace

void ErrorEstimateOptions::Check() const {
  Require(within_deg > 0 && within_deg < 90, "error estimate",
          "within_deg must be in (0, 90)");
  Require(window >= 1 && window <= 8, "error estimate",
          "window must be 1 to 8");
  Require(draws >= 2 && draws <= 1000, "error estimate",
          "draws must be 2 to 1000");
  Require(min_pooled >= 1 && min_pooled < (2 * window + 1) * (2 * window + 1),
          "error estimate", "min_pooled must be 1 to the window's pixels");
}

double RiceWithin(double nu, double s, double r) {
  if (!(r > 0)) return 0;
  if (!(s > 0)) return nu < r ? 1 : 0;
  return Table()(std::abs(nu) / s, r / s);
}

ErrorEstimate EstimateNormalErrors(const NormalMap& normals,
                                   const Plane<float>& floor_deg,
                                   const ErrorEstimateOptions& options) {
  options.Check();
  const int w = normals.width(), h = normals.height();
  MESO_CHECK(floor_deg.empty() ||
             (floor_deg.width() == w && floor_deg.height() == h));
  // q = d^2 / (1 + c) is sigma^2 times a chi-square of 2 degrees. The
  // capture's spread, from the deviations of every row (of every 7th above
  // 4 MP).
  const int stride = static_cast<long>(w) * h > 4000000 ? 7 : 1;
  const int rows = (h + stride - 1) / stride;
  std::vector<std::vector<float>> samples(static_cast<std::size_t>(rows));
  ParallelFor(0, rows, [&](long r0, long r1) {
    for (long k = r0; k < r1; ++k) {
      const int y = static_cast<int>(k * stride);
      for (int x = 0; x < w; ++x) {
        float d, c;
        if (DeviationAt(normals, x, y, &d, &c))
          samples[k].push_back(d * d / (1 + c));
      }
    }
  });
  std::vector<float> sample;
  for (const std::vector<float>& row : samples)
    sample.insert(sample.end(), row.begin(), row.end());
  const double pooled = sample.empty() ? 0 : RobustVariance(&sample);
  const float global_clip = static_cast<float>(pooled * 2 * kKept * kClip);

  ErrorEstimate out;
  out.pooled_sigma_deg = std::sqrt(pooled);
  // No normal of the capture has neighbours to judge it by: none can be
  // vouched for.
  if (sample.empty()) {
    out.rms_deg = Plane<float>(w, h, kNaN);
    out.within = Plane<float>(w, h, 0.f);
    return out;
  }
  out.rms_deg = Plane<float>(w, h);
  out.within = Plane<float>(w, h);
  // The spread is known from a few draws only: the probability is averaged
  // over its likely values, sigma^2 times draws / chi-square of `draws`
  // degrees at the quantiles (k + 1/2) / 4 of that law (Wilson and
  // Hilferty's cube of a normal).
  std::array<double, 4> root;  // sqrt of each inflation of sigma^2
  {
    const double z[4] = {-1.1503, -0.3186, 0.3186, 1.1503};
    const double a = 2 / (9 * options.draws);
    for (int k = 0; k < 4; ++k)
      root[k] = std::pow(std::max(0.05, 1 - a + z[k] * std::sqrt(a)), -1.5);
  }
  const RiceTable& table = Table();
  const double within_deg = options.within_deg;
  const int r = options.window;

  // Bands of rows, each with a margin of whole 8 x 8 blocks (at least the
  // window) above and below, in buffers of the band's own.
  constexpr int kBlock = 8, kBand = 64;
  const int margin = kBlock * ((r + kBlock - 1) / kBlock);
  ParallelFor(0, (h + kBand - 1) / kBand, [&](long b0, long b1) {
    std::vector<float> dev, cs, q, row_sum, row_count, values;
    for (long band = b0; band < b1; ++band) {
      const int y0 = static_cast<int>(band) * kBand,
                y1 = std::min(h, y0 + kBand);
      const int ya = std::max(0, y0 - margin), yb = std::min(h, y1 + margin);
      const std::size_t n = static_cast<std::size_t>(yb - ya) * w;
      dev.assign(n, kNaN), cs.assign(n, 0.f), q.assign(n, 0.f);
      row_sum.resize(n), row_count.resize(n);
      const auto at = [&](int x, int y) {
        return (y - ya) * std::size_t(w) + x;
      };
      // Deviations; q clipped at kClip times its 8 x 8 block's median (the
      // capture's for a block with few), so that a wrong normal does not
      // set its neighbours' spread.
      for (int y = ya; y < yb; ++y)
        for (int x = 0; x < w; ++x) {
          float d, c;
          if (DeviationAt(normals, x, y, &d, &c))
            dev[at(x, y)] = d, cs[at(x, y)] = c, q[at(x, y)] = d * d / (1 + c);
        }
      for (int by = ya; by < yb; by += kBlock)
        for (int bx = 0; bx < w; bx += kBlock) {
          const int ey = std::min(yb, by + kBlock),
                    ex = std::min(w, bx + kBlock);
          values.clear();
          for (int y = by; y < ey; ++y)
            for (int x = bx; x < ex; ++x)
              if (std::isfinite(dev[at(x, y)])) values.push_back(q[at(x, y)]);
          float clip = global_clip;
          if (values.size() >= 8) {
            std::nth_element(values.begin(), values.begin() + values.size() / 2,
                             values.end());
            clip = kClip * values[values.size() / 2];
          }
          for (int y = by; y < ey; ++y)
            for (int x = bx; x < ex; ++x)
              q[at(x, y)] = std::min(q[at(x, y)], clip);
        }
      // Sums of the clipped q and their count along each row's window.
      for (int y = std::max(ya, y0 - r); y < std::min(yb, y1 + r); ++y) {
        const float* qr = &q[at(0, y)];
        const float* dr = &dev[at(0, y)];
        float sum = 0, count = 0;
        for (int x = 0; x < std::min(w, r); ++x)
          sum += qr[x], count += std::isfinite(dr[x]);
        for (int x = 0; x < w; ++x) {
          if (x + r < w) sum += qr[x + r], count += std::isfinite(dr[x + r]);
          if (x - r - 1 >= 0)
            sum -= qr[x - r - 1], count -= std::isfinite(dr[x - r - 1]);
          row_sum[at(x, y)] = sum, row_count[at(x, y)] = count;
        }
      }
      for (int y = y0; y < y1; ++y)
        for (int x = 0; x < w; ++x) {
          out.rms_deg(x, y) = kNaN;
          out.within(x, y) = 0;
          if (!HasNormal(normals(x, y))) continue;
          // The window's other deviations.
          const std::size_t i = at(x, y);
          const bool own = std::isfinite(dev[i]);
          double sum = -q[i], count = -double(own);
          for (int v = std::max(0, y - r); v <= std::min(h - 1, y + r); ++v)
            sum += row_sum[at(x, v)], count += row_count[at(x, v)];
          const double sigma2 = count >= options.min_pooled - 0.5
                                    ? std::max(0.0, sum) / count / kKept / 2
                                    : pooled;
          const double d = own ? dev[i] : 0, c = own ? cs[i] : 0;
          const double f2 = floor_deg.empty() || !std::isfinite(floor_deg(x, y))
                                ? 0
                                : double(floor_deg(x, y)) * floor_deg(x, y);
          // The offset nu and per-axis spread s of the pixel's error for
          // the spread sigma around it times `scale`. Given its own
          // deviation, the error is about d / (1 + c) with the rest of the
          // spread; without one, all of it. A deviation beyond what the
          // prediction's own error (sigma sqrt c) reaches in two of its
          // spreads is the pixel's own. A floor the neighbours cannot see
          // replaces a smaller spread (the light grid's quantisation is
          // what its deviations mostly show).
          const double sigma = std::sqrt(sigma2);
          const double share = own ? std::sqrt(c / (1 + c)) : 1;
          const double prediction = 2 * std::sqrt(c) * sigma;
          const double shrunk = d / (1 + c), spread = sigma * share;
          const auto error_law = [&](double scale, double* nu, double* s) {
            *nu = own ? std::max(shrunk, d - prediction * scale) : 0;
            *s = spread * scale;
            if (f2 >= *s * *s + *nu * *nu / 2) *nu = 0, *s = std::sqrt(f2);
          };
          double within = 0, nu, s;
          for (double k : root) {
            error_law(k, &nu, &s);
            if (s > 0) {
              const double inv = 1 / s;
              within += table(nu * inv, within_deg * inv);
            } else {
              within += nu < within_deg;
            }
          }
          out.within(x, y) = static_cast<float>(within / root.size());
          // The expected error from the spread as estimated (unbiased over
          // pixels; the probability is what a threshold selects on).
          error_law(1, &nu, &s);
          out.rms_deg(x, y) =
              static_cast<float>(std::sqrt(nu * nu + 2 * s * s));
        }
    }
  });
  return out;
}

Plane<float> QuantisationFloor(const LightGrid& grid, const Setup& setup,
                               const SurfacePoints& points,
                               const ScreenPointMap& screen_points) {
  const int w = setup.camera.width, h = setup.camera.height;
  Plane<float> floor(w, h, kNaN);
  if (screen_points.point.empty()) return floor;
  // Each screen's block edges in the camera frame (mm).
  std::vector<Eigen::Vector3f> ex, ey;
  for (const Screen& s : setup.screens) {
    const Eigen::Matrix3d rot = s.camera_from_screen.linear();
    ex.push_back((rot.col(0) * (s.pixel_pitch_mm.x() * s.width_px /
                                grid.columns_per_screen()))
                     .cast<float>());
    ey.push_back(
        (rot.col(1) * (s.pixel_pitch_mm.y() * s.height_px / grid.vertical()))
            .cast<float>());
  }
  ParallelFor(0, h, [&](long y0, long y1) {
    for (int y = static_cast<int>(y0); y < y1; ++y)
      for (int x = 0; x < w; ++x) {
        const int screen = screen_points.screen(x, y);
        if (screen == 0) continue;
        const Eigen::Vector3f p = points(x, y);
        const Eigen::Vector3f ray = screen_points.point(x, y) - p;
        const float dist = ray.norm();
        if (!(dist > 0)) continue;
        const Eigen::Vector3f u = ray / dist;
        const Eigen::Vector3f& a = ex[screen - 1];
        const Eigen::Vector3f& b = ey[screen - 1];
        // The block's extent across the ray, as angles; a uniform error over
        // each has a spread of extent / sqrt(12), the normal half of it.
        const float ax = (a - a.dot(u) * u).norm() / dist,
                    ay = (b - b.dot(u) * u).norm() / dist;
        const double var = (ax * ax + ay * ay) / 2.0 / 12.0 / 4.0;
        floor(x, y) = static_cast<float>(std::sqrt(var) * kDeg);
      }
  });
  return floor;
}

}  // namespace mesoscan
