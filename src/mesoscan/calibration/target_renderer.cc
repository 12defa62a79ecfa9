#include "mesoscan/calibration/target_renderer.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "mesoscan/geometry/camera_cv.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

void TargetRenderOptions::Check() const {
  Require(supersample >= 1 && supersample <= 8, "target render",
          "supersample must be in [1, 8]");
  Require(noise_sigma >= 0 && blur_sigma >= 0, "target render",
          "noise and blur must be >= 0");
}

namespace {

// Reflectance (0 black, 1 white) of the target at (x, y) mm on its plane.
double Reflectance(const TargetOptions& t,
                   const std::vector<Eigen::Vector3d>& points, double x,
                   double y) {
  const double s = t.spacing_mm;
  const double width =
      (t.type == TargetType::kAsymmetricCircles ? 2 * t.columns : t.columns) *
      s;
  const double height = t.rows * s;
  if (x < -s || y < -s || x > width || y > height) return 1.0;  // paper margin
  if (t.type == TargetType::kChessboard) {
    if (x >= (t.columns) * s || y >= (t.rows) * s) return 1.0;
    const long i = static_cast<long>(std::floor(x / s)),
               j = static_cast<long>(std::floor(y / s));
    return ((i + j) & 1) ? 1.0 : 0.0;
  }
  const double radius =
      (t.type == TargetType::kAsymmetricCircles ? 0.35 : 0.3) * s;
  for (const Eigen::Vector3d& p : points)
    if ((p.x() - x) * (p.x() - x) + (p.y() - y) * (p.y() - y) < radius * radius)
      return 0.0;
  return 1.0;
}

}  // namespace

Plane<uint8_t> RenderTarget(const Camera& camera,
                            const Eigen::Isometry3d& camera_from_target,
                            const TargetOptions& target,
                            const TargetRenderOptions& o) {
  target.Check();
  o.Check();
  const std::vector<Eigen::Vector3d> points = TargetPoints(target);
  const Eigen::Isometry3d target_from_camera = camera_from_target.inverse();
  const int n = o.supersample;
  const cv::Mat k = CvCameraMatrix(camera), dist = CvDistortion(camera);
  cv::Mat shade(camera.height, camera.width, CV_64F);
  ParallelFor(0, camera.height, [&](long y0, long y1) {
    std::vector<cv::Point2d> in, out;
    for (long y = y0; y < y1; ++y) {
      in.clear();
      for (int x = 0; x < camera.width; ++x)
        for (int sy = 0; sy < n; ++sy)
          for (int sx = 0; sx < n; ++sx)
            in.emplace_back(x - 0.5 + (sx + 0.5) / n, y - 0.5 + (sy + 0.5) / n);
      cv::undistortPoints(in, out, k, dist);
      for (int x = 0; x < camera.width; ++x) {
        double sum = 0;
        for (int s = 0; s < n * n; ++s) {
          const cv::Point2d& u = out[x * n * n + s];
          const Eigen::Vector3d d =
              target_from_camera.linear() * Eigen::Vector3d(u.x, u.y, 1);
          const Eigen::Vector3d origin = target_from_camera.translation();
          double r = 1.0;
          if (std::abs(d.z()) > 1e-12) {
            const double t = -origin.z() / d.z();
            if (t > 0) {
              const Eigen::Vector3d p = origin + t * d;
              r = Reflectance(target, points, p.x(), p.y());
            }
          }
          sum += r;
        }
        shade.at<double>(static_cast<int>(y), x) = 30 + 200 * sum / (n * n);
      }
    }
  });
  if (o.blur_sigma > 0)
    cv::GaussianBlur(shade, shade, cv::Size(0, 0), o.blur_sigma);
  Plane<uint8_t> image(camera.width, camera.height);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0, o.noise_sigma);
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const double v =
          shade.at<double>(y, x) + (o.noise_sigma > 0 ? noise(rng) : 0);
      image(x, y) = static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  return image;
}

}  // namespace mesoscan
