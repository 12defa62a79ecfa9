#include "mesoscan/interop/sofast_import.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "mesoscan/illumination/model_io.h"
#include "mesoscan/interop/hdf5_file.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/io/json_file.h"
#include "mesoscan/recovery/pixel_mask.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kMm = 1000;         // OpenCSP's metres -> mm
constexpr double kMaxScreenM = 100;  // beyond any display: a unit mix-up

const char kMeasurement[] = "MeasurementSofastFringe/";
const char kCamera[] = "Camera/";
const char kDisplay[] = "DisplayShape/";
const char kOrientation[] = "SpatialOrientation/";
const char kCalibration[] = "ImageCalibration/";

Eigen::Vector3d Vector3Of(const Hdf5File& file, const std::string& dataset) {
  const std::vector<double> v = file.ReadDoubles(dataset);
  Require(v.size() == 3, file.Where(dataset), "must hold 3 numbers");
  for (double x : v)
    Require(std::isfinite(x), file.Where(dataset), "has a non-finite value");
  return {v[0], v[1], v[2]};
}

// A (2 or 3) x n dataset as n points (missing rows 0).
std::vector<Eigen::Vector3d> PointsOf(const Hdf5File& file,
                                      const std::string& dataset, int rows) {
  std::vector<std::size_t> dims;
  const std::vector<double> v = file.ReadDoubles(dataset, &dims);
  Require(dims.size() == 2 && dims[0] == static_cast<std::size_t>(rows) &&
              dims[1] >= 4,
          file.Where(dataset),
          "must be " + std::to_string(rows) + " x n (n >= 4)");
  std::vector<Eigen::Vector3d> out(dims[1], Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < dims[1]; ++i)
    for (int r = 0; r < rows; ++r) {
      out[i][r] = v[r * dims[1] + i];
      Require(std::isfinite(out[i][r]), file.Where(dataset),
              "has a non-finite value");
    }
  return out;
}

Camera ReadCamera(const fs::path& path) {
  const Hdf5File file(path);
  const std::string k = std::string(kCamera) + "intrinsic_mat";
  std::vector<std::size_t> dims;
  const std::vector<double> m = file.ReadDoubles(k, &dims);
  Require(dims == std::vector<std::size_t>{3, 3}, file.Where(k),
          "must be 3 x 3");
  Camera camera;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) camera.K(r, c) = m[r * 3 + c];
  // A down-sampled OpenCSP camera scales the whole matrix, [2][2] included:
  // the projection is the same with it set to 1.
  Require(camera.K(2, 2) > 0, file.Where(k), "[2][2] must be positive");
  camera.K(2, 2) = 1;
  const std::string d = std::string(kCamera) + "distortion_coef";
  const std::vector<double> distortion = file.ReadDoubles(d);
  Require(distortion.size() >= 4 && distortion.size() <= 5, file.Where(d),
          "must be k1 k2 p1 p2 [k3]");
  for (std::size_t i = 0; i < distortion.size(); ++i)
    camera.distortion[i] = distortion[i];
  const std::string s = std::string(kCamera) + "image_shape_xy";
  const std::vector<double> shape = file.ReadDoubles(s);
  Require(shape.size() == 2, file.Where(s), "must be width, height");
  for (double v : shape)  // casting a larger double to int is undefined
    Require(v >= 1 && v <= (1 << 30) && v == std::floor(v), file.Where(s),
            "must be width, height in whole pixels");
  camera.width = static_cast<int>(shape[0]);
  camera.height = static_cast<int>(shape[1]);
  return camera;
}

// The display: a rectangle of its size, or measured points of its shape at
// screen fractions (OpenCSP's screen frame, metres).
struct Display {
  std::string model;
  double width = 0, height = 0;  // metres (rectangular2D)
  std::vector<Eigen::Vector3d> fractions, points;
};

Display ReadDisplay(const fs::path& path) {
  const Hdf5File file(path);
  Display display;
  const std::string model = std::string(kDisplay) + "screen_model";
  display.model = file.ReadString(model);
  if (display.model == "rectangular2D") {
    display.width = file.ReadScalar(std::string(kDisplay) + "screen_x");
    display.height = file.ReadScalar(std::string(kDisplay) + "screen_y");
    Require(display.width > 0 && display.height > 0, file.Where(kDisplay),
            "screen_x and screen_y must be positive");
    return display;
  }
  Require(display.model == "distorted2D" || display.model == "distorted3D",
          file.Where(model),
          "unknown display model '" + display.model +
              "' (rectangular2D, distorted2D or distorted3D)");
  display.fractions =
      PointsOf(file, std::string(kDisplay) + "xy_screen_fraction", 2);
  const bool three = display.model == "distorted3D";
  const std::string coords = std::string(kDisplay) +
                             (three ? "xyz_screen_coords" : "xy_screen_coords");
  display.points = PointsOf(file, coords, three ? 3 : 2);
  Require(display.points.size() == display.fractions.size(), file.Where(coords),
          "has " + std::to_string(display.points.size()) +
              " points but xy_screen_fraction has " +
              std::to_string(display.fractions.size()));
  return display;
}

