#include "mesoscan/geometry/camera.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "mesoscan/geometry/camera_cv.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

void RequireCameraSize(const Camera& camera, int width, int height,
                       const std::string& where) {
  Require(width == camera.width && height == camera.height, where,
          "photo is " + std::to_string(width) + "x" + std::to_string(height) +
              " but the setup's camera is " + std::to_string(camera.width) +
              "x" + std::to_string(camera.height) +
              " (photos of different sizes, or a camera calibrated at another "
              "resolution?)");
}

bool Camera::HasDistortion() const {
  for (double d : distortion)
    if (d != 0.0) return true;
  return false;
}

Eigen::Vector3d Camera::PixelRay(double u, double v) const {
  double x = (u - K(0, 2) - K(0, 1) * (v - K(1, 2)) / K(1, 1)) / K(0, 0);
  double y = (v - K(1, 2)) / K(1, 1);
  if (HasDistortion()) {
    std::vector<cv::Point2d> in{{u, v}}, out;
    cv::undistortPoints(in, out, CvCameraMatrix(*this), CvDistortion(*this));
    x = out[0].x;
    y = out[0].y;
  }
  return Eigen::Vector3d(x, y, 1.0).normalized();
}

Eigen::Vector2d Camera::Project(const Eigen::Vector3d& p) const {
  double x = p.x() / p.z(), y = p.y() / p.z();
  const auto& d = distortion;
  const double r2 = x * x + y * y;
  const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
  return {K(0, 0) * xd + K(0, 1) * yd + K(0, 2), K(1, 1) * yd + K(1, 2)};
}

Plane<Eigen::Vector3f> ComputeRayMap(const Camera& camera) {
  Plane<Eigen::Vector3f> rays(camera.width, camera.height);
  const cv::Mat k = CvCameraMatrix(camera), dist = CvDistortion(camera);
  const bool distorted = camera.HasDistortion();
  ParallelFor(0, camera.height, [&](long y0, long y1) {
    std::vector<cv::Point2d> in(camera.width), out;
    for (long y = y0; y < y1; ++y) {
      Eigen::Vector3f* row = rays.Row(static_cast<int>(y));
      if (distorted) {
        for (int x = 0; x < camera.width; ++x) in[x] = {double(x), double(y)};
        cv::undistortPoints(in, out, k, dist);
        for (int x = 0; x < camera.width; ++x)
          row[x] =
              Eigen::Vector3d(out[x].x, out[x].y, 1).normalized().cast<float>();
      } else {
        for (int x = 0; x < camera.width; ++x)
          row[x] = camera.PixelRay(x, static_cast<double>(y)).cast<float>();
      }
    }
  });
  return rays;
}

}  // namespace mesoscan
