#include "mesoscan/calibration/camera_calibration.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mesoscan/geometry/camera_cv.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace fs = std::filesystem;

TargetType ParseTargetType(const std::string& name) {
  if (name == "chessboard") return TargetType::kChessboard;
  if (name == "circles") return TargetType::kCircles;
  if (name == "asymmetric-circles") return TargetType::kAsymmetricCircles;
  throw InputError("--target '" + name +
                   "': use chessboard, circles or asymmetric-circles");
}

void TargetOptions::Check() const {
  Require(columns >= 2 && rows >= 2, "target",
          "columns and rows must be at least 2");
  Require(spacing_mm > 0 && std::isfinite(spacing_mm), "target",
          "spacing must be positive");
}

void CameraCalibrationOptions::Check() const {
  target.Check();
  Require(min_images >= 1, "calibration", "min images must be >= 1");
}

std::vector<Eigen::Vector3d> TargetPoints(const TargetOptions& t) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < t.rows; ++i)
    for (int j = 0; j < t.columns; ++j) {
      const double x = t.type == TargetType::kAsymmetricCircles
                           ? (2 * j + i % 2) * t.spacing_mm
                           : j * t.spacing_mm;
      points.emplace_back(x, i * t.spacing_mm, 0);
    }
  return points;
}

namespace {

bool FindTarget(const cv::Mat& gray, const TargetOptions& t,
                std::vector<cv::Point2f>* corners) {
  const cv::Size size(t.columns, t.rows);
  switch (t.type) {
    case TargetType::kChessboard: {
      if (!cv::findChessboardCorners(
              gray, size, *corners,
              cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
        return false;
      cv::cornerSubPix(
          gray, *corners, cv::Size(5, 5), cv::Size(-1, -1),
          cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50,
                           1e-3));
      return true;
    }
    case TargetType::kCircles:
      return cv::findCirclesGrid(gray, size, *corners,
                                 cv::CALIB_CB_SYMMETRIC_GRID);
    case TargetType::kAsymmetricCircles:
      return cv::findCirclesGrid(gray, size, *corners,
                                 cv::CALIB_CB_ASYMMETRIC_GRID);
  }
  return false;
}

std::vector<cv::Point3f> CvTargetPoints(const TargetOptions& target) {
  std::vector<cv::Point3f> object;
  for (const Eigen::Vector3d& p : TargetPoints(target))
    object.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                        0.f);
  return object;
}

// RMS distance between the detected points and the target projected at a pose.
double ReprojectionRms(const std::vector<cv::Point3f>& object,
                       const std::vector<cv::Point2f>& detected,
                       const cv::Mat& rvec, const cv::Mat& tvec,
                       const cv::Mat& k, const cv::Mat& dist) {
  std::vector<cv::Point2f> projected;
  cv::projectPoints(object, rvec, tvec, k, dist, projected);
  double sum = 0;
  for (std::size_t i = 0; i < projected.size(); ++i) {
    const cv::Point2f d = projected[i] - detected[i];
    sum += d.dot(d);
  }
  return std::sqrt(sum / projected.size());
}

}  // namespace

CameraCalibration CalibrateCamera(const std::vector<fs::path>& photos,
                                  const CameraCalibrationOptions& options) {
  options.Check();
  Require(!photos.empty(), "calibration", "no photos given");
  std::vector<cv::Mat> images(photos.size());
  std::vector<std::vector<cv::Point2f>> corners(photos.size());
  std::vector<char> found(photos.size(), 0);
  for (std::size_t i = 0; i < photos.size(); ++i) {
    try {
      images[i] = cv::imread(photos[i].string(), cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception&) {
    }
    Require(!images[i].empty(), photos[i].string(), "cannot read image");
    Require(images[i].size() == images[0].size(), photos[i].string(),
            "photo is " + std::to_string(images[i].cols) + "x" +
                std::to_string(images[i].rows) + ", the first is " +
                std::to_string(images[0].cols) + "x" +
                std::to_string(images[0].rows) +
                "; calibrate photos of one camera setting together");
  }
  ParallelFor(0, static_cast<long>(photos.size()), [&](long b, long e) {
    for (long i = b; i < e; ++i)
      found[i] = FindTarget(images[i], options.target, &corners[i]);
  });
  const std::vector<cv::Point3f> object = CvTargetPoints(options.target);
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < photos.size(); ++i)
    if (found[i]) {
      object_points.push_back(object);
      image_points.push_back(corners[i]);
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
  result.rms_px =
      cv::calibrateCamera(object_points, image_points, images[0].size(), k,
                          dist, rvecs, tvecs, flags);
  Camera& c = result.camera;
  c.width = images[0].cols;
  c.height = images[0].rows;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) c.K(r, col) = k.at<double>(r, col);
  for (int i = 0; i < 5 && i < dist.cols * dist.rows; ++i)
    c.distortion[i] = dist.at<double>(i);
  for (std::size_t i = 0; i < photos.size(); ++i)
    result.images.push_back({photos[i], found[i] != 0, 0.0});
  for (std::size_t u = 0; u < used.size(); ++u) {
    result.images[used[u]].rms_px =
        ReprojectionRms(object, image_points[u], rvecs[u], tvecs[u], k, dist);
  }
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
  try {
    fs["camera_matrix"] >> k;
    fs["distortion_coefficients"] >> dist;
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
  cv::Mat image;
  try {
    image = cv::imread(photo.string(), cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception&) {
  }
  Require(!image.empty(), photo.string(), "cannot read image");
  Require(
      image.cols == camera.width && image.rows == camera.height, photo.string(),
      "photo is " + std::to_string(image.cols) + "x" +
          std::to_string(image.rows) + " but the setup's camera is " +
          std::to_string(camera.width) + "x" + std::to_string(camera.height));
  std::vector<cv::Point2f> corners;
  Require(
      FindTarget(image, target, &corners), photo.string(),
      "target not found: check --target, --columns, --rows and that the whole "
      "target is sharp and in view");
  const std::vector<cv::Point3f> object = CvTargetPoints(target);
  const cv::Mat k = CvCameraMatrix(camera), dist = CvDistortion(camera);
  cv::Mat rvec, tvec;
  cv::solvePnP(object, corners, k, dist, rvec, tvec, false,
               cv::SOLVEPNP_ITERATIVE);
  cv::Mat rm;
  cv::Rodrigues(rvec, rm);
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = rm.at<double>(i, j);
  const Eigen::Vector3d t(tvec.at<double>(0), tvec.at<double>(1),
                          tvec.at<double>(2));
  SamplePoseResult result;
  result.rms_px = ReprojectionRms(object, corners, rvec, tvec, k, dist);
  result.normal = r.col(2);
  if (result.normal.dot(t) > 0)
    result.normal = -result.normal;  // toward the camera
  // The target's points lie on its top face; the base plane is below it.
  result.point = t - thickness_mm * result.normal;
  return result;
}

void MergeCameraIntoSetup(const fs::path& setup_path, const Camera& camera) {
  Setup setup = ReadSetup(setup_path);
  setup.camera = camera;
  WriteSetup(setup_path, setup);
}

}  // namespace mesoscan