// Piecewise-linear interpolation over a Delaunay triangulation of scattered
// screen fractions, as OpenCSP's distorted models do; beyond the points'
// hull, the nearest triangle's plane.
class ScatteredInterpolant {
 public:
  ScatteredInterpolant(const std::vector<Eigen::Vector3d>& fractions,
                       const std::vector<Eigen::Vector3d>& values,
                       const std::string& where)
      : values_(values) {
    cv::Subdiv2D subdiv(cv::Rect2f(-1, -1, 3, 3));
    std::vector<cv::Point2f> points;
    for (const Eigen::Vector3d& f : fractions) {
      Require(f.x() > -0.5 && f.x() < 1.5 && f.y() > -0.5 && f.y() < 1.5, where,
              "screen fractions must lie near [0, 1]");
      points.emplace_back(static_cast<float>(f.x()), static_cast<float>(f.y()));
      fractions_.emplace_back(f.x(), f.y());
    }
    subdiv.insert(points);
    std::vector<cv::Vec6f> triangles;
    subdiv.getTriangleList(triangles);
    for (const cv::Vec6f& t : triangles) {
      std::array<int, 3> index;
      bool ok = true;
      for (int k = 0; k < 3 && ok; ++k) {
        index[k] = Nearest(Eigen::Vector2d(t[2 * k], t[2 * k + 1]));
        ok = (fractions_[index[k]] - Eigen::Vector2d(t[2 * k], t[2 * k + 1]))
                 .norm() < 1e-5;
      }
      if (ok) triangles_.push_back(index);
    }
    Require(!triangles_.empty(), where,
            "screen fractions form no triangle (collinear or repeated)");
  }

  Eigen::Vector3d At(const Eigen::Vector2d& f) const {
    double best = -std::numeric_limits<double>::infinity();
    Eigen::Vector3d out = Eigen::Vector3d::Zero();
    for (const auto& t : triangles_) {
      const Eigen::Vector2d a = fractions_[t[0]], b = fractions_[t[1]],
                            c = fractions_[t[2]];
      Eigen::Matrix2d m;
      m.col(0) = b - a;
      m.col(1) = c - a;
      if (std::abs(m.determinant()) < 1e-14) continue;
      const Eigen::Vector2d uv = m.inverse() * (f - a);
      const double w0 = 1 - uv.x() - uv.y();
      const double inside = std::min({w0, uv.x(), uv.y()});
      if (inside > best) {
        best = inside;
        out = w0 * values_[t[0]] + uv.x() * values_[t[1]] +
              uv.y() * values_[t[2]];
      }
    }
    return out;
  }

 private:
  int Nearest(const Eigen::Vector2d& p) const {
    int best = 0;
    for (int i = 1; i < static_cast<int>(fractions_.size()); ++i)
      if ((fractions_[i] - p).squaredNorm() <
          (fractions_[best] - p).squaredNorm())
        best = i;
    return best;
  }
  std::vector<Eigen::Vector2d> fractions_;
  std::vector<Eigen::Vector3d> values_;
  std::vector<std::array<int, 3>> triangles_;
};

