#include "mesoscan/calibration/target.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "mesoscan/calibration/cv_helpers.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

constexpr int kDictionarySize = 1000;  // DICT_5X5_1000

int CharucoMarkers(const TargetOptions& t) {
  return (t.columns * t.rows) / 2;  // white squares carry the markers
}

cv::Ptr<cv::aruco::CharucoBoard> MakeCharucoBoard(const TargetOptions& t) {
  const cv::Ptr<cv::aruco::Dictionary> dictionary =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_5X5_1000);
  cv::Ptr<cv::aruco::CharucoBoard> board = cv::aruco::CharucoBoard::create(
      t.columns, t.rows, static_cast<float>(t.spacing_mm),
      static_cast<float>(t.spacing_mm * t.marker_ratio), dictionary);
  std::vector<int> ids(board->ids.size());
  std::iota(ids.begin(), ids.end(), t.first_marker_id);
  board->setIds(ids);
  return board;
}

std::optional<TargetDetection> DetectGrid(const cv::Mat& gray,
                                          const TargetOptions& t) {
  const cv::Size size(t.columns, t.rows);
  std::vector<cv::Point2f> corners;
  bool found = false;
  switch (t.type) {
    case TargetType::kChessboard:
      found = cv::findChessboardCorners(
          gray, size, corners,
          cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
      if (found)
        cv::cornerSubPix(
            gray, corners, cv::Size(5, 5), cv::Size(-1, -1),
            cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT,
                             50, 1e-3));
      break;
    case TargetType::kCircles:
      found =
          cv::findCirclesGrid(gray, size, corners, cv::CALIB_CB_SYMMETRIC_GRID);
      break;
    case TargetType::kAsymmetricCircles:
      found = cv::findCirclesGrid(gray, size, corners,
                                  cv::CALIB_CB_ASYMMETRIC_GRID);
      break;
    case TargetType::kCharuco:
      MESO_CHECK(false);
  }
  if (!found) return std::nullopt;
  TargetDetection d;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    d.image.emplace_back(corners[i].x, corners[i].y);
    d.index.push_back(static_cast<int>(i));
  }
  return d;
}

std::optional<TargetDetection> DetectCharuco(const cv::Mat& gray,
                                             const TargetOptions& t,
                                             int min_points) {
  const cv::Ptr<cv::aruco::CharucoBoard> board = MakeCharucoBoard(t);
  std::vector<int> all_ids, ids;
  std::vector<std::vector<cv::Point2f>> all_corners, corners;
  cv::aruco::detectMarkers(gray, board->dictionary, all_corners, all_ids);
  // Markers of other boards (the screen's, the mirror's) are not ours.
  const int last = t.first_marker_id + CharucoMarkers(t);
  for (std::size_t i = 0; i < all_ids.size(); ++i)
    if (all_ids[i] >= t.first_marker_id && all_ids[i] < last) {
      ids.push_back(all_ids[i]);
      corners.push_back(all_corners[i]);
    }
  if (ids.size() < 2) return std::nullopt;
  std::vector<cv::Point2f> points;
  std::vector<int> point_ids;
  cv::aruco::interpolateCornersCharuco(corners, ids, gray, board, points,
                                       point_ids);
  if (static_cast<int>(points.size()) < min_points) return std::nullopt;
  // OpenCV 4.6 returns interpolated corners half a pixel off (measured on
  // boards drawn by OpenCV itself: +0.497 px in x and y); a corner search
  // sized to the squares in the photo removes it.
  double side = 0;
  for (const auto& c : corners)
    side += (cv::norm(c[0] - c[1]) + cv::norm(c[1] - c[2])) / 2;
  const double square_px = side / corners.size() / t.marker_ratio;
  // The window stays inside the gap between the corner and the markers.
  const int half =
      std::clamp(static_cast<int>(square_px * (1 - t.marker_ratio) / 2), 2, 10);
  cv::cornerSubPix(
      gray, points, cv::Size(half, half), cv::Size(-1, -1),
      cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50,
                       1e-4));
  TargetDetection d;
  for (std::size_t i = 0; i < points.size(); ++i) {
    d.image.emplace_back(points[i].x, points[i].y);
    d.index.push_back(point_ids[i]);
  }
  return d;
}

