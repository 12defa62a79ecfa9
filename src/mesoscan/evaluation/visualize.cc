#include "mesoscan/evaluation/visualize.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "mesoscan/evaluation/metrics.h"
#include "mesoscan/io/image_io.h"

namespace mesoscan {

Rgb8 ErrorColour(double deg, double max_deg) {
  const double t = deg / max_deg;
  if (t > 1) return Rgb8(255, 255, 255);
  const double r = std::clamp(2 * t - 0.5, 0.0, 1.0),
               g = std::clamp(1.5 - std::abs(4 * t - 2) * 0.75, 0.0, 1.0),
               bl = std::clamp(1.2 - 2 * t, 0.0, 1.0);
  return Rgb8(static_cast<uint8_t>(255 * r), static_cast<uint8_t>(255 * g),
              static_cast<uint8_t>(255 * bl));
}

std::vector<uint8_t> ErrorMapRgb(const NormalMap& recovered,
                                 const NormalMap& truth, double max_deg) {
  std::vector<uint8_t> rgb(recovered.size() * 3, 0);
  for (std::size_t i = 0; i < recovered.size(); ++i) {
    const Eigen::Vector3f& a = recovered.data()[i];
    const Eigen::Vector3f& b = truth.data()[i];
    if (!HasNormal(a) || !HasNormal(b)) continue;
    const Rgb8 c = ErrorColour(AngleBetweenDeg(a, b), max_deg);
    for (int k = 0; k < 3; ++k) rgb[3 * i + k] = c[k];
  }
  return rgb;
}

namespace {

using Rgb = Rgb8;

// Nearest-neighbour resize of fn(x, y) (source w x h) into a panel.
template <typename F>
void Blit(int w, int h, F&& fn, int px, int py, int pw, int ph,
          Plane<Rgb>* out) {
  if (w == 0 || h == 0) return;
  const double s = std::min(double(pw) / w, double(ph) / h);
  const int ox = px + (pw - int(w * s)) / 2, oy = py + (ph - int(h * s)) / 2;
  for (int y = 0; y < int(h * s); ++y)
    for (int x = 0; x < int(w * s); ++x)
      (*out)(ox + x, oy + y) =
          fn(std::min(w - 1, int(x / s)), std::min(h - 1, int(y / s)));
}

}  // namespace

Plane<Rgb> MakeScanFigure(const ScanFigure& f) {
  constexpr int kPanel = 400, kLabel = 28, kCols = 3, kRows = 2;
  Plane<Rgb> out(kCols * kPanel, kRows * (kPanel + kLabel) + kLabel,
                 Rgb(40, 40, 40));
  auto grey = [](const Plane<uint8_t>& g) {
    return [&g](int x, int y) { return Rgb(g(x, y), g(x, y), g(x, y)); };
  };
  float lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < f.height.size(); ++i)
    if (std::isfinite(f.height.data()[i])) {
      lo = std::min(lo, f.height.data()[i]);
      hi = std::max(hi, f.height.data()[i]);
    }
  const std::string names[] = {
      "input (white frame)", "normals", "confidence",
      hi >= lo ? cv::format("height %.3f mm range", hi - lo) : "height",
      "relit"};
  for (int k = 0; k < 5; ++k) {
    const int px = (k % kCols) * kPanel,
              py = kLabel + (k / kCols) * (kPanel + kLabel) + kLabel;
    switch (k) {
      case 0:
        Blit(f.input.width(), f.input.height(), grey(f.input), px, py, kPanel,
             kPanel, &out);
        break;
      case 1:
        Blit(
            f.normals_in_sample.width(), f.normals_in_sample.height(),
            [&](int x, int y) {
              return NormalColour(f.normals_in_sample(x, y));
            },
            px, py, kPanel, kPanel, &out);
        break;
      case 2:
        Blit(f.confidence.width(), f.confidence.height(), grey(f.confidence),
             px, py, kPanel, kPanel, &out);
        break;
      case 3:
        Blit(
            f.height.width(), f.height.height(),
            [&](int x, int y) {
              const float v = f.height(x, y);
              if (!std::isfinite(v)) return Rgb(0, 0, 0);
              return RampColour(hi > lo ? (v - lo) / (hi - lo) : 0.5f);
            },
            px, py, kPanel, kPanel, &out);
        break;
      case 4:
        Blit(f.relit.width(), f.relit.height(), grey(f.relit), px, py, kPanel,
             kPanel, &out);
        break;
    }
  }
  // Labels with OpenCV's Hershey font, drawn on a BGR view of the buffer.
  cv::Mat view(out.height(), out.width(), CV_8UC3, out.data());
  cv::putText(view, f.title, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.6,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  for (int k = 0; k < 5; ++k)
    cv::putText(view, names[k],
                cv::Point((k % kCols) * kPanel + 8,
                          kLabel + (k / kCols) * (kPanel + kLabel) + 20),
                cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(230, 230, 230), 1,
                cv::LINE_AA);
  return out;
}

void WriteScanFigure(const std::filesystem::path& path,
                     const ScanFigure& figure) {
  const Plane<Rgb> page = MakeScanFigure(figure);
  WriteRgb8(path, page.width(), page.height(), page.data()->data());
}

}  // namespace mesoscan
