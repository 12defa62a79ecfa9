// The screen's pose from a chrome ball (thesis 2.2.2, after Francken,
// Hermans and Bekaert 2007): a mirror ball of known radius photographed at
// several places while the screen shows Gray codes of its columns and rows.
// Per place: the ball's outline by a RANSAC ellipse fit on sub-pixel edges,
// its centre from the cone of outline rays (unit rays on a circle: their
// plane's normal is the axis, its offset the cosine of the half-angle) and
// the radius; per ball pixel the screen pixel it sees and the reflected ray.
// The screen pose starts from a linear solve (each screen point lies on its
// reflected ray) and is refined by least squares over all of them.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "mesoscan/calibration/least_squares.h"
#include "mesoscan/calibration/screen_code.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct BallFitOptions {
  int ransac_iterations = 400;
  double inlier_px = 1.0;     // edge distance to the ellipse
  double min_radius_px = 12;  // smaller outlines are not the ball
  uint64_t seed = 1;
  void Check() const;
};

struct BallFit {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // ellipse centre
  Eigen::Vector2d axes_px = Eigen::Vector2d::Zero();    // semi-axes
  double angle_deg = 0;
  int edge_points = 0;
  int inliers = 0;
  Eigen::Vector3d centre_in_camera = Eigen::Vector3d::Zero();  // mm
};

// The ball in an 8-bit photo where it is brighter than its background (the
// brighter of a pattern and its complement). Throws InputError naming
// `where` when no outline is found.
BallFit FindBall(const Camera& camera, const Plane<uint8_t>& photo,
                 double radius_mm, const BallFitOptions& options,
                 const std::string& where);

struct BallCalibrationOptions {
  double radius_mm = 40;  // of the ball (an 80 mm chrome ball)
  BallFitOptions fit;
  ScreenCodeOptions code;
  int max_rays_per_ball = 3000;  // correspondences kept per place (evenly)
  double outline_margin_px = 2;  // pixels this near the outline are skipped
  LeastSquaresOptions solver;
  void Check() const;
};

// One place of the ball: the photos of ScreenCodePatterns() in order.
struct BallCapture {
  std::string name;
  std::vector<Plane<uint8_t>> photos;
};

struct BallPlaceResult {
  std::string name;
  BallFit fit;
  int rays = 0;       // correspondences used
  double rms_mm = 0;  // distance of the screen points from their rays
};

struct BallCalibration {
  Eigen::Isometry3d camera_from_screen = Eigen::Isometry3d::Identity();
  double rms_mm = 0;   // over all correspondences
  double rms_deg = 0;  // the same as angles seen from the ball
  std::vector<BallPlaceResult> places;
};

// Throws InputError for no ball, too few correspondences, photos of the
// wrong size or count.
BallCalibration CalibrateScreenWithBall(const Camera& camera,
                                        const Screen& screen,
                                        const std::vector<BallCapture>& places,
                                        const BallCalibrationOptions& options);

}  // namespace mesoscan