// The ChArUco board as OpenCV lays it out, exactly: square (i, j) is black
// when i + j is even; white squares carry markers row by row, a black border
// cell around the dictionary's bits (1 = white).
std::function<double(double, double)> CharucoReflectance(
    const TargetOptions& t) {
  const cv::Ptr<cv::aruco::Dictionary> dictionary =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_5X5_1000);
  const int bits = dictionary->markerSize;
  auto marker_bits = std::make_shared<std::vector<cv::Mat>>();
  for (int m = 0; m < CharucoMarkers(t); ++m)
    marker_bits->push_back(cv::aruco::Dictionary::getBitsFromByteList(
        dictionary->bytesList.rowRange(t.first_marker_id + m,
                                       t.first_marker_id + m + 1),
        bits));
  const double s = t.spacing_mm, side = t.marker_ratio * s;
  const int columns = t.columns, rows = t.rows;
  return [marker_bits, bits, s, side, columns, rows](double x, double y) {
    if (x < 0 || y < 0 || x >= columns * s || y >= rows * s) return 1.0;
    const int i = static_cast<int>(x / s), j = static_cast<int>(y / s);
    if ((i + j) % 2 == 0) return 0.0;
    // White squares before this one: floor(columns / 2) in even rows,
    // ceil(columns / 2) in odd rows.
    const int index = (j / 2) * columns + (j % 2) * (columns / 2) + i / 2;
    const double u = x - i * s - (s - side) / 2, v = y - j * s - (s - side) / 2;
    if (u < 0 || v < 0 || u >= side || v >= side) return 1.0;
    const double cell = side / (bits + 2);
    const int cu = static_cast<int>(u / cell), cv = static_cast<int>(v / cell);
    if (cu == 0 || cv == 0 || cu > bits || cv > bits) return 0.0;
    return (*marker_bits)[index].at<uint8_t>(cv - 1, cu - 1) ? 1.0 : 0.0;
  };
}

}  // namespace

std::string TargetTypeName(TargetType type) {
  switch (type) {
    case TargetType::kChessboard:
      return "chessboard";
    case TargetType::kCircles:
      return "circles";
    case TargetType::kAsymmetricCircles:
      return "asymmetric-circles";
    case TargetType::kCharuco:
      return "charuco";
  }
  MESO_CHECK(false);
  return "";
}

TargetType ParseTargetType(const std::string& name) {
  if (name == "chessboard") return TargetType::kChessboard;
  if (name == "circles") return TargetType::kCircles;
  if (name == "asymmetric-circles") return TargetType::kAsymmetricCircles;
  if (name == "charuco") return TargetType::kCharuco;
  throw InputError("--target '" + name +
                   "': use chessboard, circles, asymmetric-circles or charuco");
}

void TargetOptions::Check() const {
  Require(columns >= 2 && rows >= 2, "target",
          "columns and rows must be at least 2");
  Require(spacing_mm > 0 && std::isfinite(spacing_mm), "target",
          "spacing must be positive");
  if (type == TargetType::kCharuco) {
    Require(columns >= 3 && rows >= 3, "target",
            "a ChArUco board needs at least 3 x 3 squares");
    Require(marker_ratio > 0.3 && marker_ratio < 0.95, "target",
            "marker ratio must be in (0.3, 0.95)");
    Require(first_marker_id >= 0 &&
                first_marker_id + CharucoMarkers(*this) <= kDictionarySize,
            "target",
            "marker ids must fit in DICT_5X5_1000 (first id + markers <= "
            "1000)");
  }
}

