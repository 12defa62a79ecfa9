#include "mesoscan/evaluation/setup_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "mesoscan/io/image_io.h"

namespace mesoscan {

namespace {

constexpr int kPanel = 400, kHeight = 420, kWidth = 3 * kPanel;
const cv::Scalar kScreenColours[] = {
    {230, 120, 40}, {40, 140, 230}, {60, 170, 60}, {160, 60, 200}};

// Projection of camera-frame points onto two axes of a panel, to scale.
struct View2d {
  int a, b;  // camera axes shown along the panel's x and y
  double flip_b;
  double scale = 1;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  int offset = 0;
  cv::Point At(const Eigen::Vector3d& p) const {
    const double x = (p[a] - centre.x()) * scale;
    const double y = (flip_b * p[b] - centre.y()) * scale;
    return cv::Point(offset + kPanel / 2 + static_cast<int>(std::lround(x)),
                     kHeight / 2 + 10 + static_cast<int>(std::lround(y)));
  }
};

void Label(cv::Mat& img, const std::string& text, cv::Point at,
           double size = 0.45, cv::Scalar colour = {30, 30, 30}) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, size, colour, 1,
              cv::LINE_AA);
}

// Camera, screens (outlines) and the sample (a disc on its plane) seen along
// one camera axis.
void DrawScene(cv::Mat& img, const Setup& setup, View2d view,
               const std::string& title) {
  std::vector<Eigen::Vector3d> points = {Eigen::Vector3d::Zero(),
                                         setup.sample.point};
  for (const Screen& s : setup.screens)
    for (double fx : {0.0, 1.0})
      for (double fy : {0.0, 1.0})
        points.push_back(s.PointInCamera(fx * s.width_px, fy * s.height_px));
  Eigen::Vector2d lo(1e18, 1e18), hi(-1e18, -1e18);
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector2d q(p[view.a], view.flip_b * p[view.b]);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  view.centre = (lo + hi) / 2;
  view.scale = 0.8 * kPanel / std::max((hi - lo).maxCoeff(), 1e-9);
  Label(img, title, cv::Point(view.offset + 10, 22), 0.55);
  // Screens: their four edges.
  for (std::size_t k = 0; k < setup.screens.size(); ++k) {
    const Screen& s = setup.screens[k];
    const double w = s.width_px, h = s.height_px;
    const Eigen::Vector2d c[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
    for (int e = 0; e < 4; ++e)
      cv::line(img, view.At(s.PointInCamera(c[e].x(), c[e].y())),
               view.At(s.PointInCamera(c[(e + 1) % 4].x(), c[(e + 1) % 4].y())),
               kScreenColours[k % 4], 3, cv::LINE_AA);
    Label(img, s.name,
          view.At(s.PointInCamera(w / 2, h / 2)) + cv::Point(4, -6), 0.45,
          kScreenColours[k % 4]);
  }
  // The sample: a 40 mm disc on its plane, and its normal.
  const Eigen::Matrix3d camera_from_sample =
      setup.SampleFromCamera().transpose();
  std::vector<cv::Point> disc;
  for (int i = 0; i < 48; ++i) {
    const double t = 2 * M_PI * i / 48;
    disc.push_back(
        view.At(setup.sample.point +
                camera_from_sample *
                    Eigen::Vector3d(20 * std::cos(t), 20 * std::sin(t), 0)));
  }
  cv::polylines(img, disc, true, {90, 90, 90}, 2, cv::LINE_AA);
  cv::arrowedLine(img, view.At(setup.sample.point),
                  view.At(setup.sample.point + 60 * setup.sample.normal),
                  {90, 90, 90}, 1, cv::LINE_AA, 0, 0.2);
  Label(img, "sample", view.At(setup.sample.point) + cv::Point(6, 16));
  // Camera: a dot and its view direction to the sample.
  cv::circle(img, view.At(Eigen::Vector3d::Zero()), 6, {20, 20, 20}, -1,
             cv::LINE_AA);
  cv::line(img, view.At(Eigen::Vector3d::Zero()), view.At(setup.sample.point),
           {150, 150, 150}, 1, cv::LINE_AA);
  Label(img, "camera", view.At(Eigen::Vector3d::Zero()) + cv::Point(8, -8));
  // Scale bar: 100 mm.
  const int bar = static_cast<int>(std::lround(100 * view.scale));
  const cv::Point start(view.offset + 12, kHeight - 16);
  cv::line(img, start, start + cv::Point(bar, 0), {30, 30, 30}, 2);
  Label(img, "100 mm", start + cv::Point(bar + 6, 5), 0.4);
}

void DrawTiltMap(cv::Mat& img, const TiltReport& report, int offset) {
  double extent = 10;
  for (const TiltAtPoint& at : report.points)
    for (const TiltRegion& r : at.screens)
      extent = std::max(
          {extent, r.max.cwiseAbs().maxCoeff(), r.min.cwiseAbs().maxCoeff()});
  extent = std::min(90.0, std::ceil(extent / 10) * 10);
  const double scale = 0.42 * kPanel / extent;
  const cv::Point o(offset + kPanel / 2, kHeight / 2 + 10);
  auto at = [&](const Eigen::Vector2d& t) {
    // Tilt y ("up") drawn up.
    return o + cv::Point(static_cast<int>(std::lround(t.x() * scale)),
                         static_cast<int>(std::lround(-t.y() * scale)));
  };
  Label(img, "measurable tilts (deg), sample frame", cv::Point(offset + 10, 22),
        0.55);
  for (double g = -extent; g <= extent + 1e-9; g += 10) {
    const cv::Scalar grid = std::abs(g) < 1e-9 ? cv::Scalar(160, 160, 160)
                                               : cv::Scalar(225, 225, 225);
    cv::line(img, at({g, -extent}), at({g, extent}), grid, 1);
    cv::line(img, at({-extent, g}), at({extent, g}), grid, 1);
  }
  char text[32];
  std::snprintf(text, sizeof(text), "%+.0f", extent);
  Label(img, text, at({extent, 0}) + cv::Point(-30, 14), 0.4);
  Label(img, "tilt x", at({extent, 0}) + cv::Point(-44, -6), 0.4);
  Label(img, "tilt y", at({0, extent}) + cv::Point(6, 12), 0.4);
  for (std::size_t p = 0; p < report.points.size(); ++p)
    for (std::size_t k = 0; k < report.points[p].screens.size(); ++k) {
      std::vector<cv::Point> poly;
      for (const Eigen::Vector2d& t : report.points[p].screens[k].outline)
        poly.push_back(at(t));
      cv::polylines(img, poly, true, kScreenColours[k % 4], p == 0 ? 2 : 1,
                    cv::LINE_AA);
    }
  cv::drawMarker(img, at({0, 0}), {0, 0, 200}, cv::MARKER_CROSS, 14, 2);
  Label(img, "base plane", at({0, 0}) + cv::Point(8, 16), 0.4, {0, 0, 200});
  Label(img, "thick: image centre; thin: corners",
        cv::Point(offset + 10, kHeight - 12), 0.4);
}

}  // namespace

