#include "mesoscan/surface/integrate.h"

#include <Eigen/Core>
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

// L z = f for the 4-neighbour graph Laplacian L of the full (even-sized)
// grid, by cosine transforms; the constant part of z is 0.
cv::Mat SolveNeumann(const cv::Mat& f) {
  MESO_CHECK(f.type() == CV_32F || f.type() == CV_64F);
  const int pw = f.cols, ph = f.rows;
  cv::Mat F;
  cv::dct(f, F);
  std::vector<double> lx(pw), ly(ph);
  for (int u = 0; u < pw; ++u) lx[u] = 2 - 2 * std::cos(M_PI * u / pw);
  for (int v = 0; v < ph; ++v) ly[v] = 2 - 2 * std::cos(M_PI * v / ph);
  auto divide = [&](auto* row, int v) {
    for (int u = 0; u < pw; ++u) {
      const double lambda = lx[u] + ly[v];  // eigenvalues of L
      row[u] = lambda > 0 ? row[u] / lambda : 0;
    }
  };
  ParallelFor(0, ph, [&](long v0, long v1) {
    for (long v = v0; v < v1; ++v) {
      if (F.type() == CV_32F)
        divide(F.ptr<float>(v), static_cast<int>(v));
      else
        divide(F.ptr<double>(v), static_cast<int>(v));
    }
  });
  cv::Mat z;
  cv::idct(F, z);
  return z;
}

// Least squares over the full grid (missing gradients as 0) with Neumann
// borders: the discrete Poisson equation solved by cosine transforms
// (Simchony, Chellappa and Shao 1990). Two DCTs of the image size.
Plane<float> DctPoisson(const Gradients& g) {
  const int w = g.dx.width(), h = g.dx.height();
  const int pw = w + (w & 1), ph = h + (h & 1);  // cv::dct needs even sizes
  auto at = [&](const Plane<float>& p, int x, int y) {
    if (x < 0 || y < 0 || x >= w || y >= h) return 0.f;
    const float v = p(x, y);
    return std::isfinite(v) && std::isfinite(g.dx(x, y)) &&
                   std::isfinite(g.dy(x, y))
               ? v
               : 0.f;
  };
  // Divergence of the edge targets (mean gradients of the two pixels), the
  // right-hand side of the normal equations; edges leaving the grid count 0.
  cv::Mat f = cv::Mat::zeros(ph, pw, CV_64F);
  ParallelFor(0, h, [&](long y0, long y1) {
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      for (int x = 0; x < w; ++x) {
        double d = 0;
        if (x + 1 < w) d -= 0.5 * (at(g.dx, x, y) + at(g.dx, x + 1, y));
        if (x > 0) d += 0.5 * (at(g.dx, x - 1, y) + at(g.dx, x, y));
        if (y + 1 < h) d -= 0.5 * (at(g.dy, x, y) + at(g.dy, x, y + 1));
        if (y > 0) d += 0.5 * (at(g.dy, x, y - 1) + at(g.dy, x, y));
        f.at<double>(y, x) = d;
      }
    }
  });
  const cv::Mat z = SolveNeumann(f);
  Plane<float> out(w, h, kNaN);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (std::isfinite(g.dx(x, y)) && std::isfinite(g.dy(x, y)))
        out(x, y) = static_cast<float>(z.at<double>(y, x));
  return out;
}

