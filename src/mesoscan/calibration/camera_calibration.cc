#include "mesoscan/calibration/camera_calibration.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "mesoscan/calibration/cv_helpers.h"
#include "mesoscan/calibration/opencv_storage.h"
#include "mesoscan/geometry/camera_cv.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/parallel.h"
#include "mesoscan/util/parse.h"

namespace mesoscan {
namespace fs = std::filesystem;

void CameraCalibrationOptions::Check() const {
  target.Check();
  Require(min_images >= 1, "calibration", "min images must be >= 1");
}

CameraCalibration CalibrateCamera(const std::vector<fs::path>& photos,
                                  const CameraCalibrationOptions& options) {
  options.Check();
  Require(!photos.empty(), "calibration", "no photos given");
  std::vector<Plane<uint8_t>> images(photos.size());
  for (std::size_t i = 0; i < photos.size(); ++i)
    images[i] = ReadGray8(photos[i]);
  return CalibrateCameraImages(images, photos, options);
}

CameraCalibration CalibrateCameraImages(
    const std::vector<Plane<uint8_t>>& images,
    const std::vector<fs::path>& photos,
    const CameraCalibrationOptions& options) {
  options.Check();
  Require(!images.empty(), "calibration", "no photos given");
  MESO_CHECK(photos.size() == images.size());
  for (std::size_t i = 0; i < images.size(); ++i)
    RequireSameSize(images[i], images[0], photos[i], photos[0]);
  std::vector<std::optional<TargetDetection>> detections(photos.size());
  ParallelFor(0, static_cast<long>(photos.size()), [&](long b, long e) {
    for (long i = b; i < e; ++i)
      detections[i] =
          DetectTarget(images[i], options.target, DetectionOptions());
  });
  const std::vector<Eigen::Vector3d> points = TargetPoints(options.target);
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < photos.size(); ++i)
    if (detections[i]) {
      object_points.emplace_back();
      image_points.emplace_back();
      ToCv(*detections[i], points, &object_points.back(), &image_points.back());
      used.push_back(i);
    }
  Require(static_cast<int>(used.size()) >= options.min_images, "calibration",
          "the target was found in " + std::to_string(used.size()) + " of " +
              std::to_string(photos.size()) + " photos; " +
              std::to_string(options.min_images) +
              " are needed: check --target, --columns and --rows, and take "
              "sharper photos that show the whole target");
  cv::Mat k, dist;
  std::vector<cv::Mat> rvecs, tvecs;
  int flags = options.fix_k3 ? cv::CALIB_FIX_K3 : 0;
  CameraCalibration result;
  const cv::Size size(images[0].width(), images[0].height());
  result.rms_px = cv::calibrateCamera(object_points, image_points, size, k,
                                      dist, rvecs, tvecs, flags);
  Camera& c = result.camera;
  c.width = size.width;
  c.height = size.height;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) c.K(r, col) = k.at<double>(r, col);
  for (int i = 0; i < 5 && i < dist.cols * dist.rows; ++i)
    c.distortion[i] = dist.at<double>(i);
  for (std::size_t i = 0; i < photos.size(); ++i)
    result.images.push_back(
        {photos[i], detections[i].has_value(),
         detections[i] ? static_cast<int>(detections[i]->index.size()) : 0,
         0.0});
  for (std::size_t u = 0; u < used.size(); ++u)
    result.images[used[u]].rms_px = ReprojectionRms(
        object_points[u], image_points[u], rvecs[u], tvecs[u], k, dist);
  return result;
}

Camera ReadOpenCvCalibration(const fs::path& path) {
  const std::string where = path.string();
  const OpenCvStorage storage = ReadOpenCvStorage(path);
  auto size = [&](const char* key) {
    const auto it = storage.scalars.find(key);
    Require(it != storage.scalars.end(), where,
            "no image_width / image_height");
    const int v = ParseCount(it->second, 999999999);
    Require(v > 0, where,
            std::string(key) + " must be a positive whole number");
    return v;
  };
  const auto k = storage.matrices.find("camera_matrix");
  Require(
      k != storage.matrices.end() && k->second.rows == 3 && k->second.cols == 3,
      where, "no 3x3 camera_matrix");
  Camera c;
  c.width = size("image_width");
  c.height = size("image_height");
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) c.K(r, col) = k->second.data[r * 3 + col];
  if (const auto d = storage.matrices.find("distortion_coefficients");
      d != storage.matrices.end())
    for (std::size_t i = 0; i < 5 && i < d->second.data.size(); ++i)
      c.distortion[i] = d->second.data[i];
  Require(c.K.allFinite() && c.K(0, 0) > 0 && c.K(1, 1) > 0, where,
          "camera_matrix has non-positive or non-finite focal lengths");
  for (double d : c.distortion)
    Require(std::isfinite(d), where, "distortion_coefficients are not finite");
  return c;
}

SamplePoseResult EstimateSamplePlane(const Camera& camera,
                                     const fs::path& photo,
                                     const TargetOptions& target,
                                     double thickness_mm) {
  target.Check();
  Require(thickness_mm >= 0 && std::isfinite(thickness_mm), "--thickness-mm",
          "must be >= 0");
  const Plane<uint8_t> image = ReadGray8(photo);
  RequireCameraSize(camera, image.width(), image.height(), photo.string());
  const std::optional<TargetDetection> detection =
      DetectTarget(image, target, DetectionOptions());
  Require(
      detection.has_value(), photo.string(),
      "target not found: check --target, --columns, --rows and that the whole "
      "target is sharp and in view");
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> corners;
  ToCv(*detection, TargetPoints(target), &object, &corners);
  SamplePoseResult result;
  const Eigen::Isometry3d camera_from_target =
      SolvePnP(camera, object, corners, &result.rms_px);
  const SamplePlane plane =
      SamplePlaneFromTargetPose(camera_from_target, thickness_mm);
  result.point = plane.point;
  result.normal = plane.normal;
  return result;
}

SamplePlane SamplePlaneFromTargetPose(
    const Eigen::Isometry3d& camera_from_target, double thickness_mm) {
  const Eigen::Vector3d t = camera_from_target.translation();
  SamplePlane plane;
  plane.normal = camera_from_target.linear().col(2);
  if (plane.normal.dot(t) > 0) plane.normal = -plane.normal;  // toward camera
  // The target's points lie on its top face; the base plane is below it.
  plane.point = t - thickness_mm * plane.normal;
  return plane;
}

void MergeCameraIntoSetup(const fs::path& setup_path, const Camera& camera) {
  Setup setup = ReadSetup(setup_path);
  setup.camera = camera;
  WriteSetup(setup_path, setup);
}

}  // namespace mesoscan