Plane<Eigen::Matrix<uint8_t, 3, 1>> MakeSetupFigure(const Setup& setup,
                                                    const TiltReport& report) {
  cv::Mat img(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  // Along the camera's y axis: its x to the right, z (toward the sample)
  // down.
  DrawScene(img, setup, View2d{0, 2, 1.0, 1, {}, 0},
            "along the camera's y axis (x, z)");
  // Along its x axis: z to the right, y down as the camera has it.
  DrawScene(img, setup, View2d{2, 1, 1.0, 1, {}, kPanel},
            "along the camera's x axis (z, y)");
  DrawTiltMap(img, report, 2 * kPanel);
  for (int k = 1; k < 3; ++k)
    cv::line(img, cv::Point(k * kPanel, 0), cv::Point(k * kPanel, kHeight),
             {200, 200, 200}, 1);
  Plane<Eigen::Matrix<uint8_t, 3, 1>> out(kWidth, kHeight);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const cv::Vec3b& bgr = img.at<cv::Vec3b>(y, x);
      out(x, y) = Eigen::Matrix<uint8_t, 3, 1>(bgr[2], bgr[1], bgr[0]);
    }
  return out;
}

void WriteSetupFigure(const std::filesystem::path& path, const Setup& setup,
                      const TiltReport& report) {
  const auto figure = MakeSetupFigure(setup, report);
  WriteRgb8(path, figure.width(), figure.height(),
            reinterpret_cast<const uint8_t*>(figure.data()));
}

}  // namespace mesoscan