// The largest lit region's outline as four corners (image pixels; edges
// between lit and unlit pixels), in contour order: a quadrilateral from the
// contour, each side refitted to the edge points near it, robustly (edge
// points of a ragged corner or a hole do not pull it).
constexpr double kSideMarginPx = 10;  // edge points this near a side count
constexpr double kInlierPx = 2;       // ... and this near its line fit it
std::optional<std::vector<Eigen::Vector2d>> FitQuadrilateral(
    const Plane<uint8_t>& mask) {
  cv::Mat m(mask.height(), mask.width(), CV_8U,
            const_cast<uint8_t*>(mask.data()));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(m.clone(), contours, cv::RETR_EXTERNAL,
                   cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return std::nullopt;
  const std::vector<cv::Point>& contour = *std::max_element(
      contours.begin(), contours.end(), [](const auto& a, const auto& b) {
        return cv::contourArea(a) < cv::contourArea(b);
      });
  const double perimeter = cv::arcLength(contour, true);
  std::vector<cv::Point> quad;
  for (double share = 0.01; share < 0.2 && quad.size() != 4; share *= 1.25)
    cv::approxPolyDP(contour, quad, share * perimeter, true);
  if (quad.size() != 4 || !cv::isContourConvex(quad)) return std::nullopt;
  // The edge points: midpoints between each lit pixel and a 4-neighbour
  // that is not (OpenCSP's edge points).
  std::vector<Eigen::Vector2d> edges;
  const int w = mask.width(), h = mask.height();
  auto lit_at = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < w && y < h && mask(x, y) != 0;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!lit_at(x, y)) continue;
      if (!lit_at(x - 1, y)) edges.emplace_back(x - 0.5, y);
      if (!lit_at(x + 1, y)) edges.emplace_back(x + 0.5, y);
      if (!lit_at(x, y - 1)) edges.emplace_back(x, y - 0.5);
      if (!lit_at(x, y + 1)) edges.emplace_back(x, y + 0.5);
    }
  // Each side: the line through the most edge points within 2 px of it
  // (over all pairs of the points near the side), then least squares on
  // those points.
  std::array<Eigen::Vector3d, 4> lines;  // a x + b y = c, (a, b) unit
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d a(quad[k].x, quad[k].y);
    const Eigen::Vector2d b(quad[(k + 1) % 4].x, quad[(k + 1) % 4].y);
    const double length = (b - a).norm();
    const Eigen::Vector2d axis = (b - a) / length;
    const Eigen::Vector2d across(-axis.y(), axis.x());
    std::vector<Eigen::Vector2d> near;
    for (const Eigen::Vector2d& e : edges) {
      const double along = (e - a).dot(axis);
      if (along > -kSideMarginPx && along < length + kSideMarginPx &&
          std::abs((e - a).dot(across)) < kSideMarginPx)
        near.push_back(e);
    }
    if (near.size() < 16) return std::nullopt;
    std::size_t best_count = 0;
    Eigen::Vector2d best_n(0, 0);
    double best_c = 0;
    for (std::size_t i = 0; i < near.size(); ++i)
      for (std::size_t j = i + 1; j < near.size(); ++j) {
        const Eigen::Vector2d d = near[j] - near[i];
        if (d.norm() < 1e-9) continue;
        const Eigen::Vector2d nrm = Eigen::Vector2d(-d.y(), d.x()).normalized();
        const double c = nrm.dot(near[i]);
        std::size_t count = 0;
        for (const Eigen::Vector2d& e : near)
          count += std::abs(nrm.dot(e) - c) < kInlierPx;
        if (count > best_count) {
          best_count = count;
          best_n = nrm;
          best_c = c;
        }
      }
    std::vector<cv::Point2f> inliers;
    for (const Eigen::Vector2d& e : near)
      if (std::abs(best_n.dot(e) - best_c) < kInlierPx)
        inliers.emplace_back(static_cast<float>(e.x()),
                             static_cast<float>(e.y()));
    cv::Vec4f line;
    cv::fitLine(inliers, line, cv::DIST_L2, 0, 0.01, 0.01);
    const Eigen::Vector2d normal(-line[1], line[0]);
    lines[k] = Eigen::Vector3d(normal.x(), normal.y(),
                               normal.dot(Eigen::Vector2d(line[2], line[3])));
  }
  std::vector<Eigen::Vector2d> corners;
  for (int k = 0; k < 4; ++k) {
    // Corner k joins the side before it and the side after it.
    const Eigen::Vector3d& a = lines[(k + 3) % 4];
    const Eigen::Vector3d& b = lines[k];
    Eigen::Matrix2d m2;
    m2 << a.x(), a.y(), b.x(), b.y();
    if (std::abs(m2.determinant()) < 1e-9) return std::nullopt;
    corners.push_back(m2.inverse() * Eigen::Vector2d(a.z(), b.z()));
  }
  return corners;
}

// Point along `ray` (unit, from the camera) whose distance to `screen` is
// `distance`, the far root (OpenCSP's expected optic position).
std::optional<Eigen::Vector3d> AtDistanceFrom(const Eigen::Vector3d& ray,
                                              const Eigen::Vector3d& screen,
                                              double distance) {
  const double b = ray.dot(screen);
  const double disc = b * b - screen.squaredNorm() + distance * distance;
  if (disc < 0) return std::nullopt;
  const double t = b + std::sqrt(disc);
  if (t <= 0) return std::nullopt;
  return t * ray;
}

