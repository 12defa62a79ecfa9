// The screen's pose from photos of a planar mirror (thesis 2.2.1, 5.5.2):
// the screen shows a ChArUco board, the camera sees it reflected in a mirror
// that carries a second ChArUco board with other marker ids (the thesis
// separated two dotted patterns by two red markers; distinct ids make the
// separation automatic, and ChArUco corners survive partial views).
//
// Per photo, PnP gives the mirror T_CM and, from the reflected board with
// its x mirrored (the reflection is left-handed, so PnP is run on the
// mirrored board and the flip undone), the screen T_CS = H T_CS' F where
// H = T_CM M T_CM^-1 (eq. 2.15). All photos are then refined together by
// least squares on the reprojection of both boards. Without a board on the
// mirror, three or more mirror tilts determine the mirror planes from the
// virtual screens alone (each pair of reflections is a rotation about an
// axis perpendicular to both normals) and the same refinement follows.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <vector>

#include "mesoscan/calibration/least_squares.h"
#include "mesoscan/calibration/target.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

// The ChArUco board the screen shows, in screen pixels.
struct ScreenBoard {
  TargetOptions target;  // kCharuco; spacing_mm holds the square in pixels
  int origin_x_px = 0;   // screen pixel of the board's top-left corner
  int origin_y_px = 0;
};

struct ScreenBoardOptions {
  int columns = 16;  // squares
  int rows = 9;
  int first_marker_id = 500;  // the mirror's board uses ids from 0
  void Check() const;
};

// The largest board of square pixels that fits the screen with a margin of
// half a square, centred.
ScreenBoard MakeScreenBoard(const Screen& screen,
                            const ScreenBoardOptions& options = {});
// The full screen image: the board on white.
Plane<uint8_t> DrawScreenBoard(const Screen& screen, const ScreenBoard& board);
// The board's corners on the screen plane, mm in the screen frame.
std::vector<Eigen::Vector3d> ScreenBoardPoints(const Screen& screen,
                                               const ScreenBoard& board);

// The board fixed to the mirror by default: 9 x 4 squares of 14 mm, a strip
// along one edge of an A4-sized mirror.
TargetOptions DefaultMirrorTarget();

struct MirrorCalibrationOptions {
  bool mirror_target = true;  // false: a bare mirror, 3 or more photos
  TargetOptions target = DefaultMirrorTarget();  // ChArUco on the mirror
  // Reflecting plane behind the printed board: 0 for a front-surface mirror,
  // about t / 1.5 for a board on the glass of a back-silvered mirror of
  // thickness t (near normal incidence).
  double mirror_offset_mm = 0;
  int min_screen_points = 12;      // reflected corners needed per photo
  double min_tilt_spread_deg = 5;  // bare mirror: tilt axes must differ so
  LeastSquaresOptions solver;
  void Check() const;
};

struct MirrorPhotoResult {
  std::filesystem::path path;
  int mirror_points = 0;  // corners of the mirror's board found
  int screen_points = 0;  // reflected screen corners found
  Eigen::Vector3d mirror_normal = Eigen::Vector3d::UnitZ();  // refined plane
  double mirror_distance_mm = 0;  // n.x = distance on the reflecting plane
  // This photo alone (mirror board mode): its own T_CS.
  std::optional<Eigen::Isometry3d> camera_from_screen;
  double rms_px = 0;  // reprojection RMS of this photo in the joint solution
};

struct MirrorCalibration {
  Eigen::Isometry3d camera_from_screen = Eigen::Isometry3d::Identity();
  double rms_px = 0;  // over all corners of all photos
  // Largest difference between the joint pose and each single-photo pose
  // (mirror board mode) or each leave-one-out pose (bare mirror, 4+ photos).
  double spread_deg = 0;
  double spread_mm = 0;
  std::vector<MirrorPhotoResult> photos;
};

// The boards found in one photo.
struct MirrorObservation {
  std::optional<TargetDetection> mirror;  // mirror board mode only
  TargetDetection screen;                 // the reflected screen board
};

// Finds both boards in each photo; throws InputError naming the photo when
// one of them is missing or the photo is not the camera's size.
std::vector<MirrorObservation> DetectMirrorBoards(
    const Camera& camera, const ScreenBoard& board,
    const std::vector<Plane<uint8_t>>& photos,
    const std::vector<std::filesystem::path>& names,
    const MirrorCalibrationOptions& options);

// The screen pose from detected boards. Throws InputError for too few photos
// or a degenerate set of mirror tilts.
MirrorCalibration SolveScreenFromMirror(
    const Camera& camera, const Screen& screen, const ScreenBoard& board,
    const std::vector<MirrorObservation>& observations,
    const std::vector<std::filesystem::path>& names,
    const MirrorCalibrationOptions& options);

// DetectMirrorBoards, then SolveScreenFromMirror.
MirrorCalibration CalibrateScreenWithMirror(
    const Camera& camera, const Screen& screen, const ScreenBoard& board,
    const std::vector<Plane<uint8_t>>& photos,
    const std::vector<std::filesystem::path>& names,
    const MirrorCalibrationOptions& options);

}  // namespace mesoscan
