#include "mesoscan/recovery/pixel_mask.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mesoscan/geometry/polygon.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

std::string MaskModeName(MaskMode mode) {
  switch (mode) {
    case MaskMode::kLit:
      return "lit";
    case MaskMode::kLargest:
      return "largest";
    case MaskMode::kAll:
      return "all";
  }
  return "";
}

MaskMode ParseMaskMode(const std::string& name) {
  for (MaskMode m : {MaskMode::kLit, MaskMode::kLargest, MaskMode::kAll})
    if (MaskModeName(m) == name) return m;
  throw InputError("--mask '" + name +
                   "': use lit, largest, all or a mask image (.png)");
}

double FrameNoise(PlaneView<const uint16_t> frame) {
  // A sample of neighbour differences, a few per row.
  std::vector<float> d;
  const int step = std::max(1, frame.width / 256);
  for (int y = 0; y < frame.height; ++y)
    for (int x = 0; x + 1 < frame.width; x += step)
      d.push_back(std::abs(float(frame(x + 1, y)) - float(frame(x, y))));
  if (d.empty()) return 0;
  auto mid = d.begin() + d.size() / 2;
  std::nth_element(d.begin(), mid, d.end());
  // The differences' median is their MAD (their own median is 0).
  return 1.4826 * *mid / std::sqrt(2.0);
}

Plane<uint8_t> PixelMask(PlaneView<const float> level, double noise,
                         MaskMode mode) {
  Plane<uint8_t> mask(level.width, level.height, 255);
  if (mode == MaskMode::kAll) return mask;
  const double threshold = std::max(1.0, kLitSigmas * std::sqrt(2.0) * noise);
  for (int y = 0; y < level.height; ++y)
    for (int x = 0; x < level.width; ++x)
      mask(x, y) = level(x, y) > threshold ? 255 : 0;
  if (mode == MaskMode::kLit) return mask;
  KeepLargestRegion(&mask);
  return mask;
}

Plane<uint8_t> PolygonMask(const std::vector<Eigen::Vector2d>& polygon,
                           int width, int height) {
  Plane<uint8_t> out(width, height, 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      out(x, y) = InsidePolygon(polygon, Eigen::Vector2d(x, y)) ? 255 : 0;
  return out;
}

void KeepLargestRegion(Plane<uint8_t>* mask) {
  // The largest outer contour, filled, and of it the pixels that were set.
  cv::Mat m(mask->height(), mask->width(), CV_8U, mask->data());
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(m.clone(), contours, cv::RETR_EXTERNAL,
                   cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return;
  const auto largest = std::max_element(
      contours.begin(), contours.end(), [](const auto& a, const auto& b) {
        return cv::contourArea(a) < cv::contourArea(b);
      });
  cv::Mat filled = cv::Mat::zeros(m.size(), CV_8U);
  cv::drawContours(filled, contours,
                   static_cast<int>(largest - contours.begin()), 255,
                   cv::FILLED);
  cv::bitwise_and(m, filled, m);
}

}  // namespace mesoscan