// Masked least squares: sum over 4-neighbour edges between pixels with
// gradients of w (z_j - z_i - t_ij)^2, t the mean of the two pixels'
// gradients along the edge. Matrix-free: per pixel its right and down edges.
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
  // Right and down neighbours (-1: none), their targets and weights.
  std::vector<int> right(n, -1), down(n, -1), left(n, -1), up(n, -1);
  std::vector<float> t_right(n, 0.f), t_down(n, 0.f);
  std::vector<float> w_right(n, 0.f), w_down(n, 0.f);
  ParallelFor(0, n, [&](long i0, long i1) {
    for (long i = i0; i < i1; ++i) {
      const int x = pixels[i] % w, y = pixels[i] / w;
      if (x + 1 < w && index[pixels[i] + 1] >= 0) {
        right[i] = index[pixels[i] + 1];
        t_right[i] = 0.5f * (g.dx(x, y) + g.dx(x + 1, y));
        w_right[i] = 1;
      }
      if (y + 1 < h && index[pixels[i] + w] >= 0) {
        down[i] = index[pixels[i] + w];
        t_down[i] = 0.5f * (g.dy(x, y) + g.dy(x, y + 1));
        w_down[i] = 1;
      }
      if (x > 0) left[i] = index[pixels[i] - 1];
      if (y > 0) up[i] = index[pixels[i] - w];
    }
  });
  // (A z)_i = sum_j w_ij (z_i - z_j) + eps z_i; the tiny eps fixes each
  // region's free offset.
  constexpr double kEps = 1e-9;
  auto apply = [&](const Eigen::VectorXd& z, Eigen::VectorXd* az) {
    ParallelFor(0, n, [&](long i0, long i1) {
      for (long i = i0; i < i1; ++i) {
        double s = kEps * z[i];
        if (right[i] >= 0) s += w_right[i] * (z[i] - z[right[i]]);
        if (down[i] >= 0) s += w_down[i] * (z[i] - z[down[i]]);
        if (left[i] >= 0) s += w_right[left[i]] * (z[i] - z[left[i]]);
        if (up[i] >= 0) s += w_down[up[i]] * (z[i] - z[up[i]]);
        (*az)[i] = s;
      }
    });
  };
  const int pw = w + (w & 1), ph = h + (h & 1);
  // Preconditioner: the full grid's Laplacian, inverted by cosine
  // transforms; what is left to iterate on is the holes and the outline.
  auto precondition = [&](const Eigen::VectorXd& r, Eigen::VectorXd* zr) {
    // Single precision: a preconditioner need not be exact, and it halves
    // the cost of the transforms that dominate each iteration.
    cv::Mat f = cv::Mat::zeros(ph, pw, CV_32F);
    float* fd = f.ptr<float>(0);
    for (int i = 0; i < n; ++i)
      fd[(pixels[i] / w) * pw + pixels[i] % w] = static_cast<float>(r[i]);
    const cv::Mat zf = SolveNeumann(f);
    const float* zd = zf.ptr<float>(0);
    for (int i = 0; i < n; ++i)
      (*zr)[i] = zd[(pixels[i] / w) * pw + pixels[i] % w];
  };
  // The full-grid solution starts the iterations.
  const Plane<float> start = DctPoisson(g);
  Eigen::VectorXd z(n), rhs(n), r(n), zr(n), p(n), ap(n);
  for (int i = 0; i < n; ++i) z[i] = start.data()[pixels[i]];
  const int passes =
      o.method == IntegrateOptions::Method::kRobust ? o.reweight_passes : 1;
  for (int pass = 0; pass < passes; ++pass) {
    // rhs_i = -sum_j w_ij t_ij (t_ji = -t_ij).
    ParallelFor(0, n, [&](long i0, long i1) {
      for (long i = i0; i < i1; ++i) {
        double s = 0;
        if (right[i] >= 0) s -= w_right[i] * t_right[i];
        if (down[i] >= 0) s -= w_down[i] * t_down[i];
        if (left[i] >= 0) s += w_right[left[i]] * t_right[left[i]];
        if (up[i] >= 0) s += w_down[up[i]] * t_down[up[i]];
        rhs[i] = s;
      }
    });
    apply(z, &ap);
    r = rhs - ap;
    precondition(r, &zr);
    p = zr;
    double rz = r.dot(zr);
    const double stop = o.tolerance * rhs.norm();
    for (int it = 0; it < o.max_iterations && r.norm() > stop; ++it) {
      apply(p, &ap);
      const double pap = p.dot(ap);
      if (!(pap > 0)) break;
      const double alpha = rz / pap;
      z += alpha * p;
      r -= alpha * ap;
      precondition(r, &zr);
      const double rz_new = r.dot(zr);
      p = zr + (rz_new / rz) * p;
      rz = rz_new;
    }
    if (pass + 1 < passes) {
      const double s2 = o.discontinuity_mm * o.discontinuity_mm;
      for (int i = 0; i < n; ++i) {
        if (right[i] >= 0) {
          const double e = z[right[i]] - z[i] - t_right[i];
          w_right[i] = static_cast<float>(1 / (1 + e * e / s2));
        }
        if (down[i] >= 0) {
          const double e = z[down[i]] - z[i] - t_down[i];
          w_down[i] = static_cast<float>(1 / (1 + e * e / s2));
        }
      }
    }
  }
  for (int i = 0; i < n; ++i) out.data()[pixels[i]] = static_cast<float>(z[i]);
  return out;
}

