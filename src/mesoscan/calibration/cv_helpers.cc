#include "mesoscan/calibration/cv_helpers.h"

#include <cmath>
#include <opencv2/calib3d.hpp>

#include "mesoscan/geometry/camera_cv.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

void ToCv(const TargetDetection& d, const std::vector<Eigen::Vector3d>& points,
          std::vector<cv::Point3f>* object, std::vector<cv::Point2f>* image) {
  object->clear();
  image->clear();
  for (std::size_t i = 0; i < d.index.size(); ++i) {
    const Eigen::Vector3d& p = points[d.index[i]];
    object->emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                         static_cast<float>(p.z()));
    image->emplace_back(static_cast<float>(d.image[i].x()),
                        static_cast<float>(d.image[i].y()));
  }
}

cv::Mat CvView(const Plane<uint8_t>& p) {
  return cv::Mat(p.height(), p.width(), CV_8U, const_cast<uint8_t*>(p.data()));
}

Eigen::Isometry3d PoseFromCv(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat rm;
  cv::Rodrigues(rvec, rm);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) pose.linear()(i, j) = rm.at<double>(i, j);
    pose.translation()(i) = tvec.at<double>(i);
  }
  return pose;
}

Eigen::Isometry3d SolvePnP(const Camera& camera,
                           const std::vector<cv::Point3f>& object,
                           const std::vector<cv::Point2f>& image,
                           double* rms_px) {
  const cv::Mat k = CvCameraMatrix(camera), dist = CvDistortion(camera);
  cv::Mat rvec, tvec;
  cv::solvePnP(object, image, k, dist, rvec, tvec, false,
               cv::SOLVEPNP_ITERATIVE);
  if (rms_px) *rms_px = ReprojectionRms(object, image, rvec, tvec, k, dist);
  return PoseFromCv(rvec, tvec);
}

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

void RequireSameSize(const Plane<uint8_t>& image, const Plane<uint8_t>& first,
                     const std::filesystem::path& path,
                     const std::filesystem::path& first_path) {
  Require(image.width() == first.width() && image.height() == first.height(),
          path.string(),
          "photo is " + std::to_string(image.width()) + "x" +
              std::to_string(image.height()) + ", " + first_path.string() +
              " is " + std::to_string(first.width()) + "x" +
              std::to_string(first.height()) +
              "; use photos of one camera setting together");
}

}  // namespace mesoscan