std::vector<Eigen::Vector3d> TargetPoints(const TargetOptions& t) {
  std::vector<Eigen::Vector3d> points;
  if (t.type == TargetType::kCharuco) {
    for (int i = 1; i < t.rows; ++i)
      for (int j = 1; j < t.columns; ++j)
        points.emplace_back(j * t.spacing_mm, i * t.spacing_mm, 0);
    return points;
  }
  for (int i = 0; i < t.rows; ++i)
    for (int j = 0; j < t.columns; ++j) {
      const double x = t.type == TargetType::kAsymmetricCircles
                           ? (2 * j + i % 2) * t.spacing_mm
                           : j * t.spacing_mm;
      points.emplace_back(x, i * t.spacing_mm, 0);
    }
  return points;
}

std::optional<TargetDetection> DetectTarget(const Plane<uint8_t>& photo,
                                            const TargetOptions& target,
                                            const DetectionOptions& options) {
  target.Check();
  cv::Mat gray = CvView(photo);
  if (options.mirrored) {
    cv::Mat flipped;
    cv::flip(gray, flipped, 1);
    gray = flipped;
  }
  std::optional<TargetDetection> d =
      target.type == TargetType::kCharuco
          ? DetectCharuco(gray, target, options.min_points)
          : DetectGrid(gray, target);
  if (d && options.mirrored)
    for (Eigen::Vector2d& p : d->image) p.x() = photo.width() - 1 - p.x();
  return d;
}

Eigen::AlignedBox2d TargetSheet(const TargetOptions& t) {
  const double s = t.spacing_mm;
  if (t.type == TargetType::kCharuco)
    return {Eigen::Vector2d(0, 0), Eigen::Vector2d(t.columns * s, t.rows * s)};
  const double width =
      (t.type == TargetType::kAsymmetricCircles ? 2 * t.columns : t.columns) *
      s;
  return {Eigen::Vector2d(-s, -s), Eigen::Vector2d(width, t.rows * s)};
}

Plane<uint8_t> DrawTarget(const TargetOptions& t, double pixels_per_mm) {
  t.Check();
  Require(pixels_per_mm > 0, "target", "pixels per mm must be positive");
  const auto reflectance = TargetReflectance(t);
  const Eigen::AlignedBox2d sheet = TargetSheet(t);
  const Eigen::Vector2d size = sheet.sizes() * pixels_per_mm;
  const int w = static_cast<int>(std::lround(size.x())),
            h = static_cast<int>(std::lround(size.y()));
  Plane<uint8_t> out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      out(x, y) = reflectance((x + 0.5) / pixels_per_mm + sheet.min().x(),
                              (y + 0.5) / pixels_per_mm + sheet.min().y()) > 0.5
                      ? 255
                      : 0;
  return out;
}

std::function<double(double, double)> TargetReflectance(
    const TargetOptions& t) {
  t.Check();
  if (t.type == TargetType::kCharuco) return CharucoReflectance(t);
  const double s = t.spacing_mm;
  const std::vector<Eigen::Vector3d> points = TargetPoints(t);
  const Eigen::AlignedBox2d sheet = TargetSheet(t);
  return [t, points, s, sheet](double x, double y) {
    if (!sheet.contains(Eigen::Vector2d(x, y))) return 1.0;
    if (t.type == TargetType::kChessboard) {
      if (x >= t.columns * s || y >= t.rows * s) return 1.0;
      const long i = static_cast<long>(std::floor(x / s)),
                 j = static_cast<long>(std::floor(y / s));
      return ((i + j) & 1) ? 1.0 : 0.0;
    }
    const double radius =
        (t.type == TargetType::kAsymmetricCircles ? 0.35 : 0.3) * s;
    for (const Eigen::Vector3d& p : points)
      if ((p.x() - x) * (p.x() - x) + (p.y() - y) * (p.y() - y) <
          radius * radius)
        return 0.0;
    return 1.0;
  };
}

}  // namespace mesoscan
