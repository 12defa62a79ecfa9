// Conversions and checks shared by the calibrations (which all call OpenCV):
// detections to OpenCV point lists, poses to and from rvec/tvec, reprojection
// RMS, photo-size checks with one-line messages.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

#include "mesoscan/calibration/target.h"
#include "mesoscan/geometry/camera.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

// The detected points and their target points (optionally transformed) as
// OpenCV wants them.
void ToCv(const TargetDetection& detection,
          const std::vector<Eigen::Vector3d>& points,
          std::vector<cv::Point3f>* object, std::vector<cv::Point2f>* image);

// A non-owning OpenCV header over an 8-bit plane (read-only use).
cv::Mat CvView(const Plane<uint8_t>& plane);

Eigen::Isometry3d PoseFromCv(const cv::Mat& rvec, const cv::Mat& tvec);

// camera_from_object by PnP (OpenCV's iterative solver) with the camera's
// distortion; `rms_px` gets the reprojection RMS when not null.
Eigen::Isometry3d SolvePnP(const Camera& camera,
                           const std::vector<cv::Point3f>& object,
                           const std::vector<cv::Point2f>& image,
                           double* rms_px);

// RMS distance between detected points and the object projected at a pose.
double ReprojectionRms(const std::vector<cv::Point3f>& object,
                       const std::vector<cv::Point2f>& detected,
                       const cv::Mat& rvec, const cv::Mat& tvec,
                       const cv::Mat& k, const cv::Mat& dist);

// Throws InputError naming `path` when `image` is not `first`'s size.
void RequireSameSize(const Plane<uint8_t>& image, const Plane<uint8_t>& first,
                     const std::filesystem::path& path,
                     const std::filesystem::path& first_path);

}  // namespace mesoscan