// Subtracts each 4-connected region's mean height.
void CentreRegions(Plane<float>* z) {
  for (const std::vector<int>& region : ConnectedRegions(*z)) {
    double mean = 0;
    for (int i : region) mean += z->data()[i];
    mean /= region.size();
    for (int i : region) z->data()[i] -= static_cast<float>(mean);
  }
}

}  // namespace

std::vector<std::vector<int>> ConnectedRegions(const Plane<float>& z) {
  const int w = z.width(), h = z.height();
  std::vector<std::vector<int>> regions;
  std::vector<char> seen(static_cast<std::size_t>(w) * h, 0);
  std::vector<int> stack;
  for (int start = 0; start < w * h; ++start) {
    if (seen[start] || !std::isfinite(z.data()[start])) continue;
    std::vector<int> region;
    stack.push_back(start);
    seen[start] = 1;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      region.push_back(i);
      const int x = i % w, y = i / w;
      for (const int j : {x > 0 ? i - 1 : -1, x + 1 < w ? i + 1 : -1,
                          y > 0 ? i - w : -1, y + 1 < h ? i + w : -1})
        if (j >= 0 && !seen[j] && std::isfinite(z.data()[j])) {
          seen[j] = 1;
          stack.push_back(j);
        }
    }
    regions.push_back(std::move(region));
  }
  return regions;
}

double BasePlaneMmPerPixel(const Setup& setup) {
  // Base-plane distance between the central pixel and its right neighbour.
  const double cx = setup.camera.K(0, 2), cy = setup.camera.K(1, 2);
  const Eigen::Vector3d r0 = setup.camera.PixelRay(cx, cy),
                        r1 = setup.camera.PixelRay(cx + 1, cy);
  const auto t0 = setup.RayToSample(r0), t1 = setup.RayToSample(r1);
  Require(t0 && t1, "setup", "the camera does not see the sample plane");
  return (*t1 * r1 - *t0 * r0).norm();
}

Gradients GradientsFromNormals(const NormalMap& normals, const Setup& setup,
                               double min_nz) {
  RequireCameraSize(setup.camera, normals.width(), normals.height(),
                    "normal map");
  Gradients g;
  const int w = normals.width(), h = normals.height();
  g.dx = Plane<float>(w, h, kNaN);
  g.dy = Plane<float>(w, h, kNaN);
  g.mm_per_pixel = BasePlaneMmPerPixel(setup);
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
    case IntegrateOptions::Method::kDct:
      return "dct";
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
        IntegrateOptions::Method::kDct, IntegrateOptions::Method::kPoisson,
        IntegrateOptions::Method::kRobust})
    if (IntegrationMethodName(m) == name) return m;
  throw InputError("--method '" + name + "': use fc, dct, poisson or robust");
}

Plane<float> IntegrateGradients(const Gradients& g,
                                const IntegrateOptions& options) {
  options.Check();
  MESO_CHECK(g.dx.width() == g.dy.width() && g.dx.height() == g.dy.height());
  Plane<float> z = options.method == IntegrateOptions::Method::kFrankotChellappa
                       ? FrankotChellappa(g)
                       : (options.method == IntegrateOptions::Method::kDct
                              ? DctPoisson(g)
                              : LeastSquares(g, options));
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
