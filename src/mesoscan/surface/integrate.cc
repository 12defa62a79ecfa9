#include "mesoscan/surface/integrate.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <vector>

#include "mesoscan/surface/mesh.h"
#include "mesoscan/surface/relight.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

Plane<float> FrankotChellappa(const Gradients& g) {
  // The gradients of the even extension of z (mirrored to 2W x 2H) are
  // periodic, so the FFT solution has no wrap-around error at the borders.
  const int w = g.dx.width(), h = g.dx.height();
  const int fw = 2 * w, fh = 2 * h;
  cv::Mat p = cv::Mat::zeros(fh, fw, CV_32F),
          q = cv::Mat::zeros(fh, fw, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float a = g.dx(x, y), b = g.dy(x, y);
      if (!std::isfinite(a) || !std::isfinite(b)) a = b = 0;
      const int mx = fw - 1 - x, my = fh - 1 - y;
      p.at<float>(y, x) = a;
      q.at<float>(y, x) = b;
      p.at<float>(y, mx) = -a;
      q.at<float>(y, mx) = b;
      p.at<float>(my, x) = a;
      q.at<float>(my, x) = -b;
      p.at<float>(my, mx) = -a;
      q.at<float>(my, mx) = -b;
    }
  cv::Mat fp, fq;
  cv::dft(p, fp, cv::DFT_COMPLEX_OUTPUT);
  cv::dft(q, fq, cv::DFT_COMPLEX_OUTPUT);
  cv::Mat fz(fh, fw, CV_32FC2);
  ParallelFor(0, fh, [&](long y0, long y1) {
    for (long v = y0; v < y1; ++v) {
      const double wy = 2 * M_PI * (v < fh / 2 ? v : v - fh) / fh;
      for (int u = 0; u < fw; ++u) {
        const double wx = 2 * M_PI * (u < fw / 2 ? u : u - fw) / fw;
        const double d = wx * wx + wy * wy;
        const cv::Vec2f a = fp.at<cv::Vec2f>(v, u), b = fq.at<cv::Vec2f>(v, u);
        // Z = -j (wx P + wy Q) / (wx^2 + wy^2)
        const double re = wx * a[0] + wy * b[0], im = wx * a[1] + wy * b[1];
        fz.at<cv::Vec2f>(v, u) =
            d > 0 ? cv::Vec2f(float(im / d), float(-re / d)) : cv::Vec2f(0, 0);
      }
    }
  });
  cv::Mat z;
  cv::dft(fz, z, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  Plane<float> out(w, h, kNaN);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (std::isfinite(g.dx(x, y))) out(x, y) = z.at<float>(y, x);
  return out;
}

// Edges between 4-neighbours that both have gradients: z_b - z_a should be
// the mean of their gradients along the edge.
struct Edge {
  int a, b;
  float target;
};

Plane<float> LeastSquares(const Gradients& g, const IntegrateOptions& o) {
  const int w = g.dx.width(), h = g.dx.height();
  std::vector<int> index(static_cast<std::size_t>(w) * h, -1);
  std::vector<int> pixels;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (std::isfinite(g.dx(x, y)) && std::isfinite(g.dy(x, y))) {
        index[y * w + x] = static_cast<int>(pixels.size());
        pixels.push_back(y * w + x);
      }
  const int n = static_cast<int>(pixels.size());
  Plane<float> out(w, h, kNaN);
  if (n == 0) return out;
  std::vector<Edge> edges;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int a = index[y * w + x];
      if (a < 0) continue;
      if (x + 1 < w && index[y * w + x + 1] >= 0)
        edges.push_back(
            {a, index[y * w + x + 1], 0.5f * (g.dx(x, y) + g.dx(x + 1, y))});
      if (y + 1 < h && index[(y + 1) * w + x] >= 0)
        edges.push_back(
            {a, index[(y + 1) * w + x], 0.5f * (g.dy(x, y) + g.dy(x, y + 1))});
    }
  std::vector<float> weight(edges.size(), 1.f);
  // Frankot-Chellappa's solution starts the iterations: it already has the
  // long wavelengths that conjugate gradients are slow to build up.
  const Plane<float> start = FrankotChellappa(g);
  Eigen::VectorXd z(n);
  for (int i = 0; i < n; ++i) z[i] = start.data()[pixels[i]];
  const int passes =
      o.method == IntegrateOptions::Method::kRobust ? o.reweight_passes : 1;
  for (int pass = 0; pass < passes; ++pass) {
    // Normal equations of sum w (z_b - z_a - t)^2 plus a tiny pull to 0
    // that fixes each region's free offset.
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(edges.size() * 4 + n);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const Edge& ed = edges[e];
      const double ww = weight[e];
      t.emplace_back(ed.a, ed.a, ww);
      t.emplace_back(ed.b, ed.b, ww);
      t.emplace_back(ed.a, ed.b, -ww);
      t.emplace_back(ed.b, ed.a, -ww);
      rhs[ed.b] += ww * ed.target;
      rhs[ed.a] -= ww * ed.target;
    }
    for (int i = 0; i < n; ++i) t.emplace_back(i, i, 1e-9);
    Eigen::SparseMatrix<double> a(n, n);
    a.setFromTriplets(t.begin(), t.end());
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>,
                             Eigen::Lower | Eigen::Upper>
        cg;
    cg.setMaxIterations(o.max_iterations);
    cg.setTolerance(o.tolerance);
    cg.compute(a);
    z = cg.solveWithGuess(rhs, z);
    if (pass + 1 < passes) {
      const double s2 = o.discontinuity_mm * o.discontinuity_mm;
      for (std::size_t e = 0; e < edges.size(); ++e) {
        const double r = z[edges[e].b] - z[edges[e].a] - edges[e].target;
        weight[e] = static_cast<float>(1 / (1 + r * r / s2));
      }
    }
  }
  for (int i = 0; i < n; ++i) out.data()[pixels[i]] = static_cast<float>(z[i]);
  return out;
}

