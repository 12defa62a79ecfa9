// The camera model as OpenCV matrices, for code that calls OpenCV (which the
// including target must link).
#pragma once

#include <opencv2/core.hpp>

#include "mesoscan/geometry/camera.h"

namespace mesoscan {

inline cv::Mat CvCameraMatrix(const Camera& c) {
  cv::Mat k(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) k.at<double>(r, col) = c.K(r, col);
  return k;
}

// k1, k2, p1, p2, k3 as a 1x5 row.
inline cv::Mat CvDistortion(const Camera& c) {
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(0, i) = c.distortion[i];
  return d;
}

}  // namespace mesoscan