bool InsideConvex(const std::vector<Eigen::Vector2d>& poly,
                  const Eigen::Vector2d& p) {
  int sign = 0;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Eigen::Vector2d a = poly[k], b = poly[(k + 1) % poly.size()];
    const double cross =
        (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
    const int s = cross > 0 ? 1 : (cross < 0 ? -1 : 0);
    if (s == 0) continue;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return true;
}

// SOFAST's active-pixel level on white - black: halfway from the valley
// between the histogram's dark and lit peaks to the lit peak (100 bins).
// Pixels a facet's edge cuts fall below it, so the outline is the facet's.
double OutlineThreshold(const Plane<float>& level) {
  constexpr int kBins = 100;
  const auto [lo_it, hi_it] =
      std::minmax_element(level.data(), level.data() + level.size());
  const double lo = *lo_it, hi = *hi_it;
  if (!(hi > lo)) return lo;
  std::vector<double> hist(kBins, 0);
  for (std::size_t i = 0; i < level.size(); ++i)
    hist[std::min(kBins - 1, static_cast<int>((level.data()[i] - lo) /
                                              (hi - lo) * kBins))] += 1;
  // Otsu's split of the histogram separates the dark and the lit peak.
  double total = 0, sum = 0;
  for (int b = 0; b < kBins; ++b) {
    total += hist[b];
    sum += b * hist[b];
  }
  double below = 0, below_sum = 0, best = -1;
  int s = 1;
  for (int b = 0; b + 1 < kBins; ++b) {
    below += hist[b];
    below_sum += b * hist[b];
    if (below == 0 || below == total) continue;
    const double m0 = below_sum / below;
    const double m1 = (sum - below_sum) / (total - below);
    const double between = below * (total - below) * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      s = b + 1;
    }
  }
  const int dark = static_cast<int>(
      std::max_element(hist.begin(), hist.begin() + s) - hist.begin());
  const int lit = static_cast<int>(
      std::max_element(hist.begin() + s, hist.end()) - hist.begin());
  const int valley = static_cast<int>(
      std::min_element(hist.begin() + dark, hist.begin() + lit + 1) -
      hist.begin());
  const double bin = (hi - lo) / kBins;
  const double low_edge = lo + (valley + 1) * bin, peak = lo + lit * bin;
  return low_edge + 0.5 * (peak - low_edge);
}

Plane<uint16_t> Frame(const std::vector<uint8_t>& images, int width, int height,
                      int frames, int k) {
  Plane<uint16_t> out(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      out(x, y) = static_cast<uint16_t>(
          257 * images[(static_cast<std::size_t>(y) * width + x) * frames + k]);
  return out;
}

}  // namespace

Eigen::Matrix3d RotationOfVector(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
}

void SofastImportOptions::Check() const {
  const std::string w = "import sofast";
  Require(std::isfinite(pixel_pitch_mm) && pixel_pitch_mm > 0, w,
          "--pixel-mm must be positive");
  Require(shape_refine >= 1 && shape_refine <= 16, w,
          "--shape-refine must be 1 to 16");
  Require(value_min < 255, w, "--value-min must be below 255");
  Require(min_response_slope > 0 && min_response_slope < 10, w,
          "the response slope threshold must be in (0, 10)");
}

double SofastMinDisplayValue(const std::vector<double>& values,
                             const std::vector<double>& camera,
                             double min_slope) {
  MESO_CHECK(values.size() == camera.size() && values.size() >= 2);
  const double vmax = *std::max_element(values.begin(), values.end());
  const double cmax = *std::max_element(camera.begin(), camera.end());
  std::size_t index = 0;
  for (std::size_t i = 0; i + 1 < values.size(); ++i) {
    const double slope = ((camera[i + 1] - camera[i]) / cmax) /
                         ((values[i + 1] - values[i]) / vmax);
    if (slope < min_slope) index = i + 1;
  }
  return values[index];
}

