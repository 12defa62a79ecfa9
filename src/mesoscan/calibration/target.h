// Planar calibration targets: chessboards, symmetric and asymmetric circle
// grids (the thesis's dotted pattern, 5.5.1) and ChArUco boards (OpenCV's
// aruco module), their points, their detection in photos, and their look
// (for rendering synthetic photos).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mesoscan/util/image.h"

namespace mesoscan {

enum class TargetType { kChessboard, kCircles, kAsymmetricCircles, kCharuco };
// "chessboard", "circles", "asymmetric-circles", "charuco"; throws InputError
// otherwise.
TargetType ParseTargetType(const std::string& name);
std::string TargetTypeName(TargetType type);  // ParseTargetType's names

struct TargetOptions {
  TargetType type = TargetType::kAsymmetricCircles;
  int columns = 4;         // points per row (OpenCV's pattern width): inner
                           // corners of a chessboard, circles of a grid;
                           // ChArUco: squares per row
  int rows = 11;           // points per column (ChArUco: squares per column)
  double spacing_mm = 20;  // chessboard square / circle spacing (OpenCV's
                           // square_size; asymmetric grids: half the distance
                           // between circles in a row); ChArUco: square side
  double marker_ratio = 0.75;  // ChArUco: marker side / square side
  int first_marker_id = 0;     // ChArUco: id of the board's first marker in
                               // DICT_5X5_1000 (distinct boards, distinct ids)
  void Check() const;          // throws InputError
};

// The target's points on its plane (z = 0, y down the board), in OpenCV's
// order; asymmetric grids: point (row i, column j) = ((2 j + i mod 2) s, i s);
// ChArUco: the inner chessboard corners, row by row.
std::vector<Eigen::Vector3d> TargetPoints(const TargetOptions& target);

// Points found in a photo: image[i] is TargetPoints()[index[i]]. ChArUco
// boards may be seen in part; the other targets are found whole or not at all.
struct TargetDetection {
  std::vector<Eigen::Vector2d> image;  // pixel coordinates in the photo
  std::vector<int> index;
};

struct DetectionOptions {
  bool mirrored = false;  // the target is seen in a mirror: detect in the
                          // left-right flipped photo (coordinates returned in
                          // the photo); only ChArUco is unambiguous then
  int min_points = 6;     // ChArUco: fewer corners found is "not found"
};

// Detects `target` in an 8-bit grey photo; nullopt when it is not found.
std::optional<TargetDetection> DetectTarget(const Plane<uint8_t>& photo,
                                            const TargetOptions& target,
                                            const DetectionOptions& options);

// The printed sheet on the target's plane, mm: ChArUco exactly the board,
// grids their points plus a margin of one spacing.
Eigen::AlignedBox2d TargetSheet(const TargetOptions& target);

// Reflectance (0 black, 1 white) of the printed target at (x, y) mm on its
// plane, white paper outside the marks (and outside the sheet).
std::function<double(double, double)> TargetReflectance(
    const TargetOptions& target);

// The target's sheet drawn at `pixels_per_mm`, for printing or showing on a
// screen.
Plane<uint8_t> DrawTarget(const TargetOptions& target, double pixels_per_mm);

}  // namespace mesoscan
