#include "mesoscan/recovery/pixel_mask.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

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

namespace {
constexpr double kDarkShare = 0.25;  // dark mean / lit mean, at most
constexpr double kDarkSigmas = 4;    // lit: this far above the dark mean
}  // namespace

double LitThreshold(PlaneView<const float> level) {
  // Otsu on a 1024-bin histogram between the lowest and highest level.
  float lo = INFINITY, hi = -INFINITY;
  for (int y = 0; y < level.height; ++y)
    for (int x = 0; x < level.width; ++x) {
      const float v = level(x, y);
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!(hi > lo)) return lo;
  constexpr int kBins = 1024;
  std::vector<double> hist(kBins, 0);
  const double scale = (kBins - 1) / double(hi - lo);
  double total = 0, sum = 0;
  for (int y = 0; y < level.height; ++y)
    for (int x = 0; x < level.width; ++x) {
      const float v = level(x, y);
      if (!std::isfinite(v)) continue;
      const int b = static_cast<int>((v - lo) * scale);
      hist[b] += 1;
      total += 1;
      sum += b;
    }
  double below = 0, below_sum = 0, best = -1;
  int best_bin = 0;
  for (int b = 0; b + 1 < kBins; ++b) {
    below += hist[b];
    below_sum += b * hist[b];
    if (below == 0 || below == total) continue;
    const double m0 = below_sum / below, m1 = (sum - below_sum) / (total - below);
    const double between = below * (total - below) * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      best_bin = b;
    }
  }
  // The two classes: a dark background exists when the lower one's mean is
  // a small share of the upper one's (above the lowest level); then a pixel
  // is lit kDarkSigmas robust deviations above the dark class's median (its
  // MAD: dim but lit pixels in that class, a lobe partly off a screen, do
  // not widen it), so that those stay. Otherwise every pixel is lit (a matte
  // or plastic sample, lit all over).
  double n0 = 0, s0 = 0, n1 = 0, s1 = 0;
  for (int b = 0; b < kBins; ++b) {
    (b <= best_bin ? n0 : n1) += hist[b];
    (b <= best_bin ? s0 : s1) += b * hist[b];
  }
  if (n0 == 0 || n1 == 0) return lo - 1;
  if (s0 / n0 > kDarkShare * (s1 / n1)) return lo - 1;
  auto quantile_bin = [&](double count) {
    double c = 0;
    for (int b = 0; b <= best_bin; ++b)
      if ((c += hist[b]) >= count) return b;
    return best_bin;
  };
  const int median = quantile_bin(0.5 * n0);
  std::vector<double> deviation(kBins, 0);
  for (int b = 0; b <= best_bin; ++b) deviation[std::abs(b - median)] += hist[b];
  double c = 0;
  int mad = 0;
  while (mad < kBins - 1 && (c += deviation[mad]) < 0.5 * n0) ++mad;
  const double t = std::min(median + std::max(1.0, kDarkSigmas * 1.4826 * mad),
                            best_bin + 0.5);
  return lo + (t + 0.5) / scale;
}

Plane<uint8_t> PixelMask(PlaneView<const float> level, MaskMode mode) {
  Plane<uint8_t> mask(level.width, level.height, 255);
  if (mode == MaskMode::kAll) return mask;
  const double threshold = LitThreshold(level);
  for (int y = 0; y < level.height; ++y)
    for (int x = 0; x < level.width; ++x)
      mask(x, y) = level(x, y) > threshold ? 255 : 0;
  if (mode == MaskMode::kLit) return mask;
  // The largest region, its holes filled, and of it the lit pixels.
  cv::Mat m(mask.height(), mask.width(), CV_8U, mask.data());
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(m.clone(), contours, cv::RETR_EXTERNAL,
                   cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return mask;
  const auto largest = std::max_element(
      contours.begin(), contours.end(), [](const auto& a, const auto& b) {
        return cv::contourArea(a) < cv::contourArea(b);
      });
  cv::Mat filled = cv::Mat::zeros(m.size(), CV_8U);
  cv::drawContours(filled, contours,
                   static_cast<int>(largest - contours.begin()), 255,
                   cv::FILLED);
  cv::bitwise_and(m, filled, m);
  return mask;
}

}  // namespace mesoscan
