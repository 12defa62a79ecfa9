#include "mesoscan/geometry/tilt_range.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "mesoscan/geometry/polygon.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

namespace {

constexpr double kDeg = 180.0 / M_PI;

// Distance from p to segment ab.
double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t =
      ab.squaredNorm() > 0
          ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0)
          : 0.0;
  return (a + t * ab - p).norm();
}

// The sample-frame normal that reflects the camera (at the origin) at `p`
// toward `target`.
Eigen::Vector3d HalfVector(const Eigen::Matrix3d& sample_from_camera,
                           const Eigen::Vector3d& p,
                           const Eigen::Vector3d& target) {
  const Eigen::Vector3d h = (-p).normalized() + (target - p).normalized();
  return sample_from_camera * h.normalized();
}

}  // namespace

Eigen::Vector2d TiltOfNormal(const Eigen::Vector3d& n) {
  return {std::atan2(n.x(), n.z()) * kDeg, std::atan2(n.y(), n.z()) * kDeg};
}

Eigen::Vector3d NormalOfTilt(const Eigen::Vector2d& tilt_deg) {
  return Eigen::Vector3d(std::tan(tilt_deg.x() / kDeg),
                         std::tan(tilt_deg.y() / kDeg), 1)
      .normalized();
}

void TiltRangeOptions::Check() const {
  Require(edge_samples >= 2 && edge_samples <= 100000, "tilt range",
          "edge samples must be in [2, 100000]");
  Require(near_edge_deg >= 0 && std::isfinite(near_edge_deg), "tilt range",
          "near-edge angle must be >= 0");
}

bool InsideTiltRegion(const TiltRegion& region, const Eigen::Vector2d& tilt) {
  return InsidePolygon(region.outline, tilt);
}

bool ReflectsAScreen(const Setup& setup, const Eigen::Vector3d& p,
                     const Eigen::Vector3d& n_in_sample) {
  const Eigen::Vector3d n =
      setup.SampleFromCamera().transpose() * n_in_sample.normalized();
  const Eigen::Vector3d v = p.normalized();  // camera -> point
  const Eigen::Vector3d r = v - 2 * v.dot(n) * n;
  return setup.TraceToScreens(p, r).has_value();
}

