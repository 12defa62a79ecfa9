#include "mesoscan/calibration/camera_calibration.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "mesoscan/calibration/cv_helpers.h"
#include "mesoscan/geometry/camera_cv.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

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
  std::vector<std::optional<TargetDetection>> detections(photos.size());
  for (std::size_t i = 0; i < photos.size(); ++i) {
    images[i] = ReadGray8(photos[i]);
    RequireSameSize(images[i], images[0], photos[i], photos[0]);
  }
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
  Require(fs::exists(path), where, "no such file");
  cv::FileStorage fs;
  try {
    fs.open(path.string(), cv::FileStorage::READ);
  } catch (const cv::Exception&) {
  }
  Require(fs.isOpened(), where, "not an OpenCV FileStorage (XML/YAML) file");
  cv::Mat k, dist;
  int width = 0, height = 0;
  // A matrix node declares its size before its data: a few bytes can ask
  // for gigabytes, so the size is checked before OpenCV allocates it.
  auto small_matrix = [&](const char* name, int most, cv::Mat* m) {
    const cv::FileNode node = fs[name];
    if (node.empty()) return;
    Require(node.isMap() && node["rows"].isInt() && node["cols"].isInt(), where,
            std::string(name) + " is not an opencv-matrix (rows, cols, data)");
    const int rows = node["rows"], cols = node["cols"];
    Require(rows >= 0 && cols >= 0 && rows <= most && cols <= most &&
                rows * cols <= most,
            where,
            std::string(name) + " of " + std::to_string(rows) + "x" +
                std::to_string(cols) + " values; at most " +
                std::to_string(most));
    node >> *m;
  };
  try {
    small_matrix("camera_matrix", 9, &k);
    small_matrix("distortion_coefficients", 14, &dist);
    fs["image_width"] >> width;
    fs["image_height"] >> height;
  } catch (const cv::Exception& e) {
    throw InputError(where + ": unreadable field (" + e.what() + ")");
  }
  Require(!k.empty() && k.rows == 3 && k.cols == 3, where,
          "no 3x3 camera_matrix");
  Require(width > 0 && height > 0, where, "no image_width / image_height");
  k.convertTo(k, CV_64F);
  Camera c;
  c.width = width;
  c.height = height;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) c.K(r, col) = k.at<double>(r, col);
  if (!dist.empty()) {
    dist.convertTo(dist, CV_64F);
    for (int i = 0; i < 5 && i < static_cast<int>(dist.total()); ++i)
      c.distortion[i] = dist.at<double>(i);
  }
  Require(c.K.allFinite() && c.K(0, 0) > 0 && c.K(1, 1) > 0, where,
          "camera_matrix has non-positive or non-finite focal lengths");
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