// Subtracts each 4-connected region's mean height.
void CentreRegions(Plane<float>* z) {
  const int w = z->width(), h = z->height();
  std::vector<int> label(static_cast<std::size_t>(w) * h, -1), stack;
  for (int start = 0; start < w * h; ++start) {
    if (label[start] >= 0 || !std::isfinite(z->data()[start])) continue;
    std::vector<int> region;
    stack.push_back(start);
    label[start] = start;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      region.push_back(i);
      const int x = i % w, y = i / w;
      for (const int j : {x > 0 ? i - 1 : -1, x + 1 < w ? i + 1 : -1,
                          y > 0 ? i - w : -1, y + 1 < h ? i + w : -1})
        if (j >= 0 && label[j] < 0 && std::isfinite(z->data()[j])) {
          label[j] = start;
          stack.push_back(j);
        }
    }
    double mean = 0;
    for (int i : region) mean += z->data()[i];
    mean /= region.size();
    for (int i : region) z->data()[i] -= static_cast<float>(mean);
  }
}

}  // namespace

Gradients GradientsFromNormals(const NormalMap& normals, const Setup& setup,
                               double min_nz) {
  RequireCameraSize(setup.camera, normals.width(), normals.height(),
                    "normal map");
  Gradients g;
  const int w = normals.width(), h = normals.height();
  g.dx = Plane<float>(w, h, kNaN);
  g.dy = Plane<float>(w, h, kNaN);
  // Base-plane distance between the central pixel and its right neighbour.
  const double cx = setup.camera.K(0, 2), cy = setup.camera.K(1, 2);
  const Eigen::Vector3d r0 = setup.camera.PixelRay(cx, cy),
                        r1 = setup.camera.PixelRay(cx + 1, cy);
  const auto t0 = setup.RayToSample(r0), t1 = setup.RayToSample(r1);
  Require(t0 && t1, "setup", "the camera does not see the sample plane");
  g.mm_per_pixel = (*t1 * r1 - *t0 * r0).norm();
  const Eigen::Matrix3f sample_from_camera =
      setup.SampleFromCamera().cast<float>();
  const float mm = static_cast<float>(g.mm_per_pixel);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3f n = normals(x, y);
      if (!HasNormal(n)) continue;
      const Eigen::Vector3f s = sample_from_camera * n;
      if (s.z() < min_nz) continue;
      g.dx(x, y) = -s.x() / s.z() * mm;  // dz/du
      g.dy(x, y) = s.y() / s.z() * mm;   // image y runs along -v
    }
  return g;
}

void IntegrateOptions::Check() const {
  const std::string w = "integrate options";
  Require(max_iterations >= 1, w, "max iterations must be >= 1");
  Require(tolerance > 0 && tolerance < 1, w, "tolerance must be in (0, 1)");
  Require(reweight_passes >= 1, w, "reweight passes must be >= 1");
  Require(discontinuity_mm > 0, w, "discontinuity must be positive");
}

std::string IntegrationMethodName(IntegrateOptions::Method method) {
  switch (method) {
    case IntegrateOptions::Method::kFrankotChellappa:
      return "fc";
    case IntegrateOptions::Method::kPoisson:
      return "poisson";
    case IntegrateOptions::Method::kRobust:
      return "robust";
  }
  return "";
}

IntegrateOptions::Method ParseIntegrationMethod(const std::string& name) {
  for (auto m :
       {IntegrateOptions::Method::kFrankotChellappa,
        IntegrateOptions::Method::kPoisson, IntegrateOptions::Method::kRobust})
    if (IntegrationMethodName(m) == name) return m;
  throw InputError("--method '" + name + "': use fc, poisson or robust");
}

Plane<float> IntegrateGradients(const Gradients& g,
                                const IntegrateOptions& options) {
  options.Check();
  MESO_CHECK(g.dx.width() == g.dy.width() && g.dx.height() == g.dy.height());
  Plane<float> z = options.method == IntegrateOptions::Method::kFrankotChellappa
                       ? FrankotChellappa(g)
                       : LeastSquares(g, options);
  CentreRegions(&z);
  return z;
}

SurfaceResult ReconstructSurface(const NormalMap& normals, const Setup& setup,
                                 const IntegrateOptions& integrate,
                                 const RelightOptions& relight) {
  SurfaceResult r;
  const Gradients g = GradientsFromNormals(normals, setup);
  r.mm_per_pixel = g.mm_per_pixel;
  r.height = IntegrateGradients(g, integrate);
  r.normals_in_sample =
      NormalsInSample(normals, setup.SampleFromCamera().cast<float>());
  r.relit = Relight(r.normals_in_sample, relight);
  return r;
}

}  // namespace mesoscan