SofastImport ImportSofast(const SofastFiles& files,
                          const SofastImportOptions& options) {
  options.Check();
  SofastImport out;
  Setup& setup = out.setup;
  setup.camera = ReadCamera(files.camera);

  // Measurement: frames, periods, distance.
  const Hdf5File meas(files.measurement);
  const std::string prefix = kMeasurement;
  out.name = meas.Has(prefix + "name") ? meas.ReadString(prefix + "name")
                                       : std::string("sofast");
  const std::vector<double> periods_x =
      meas.ReadDoubles(prefix + "fringe_periods_x");
  const std::vector<double> periods_y =
      meas.ReadDoubles(prefix + "fringe_periods_y");
  for (const auto* p : {&periods_x, &periods_y})
    Require(!p->empty() && p->size() <= 16,
            meas.Where(prefix + "fringe_periods_x/y"),
            "needs 1 to 16 periods per axis");
  std::vector<std::size_t> dims;
  const std::string fringe = prefix + "fringe_images";
  const std::vector<uint8_t> images = meas.ReadBytes(fringe, &dims);
  Require(dims.size() == 3, meas.Where(fringe),
          "must be rows x columns x frames");
  const int height = static_cast<int>(dims[0]),
            width = static_cast<int>(dims[1]);
  const int frames = static_cast<int>(dims[2]);
  constexpr int kSteps = 4;  // SOFAST shows four shifts of pi / 2
  const int needed =
      kSteps * static_cast<int>(periods_x.size() + periods_y.size());
  Require(frames == needed, meas.Where(fringe),
          "has " + std::to_string(frames) + " frames but " +
              std::to_string(periods_y.size()) + " y + " +
              std::to_string(periods_x.size()) + " x periods x 4 shifts need " +
              std::to_string(needed));
  Require(width == setup.camera.width && height == setup.camera.height,
          meas.Where(fringe),
          "images are " + std::to_string(width) + "x" + std::to_string(height) +
              " but the camera (" + files.camera.string() + ") is " +
              std::to_string(setup.camera.width) + "x" +
              std::to_string(setup.camera.height));
  const std::string mask = prefix + "mask_images";
  std::vector<std::size_t> mask_dims;
  const std::vector<uint8_t> masks = meas.ReadBytes(mask, &mask_dims);
  Require(mask_dims.size() == 3 && mask_dims[0] == dims[0] &&
              mask_dims[1] == dims[1] && mask_dims[2] == 2,
          meas.Where(mask),
          "must be " + std::to_string(height) + " x " + std::to_string(width) +
              " x 2 (a black and a white frame) like the fringe images");
  const double distance = meas.ReadScalar(prefix + "dist_optic_screen") * kMm;
  Require(distance > 0, meas.Where(prefix + "dist_optic_screen"),
          "must be positive");
  const Eigen::Vector3d measure_point =
      meas.Has(prefix + "v_measure_point_facet")
          ? Vector3Of(meas, prefix + "v_measure_point_facet")
          : Eigen::Vector3d::Zero();

  // Photos in mesoscan's order: x periods, then y (SOFAST shows y first).
  const int ny = static_cast<int>(periods_y.size());
  for (int a = 0; a < 2; ++a) {
    const int first = a == 0 ? ny * kSteps : 0;
    const int count = static_cast<int>((a == 0 ? periods_x : periods_y).size());
    for (int k = 0; k < count * kSteps; ++k)
      out.patterns.push_back(Frame(images, width, height, frames, first + k));
  }
  out.black = Frame(masks, width, height, 2, 0);
  out.white = Frame(masks, width, height, 2, 1);

  // Response and the range the fringes spanned.
  const Hdf5File cal(files.calibration);
  const std::string values_name = std::string(kCalibration) + "display_values";
  const std::string camera_name = std::string(kCalibration) + "camera_values";
  setup.response.values = cal.ReadDoubles(values_name);
  setup.response.light = cal.ReadDoubles(camera_name);
  Require(setup.response.values.size() == setup.response.light.size(),
          cal.Where(camera_name),
          "has " + std::to_string(setup.response.light.size()) +
              " entries but display_values has " +
              std::to_string(setup.response.values.size()));
  setup.response.Check(cal.Where(camera_name));
  const double value_min =
      options.value_min >= 0
          ? options.value_min
          : SofastMinDisplayValue(setup.response.values, setup.response.light,
                                  options.min_response_slope);

  // The screen: virtual pixels, its pose, its measured shape.
  const Display display = ReadDisplay(files.display);
  double w_m = display.width, h_m = display.height;
  if (display.model != "rectangular2D") {
    // The frame's scale: the size the measured points span per fraction.
    Eigen::MatrixXd a(display.fractions.size(), 3);
    Eigen::VectorXd bx(display.fractions.size()), by(display.fractions.size());
    for (std::size_t i = 0; i < display.fractions.size(); ++i) {
      a.row(i) << display.fractions[i].x(), display.fractions[i].y(), 1;
      bx[i] = display.points[i].x();
      by[i] = display.points[i].y();
    }
    w_m = a.colPivHouseholderQr().solve(bx)[0];
    h_m = a.colPivHouseholderQr().solve(by)[1];
    Require(w_m > 0 && h_m > 0, files.display.string(),
            "measured screen points do not grow with the screen fractions");
  }
  Require(w_m < kMaxScreenM && h_m < kMaxScreenM, files.display.string(),
          "a screen larger than " + std::to_string(int(kMaxScreenM)) +
              " m (or not a number)");
  Screen screen;
  screen.name = "sofast";
  screen.width_px = std::max(
      2, static_cast<int>(std::lround(w_m * kMm / options.pixel_pitch_mm)));
  screen.height_px = std::max(
      2, static_cast<int>(std::lround(h_m * kMm / options.pixel_pitch_mm)));
  screen.pixel_pitch_mm = {w_m * kMm / screen.width_px,
                           h_m * kMm / screen.height_px};
  const double w_mm = w_m * kMm, h_mm = h_m * kMm;
  // mesoscan screen point -> OpenCSP screen point: (x - W/2, H/2 - y, -z).
  Eigen::Isometry3d sofast_from_screen = Eigen::Isometry3d::Identity();
  sofast_from_screen.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  sofast_from_screen.translation() = Eigen::Vector3d(-w_mm / 2, h_mm / 2, 0);
  const Hdf5File ori(files.orientation);
  const Eigen::Matrix3d screen_from_camera_rotation = RotationOfVector(
      Vector3Of(ori, std::string(kOrientation) + "r_cam_screen"));
  const Eigen::Vector3d screen_origin =
      Vector3Of(ori, std::string(kOrientation) + "v_cam_screen_cam") * kMm;
  Eigen::Isometry3d camera_from_sofast = Eigen::Isometry3d::Identity();
  camera_from_sofast.linear() = screen_from_camera_rotation.transpose();
  camera_from_sofast.translation() = screen_origin;
  screen.camera_from_screen = camera_from_sofast * sofast_from_screen;
  if (display.model != "rectangular2D") {
    const ScatteredInterpolant interpolant(display.fractions, display.points,
                                           files.display.string());
    const int m = options.shape_refine;
    // Nodes every 1 / (10 m) of the screen, at least as fine as the points.
    const int cells =
        std::max(2, static_cast<int>(
                        std::ceil(std::sqrt(double(display.points.size())))) -
                        1) *
        m;
    screen.shape.nx = screen.shape.ny = cells + 1;
    const Eigen::Isometry3d screen_from_sofast = sofast_from_screen.inverse();
    for (int j = 0; j <= cells; ++j)
      for (int i = 0; i <= cells; ++i) {
        const Eigen::Vector2d f = SofastFractions(
            Eigen::Vector2d(double(i) / cells, double(j) / cells));
        screen.shape.points.push_back(screen_from_sofast *
                                      (interpolant.At(f) * kMm));
      }
  }
  setup.screens = {screen};

  // The model: what SOFAST showed.
  Model& model = out.model;
  model.type = ModelType::kPhaseShift;
  model.phase.periods = periods_x;
  model.phase.periods_y = periods_y;
  model.phase.steps = kSteps;
  model.phase.gamma = 1;
  model.phase.cycles = true;
  // OpenCSP's decoded x is fx and its decoded y is 1 - fy: on mesoscan's
  // screen both phases grow from origin 0 (the defaults).
  model.phase.value_min = value_min;
  model.phase.value_max = 255;
  model.name = "SOFAST_fringes";
  model.Check(files.measurement.string());

  // The sample plane: the expected pose of the optic (the lit region's
  // centroid at dist_optic_screen from the screen origin, facing the
  // bisector of camera and screen), refined by the facet's corners.
  Plane<float> level(width, height);
  for (std::size_t i = 0; i < level.size(); ++i)
    level.data()[i] = float(out.white.data()[i]) - out.black.data()[i];
  // The optic's outline: SOFAST's level, the largest region.
  const double outline_level = OutlineThreshold(level);
  Plane<uint8_t> lit(width, height, 0);
  for (std::size_t i = 0; i < level.size(); ++i)
    lit.data()[i] = level.data()[i] > outline_level ? 255 : 0;
  KeepLargestRegion(&lit);
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double lit_count = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (lit(x, y)) {
        centroid += Eigen::Vector2d(x, y);
        lit_count += 1;
      }
  Require(lit_count >= 16, meas.Where(mask),
          "the white frame lights no region of the image");
  centroid /= lit_count;
  const std::optional<Eigen::Vector3d> expected =
      AtDistanceFrom(setup.camera.PixelRay(centroid.x(), centroid.y()),
                     screen_origin, distance);
  Require(expected.has_value(), meas.Where(prefix + "dist_optic_screen"),
          "no point along the lit region's ray lies that far from the screen");
  const Eigen::Vector3d normal =
      ((-*expected).normalized() + (screen_origin - *expected).normalized())
          .normalized();
  Eigen::Matrix3d rotation;  // camera_from_facet: x along the camera's x
  rotation.col(2) = normal;
  rotation.col(0) =
      (Eigen::Vector3d::UnitX() - normal.x() * normal).normalized();
  rotation.col(1) = normal.cross(rotation.col(0));
  out.camera_from_facet.linear() = rotation;
  out.camera_from_facet.translation() = *expected;
  Eigen::Vector3d facet_point = Eigen::Vector3d::Zero();  // facet frame, mm

  if (!files.facet.empty() && options.fit_facet) {
    const std::string where = files.facet.string();
    const json j = ReadJsonFile(files.facet);
    std::vector<Eigen::Vector3d> corners;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    try {
      const json& c = j.at("v_facet_corners");
      const std::size_t n = c.at("x").size();
      Require(n >= 4 && c.at("y").size() == n && c.at("z").size() == n, where,
              "v_facet_corners needs x, y, z lists of 4 or more corners");
      for (std::size_t i = 0; i < n; ++i)
        corners.emplace_back(c["x"][i].get<double>(), c["y"][i].get<double>(),
                             c["z"][i].get<double>());
      if (j.contains("v_centroid_facet"))
        centre = Eigen::Vector3d(j["v_centroid_facet"]["x"][0].get<double>(),
                                 j["v_centroid_facet"]["y"][0].get<double>(),
                                 j["v_centroid_facet"]["z"][0].get<double>());
    } catch (const json::exception& e) {
      throw InputError(where + ": missing or wrong field (" + e.what() + ")");
    }
    Require(corners.size() == 4, where,
            "the corner fit needs a facet of 4 corners (this one has " +
                std::to_string(corners.size()) + ")");
    // Expected corners in the image, matched to the lit outline's.
    out.camera_from_facet.translation() = *expected - rotation * centre * kMm;
    const std::optional<std::vector<Eigen::Vector2d>> found =
        FitQuadrilateral(lit);
    Require(found.has_value(), meas.Where(mask),
            "the lit region is not a quadrilateral, so the facet's corners "
            "cannot be found (import without --facet for an undefined mirror)");
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    std::vector<bool> taken(4, false);
    for (const Eigen::Vector3d& c : corners) {
      const Eigen::Vector2d p =
          setup.camera.Project(out.camera_from_facet * (c * kMm));
      int best = -1;
      for (int k = 0; k < 4; ++k)
        if (!taken[k] && (best < 0 || ((*found)[k] - p).norm() <
                                          ((*found)[best] - p).norm()))
          best = k;
      taken[best] = true;
      object.emplace_back(c.x() * kMm, c.y() * kMm, c.z() * kMm);
      image.emplace_back((*found)[best].x(), (*found)[best].y());
      out.corners_px.push_back((*found)[best]);
    }
    cv::Mat k_cv(3, 3, CV_64F), d_cv(1, 5, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) k_cv.at<double>(r, c) = setup.camera.K(r, c);
    for (int i = 0; i < 5; ++i)
      d_cv.at<double>(0, i) = setup.camera.distortion[i];
    cv::Mat rvec, tvec;
    {
      const Eigen::AngleAxisd aa(out.camera_from_facet.linear());
      const Eigen::Vector3d r0 = aa.angle() * aa.axis();
      const Eigen::Vector3d t0 = out.camera_from_facet.translation();
      rvec = (cv::Mat_<double>(3, 1) << r0.x(), r0.y(), r0.z());
      tvec = (cv::Mat_<double>(3, 1) << t0.x(), t0.y(), t0.z());
    }
    Require(cv::solvePnP(object, image, k_cv, d_cv, rvec, tvec, true,
                         cv::SOLVEPNP_ITERATIVE),
            where, "the corner fit (PnP) failed");
    cv::Mat r_cv;
    cv::Rodrigues(rvec, r_cv);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) rotation(r, c) = r_cv.at<double>(r, c);
    Eigen::Vector3d t(tvec.at<double>(0), tvec.at<double>(1),
                      tvec.at<double>(2));
    // The measured distance fixes the range, as SOFAST does: scale the
    // facet's position so that its measure point lies `distance` from the
    // screen origin.
    const Eigen::Vector3d m = rotation * measure_point * kMm;
    const double a2 = t.squaredNorm(), b = t.dot(m - screen_origin);
    const double c2 = (m - screen_origin).squaredNorm() - distance * distance;
    const double disc = b * b - a2 * c2;
    Require(disc >= 0, where,
            "no facet position along the fitted one meets dist_optic_screen");
    t *= (-b + std::sqrt(disc)) / a2;
    out.camera_from_facet.linear() = rotation;
    out.camera_from_facet.translation() = t;
    double sum = 0;
    for (std::size_t i = 0; i < object.size(); ++i) {
      const Eigen::Vector2d p = setup.camera.Project(
          out.camera_from_facet *
          Eigen::Vector3d(object[i].x, object[i].y, object[i].z));
      sum += (p - Eigen::Vector2d(image[i].x, image[i].y)).squaredNorm();
    }
    out.reprojection_px = std::sqrt(sum / object.size());
    out.facet_fitted = true;
    facet_point = measure_point * kMm;
    out.facet_mask = Plane<uint8_t>(width, height, 0);
    std::vector<Eigen::Vector2d> outline = *found;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        out.facet_mask(x, y) =
            lit(x, y) && InsideConvex(outline, Eigen::Vector2d(x, y)) ? 255 : 0;
  }
  if (!out.facet_fitted)
    out.facet_mask = lit.Clone();  // SOFAST's active pixels
  Eigen::Vector3d n = out.camera_from_facet.linear().col(2);
  const Eigen::Vector3d p = out.camera_from_facet * facet_point;
  if (n.dot(p) > 0) n = -n;  // toward the camera
  setup.sample.point = p;
  setup.sample.normal = n.normalized();
  setup.Check(files.measurement.string());
  return out;
}