TiltReport MeasurableTilts(const Setup& setup, const TiltRangeOptions& options,
                           const std::string& where) {
  options.Check();
  setup.Check(where);
  const Eigen::Matrix3d sample_from_camera = setup.SampleFromCamera();
  const double w = setup.camera.width - 1, h = setup.camera.height - 1;
  const struct {
    const char* name;
    double u, v;
  } image_points[] = {{"centre", w / 2, h / 2},
                      {"top-left", 0, 0},
                      {"top-right", w, 0},
                      {"bottom-left", 0, h},
                      {"bottom-right", w, h}};
  TiltReport report;
  for (const auto& ip : image_points) {
    const Eigen::Vector3d ray = setup.camera.PixelRay(ip.u, ip.v);
    const std::optional<double> t = setup.RayToSample(ray);
    Require(t.has_value(), where,
            std::string("the camera's ") + ip.name +
                " ray does not meet the sample plane: tilt the sample or the "
                "camera less");
    TiltAtPoint at;
    at.where = ip.name;
    at.point_in_camera = *t * ray;
    const Eigen::Vector3d& p = at.point_in_camera;
    at.base_margin_deg = -std::numeric_limits<double>::infinity();
    for (const Screen& screen : setup.screens) {
      // The sample must face the screen's lit side.
      Require((p - screen.PointInCamera(screen.width_px / 2.0,
                                        screen.height_px / 2.0))
                      .dot(screen.EmitDirection()) > 0,
              where,
              "the sample (" + std::string(ip.name) + ") is behind screen '" +
                  screen.name + "'");
      TiltRegion region;
      region.screen = screen.name;
      const int n = options.edge_samples;
      const double sw = screen.width_px, sh = screen.height_px;
      // Clockwise around the screen: top, right, bottom, left edges.
      for (int e = 0; e < 4; ++e)
        for (int k = 0; k < n; ++k) {
          const double f = static_cast<double>(k) / n;
          const Eigen::Vector2d s = e == 0   ? Eigen::Vector2d(f * sw, 0)
                                    : e == 1 ? Eigen::Vector2d(sw, f * sh)
                                    : e == 2 ? Eigen::Vector2d((1 - f) * sw, sh)
                                             : Eigen::Vector2d(0, (1 - f) * sh);
          region.outline.push_back(TiltOfNormal(HalfVector(
              sample_from_camera, p, screen.PointInCamera(s.x(), s.y()))));
        }
      region.min = region.max = region.outline[0];
      double margin = std::numeric_limits<double>::infinity();
      const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
      for (std::size_t i = 0; i < region.outline.size(); ++i) {
        region.min = region.min.cwiseMin(region.outline[i]);
        region.max = region.max.cwiseMax(region.outline[i]);
        margin = std::min(
            margin,
            SegmentDistance(zero, region.outline[i],
                            region.outline[(i + 1) % region.outline.size()]));
      }
      region.base_margin_deg =
          InsidePolygon(region.outline, zero) ? margin : -margin;
      at.base_margin_deg = std::max(at.base_margin_deg, region.base_margin_deg);
      at.screens.push_back(std::move(region));
    }
    // The tilt that would centre the base plane's reflection on the best
    // screen: its outline's centre.
    const TiltRegion* best = &at.screens[0];
    for (const TiltRegion& r : at.screens)
      if (r.base_margin_deg > best->base_margin_deg) best = &r;
    at.base_tilt_at_centre = (best->min + best->max) / 2;
    report.points.push_back(std::move(at));
  }
  const TiltAtPoint& centre = report.points[0];
  char line[400];
  if (centre.base_margin_deg < 0) {
    std::snprintf(line, sizeof(line),
                  "the base plane at the sample's centre reflects no screen "
                  "(%.1f deg outside the nearest one's range): flat parts "
                  "stay black; a base plane tilted by about %.0f deg toward "
                  "x and %.0f deg toward y would reflect that screen's middle",
                  -centre.base_margin_deg, centre.base_tilt_at_centre.x(),
                  centre.base_tilt_at_centre.y());
    report.warnings.push_back(line);
  } else if (centre.base_margin_deg < options.near_edge_deg) {
    std::snprintf(line, sizeof(line),
                  "the base plane at the sample's centre is %.1f deg inside "
                  "a screen's range, near its edge: relief tilted toward that "
                  "edge gets no highlight",
                  centre.base_margin_deg);
    report.warnings.push_back(line);
  }
  int corners_out = 0;
  for (std::size_t i = 1; i < report.points.size(); ++i)
    corners_out += report.points[i].base_margin_deg < 0;
  if (centre.base_margin_deg >= 0 && corners_out > 0) {
    std::snprintf(line, sizeof(line),
                  "the base plane reflects no screen at %d of the image's 4 "
                  "corners: flat parts there stay black",
                  corners_out);
    report.warnings.push_back(line);
  }
  return report;
}

std::string FormatTiltReport(const TiltReport& report) {
  std::string out =
      "measurable surface tilts (deg about the base plane; x: toward the "
      "image's right, y: up; base plane = 0, 0):\n";
  char line[300];
  for (const TiltAtPoint& at : report.points) {
    for (const TiltRegion& r : at.screens) {
      std::snprintf(line, sizeof(line),
                    "  %-12s screen %-8s x %6.1f .. %6.1f   y %6.1f .. %6.1f"
                    "   base plane %s by %.1f\n",
                    at.where.c_str(), r.screen.c_str(), r.min.x(), r.max.x(),
                    r.min.y(), r.max.y(),
                    r.base_margin_deg >= 0 ? "inside" : "outside",
                    std::abs(r.base_margin_deg));
      out += line;
    }
  }
  return out;
}

}  // namespace mesoscan