void WriteSofastCapture(const fs::path& dir, const SofastImport& import) {
  Require(!fs::exists(dir) || (fs::is_directory(dir) && fs::is_empty(dir)),
          dir.string(), "exists and is not an empty folder");
  WriteFolderAtomically(dir, [&](const fs::path& temp) {
    CaptureManifest manifest;
    manifest.kind = "patterns";
    manifest.setup = temp / "setup.json";
    manifest.model = temp / "model.xml";
    WriteSetup(manifest.setup, import.setup);
    WriteModel(manifest.model, import.model);
    auto eight = [](const Plane<uint16_t>& image) {
      Plane<uint8_t> out(image.width(), image.height());
      for (std::size_t i = 0; i < image.size(); ++i)
        out.data()[i] = static_cast<uint8_t>(image.data()[i] / 257);
      return out;
    };
    for (std::size_t k = 0; k < import.patterns.size(); ++k) {
      char name[40];
      std::snprintf(name, sizeof(name), "pattern_%04zu.png", k);
      WriteGray8(temp / name, eight(import.patterns[k]));
      manifest.images.push_back(temp / name);
    }
    manifest.black = temp / "black.png";
    manifest.white = temp / "white.png";
    WriteGray8(manifest.black, eight(import.black));
    WriteGray8(manifest.white, eight(import.white));
    if (!import.facet_mask.empty()) {
      manifest.mask = temp / "mask.png";
      WriteGray8(manifest.mask, import.facet_mask);
    }
    WriteCaptureManifest(temp, manifest);
    json report;
    report["source"] = "OpenCSP SOFAST fringe measurement";
    report["name"] = import.name;
    report["value_range"] = {import.model.phase.value_min,
                             import.model.phase.value_max};
    report["facet_fitted"] = import.facet_fitted;
    json pose = json::array();
    for (int r = 0; r < 4; ++r) {
      json row = json::array();
      for (int c = 0; c < 4; ++c)
        row.push_back(import.camera_from_facet.matrix()(r, c));
      pose.push_back(row);
    }
    report["camera_from_facet_mm"] = pose;
    if (import.facet_fitted) {
      json corners = json::array();
      for (const Eigen::Vector2d& c : import.corners_px)
        corners.push_back({c.x(), c.y()});
      report["facet_corners_px"] = corners;
      report["corner_reprojection_rms_px"] = import.reprojection_px;
    }
    WriteTextFile(temp / "import.json", report.dump(2) + "\n");
  });
}

}  // namespace mesoscan
