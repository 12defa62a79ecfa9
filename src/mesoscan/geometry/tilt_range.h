// The surface tilts a setup can measure: at a point of the base plane, a
// mirror-like surface sends a screen's light into the camera only when its
// normal is the half vector of the directions to the camera and to a point of
// that screen. Each screen's outline thus maps to a region of normals; a
// normal outside every region gets no highlight (a black pixel).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mesoscan/geometry/setup.h"

namespace mesoscan {

// A normal as tilts in the sample frame (x along u, y along v "up"):
// degrees of atan2(n_x, n_z) and atan2(n_y, n_z); the base plane is (0, 0).
Eigen::Vector2d TiltOfNormal(const Eigen::Vector3d& n_in_sample);
Eigen::Vector3d NormalOfTilt(const Eigen::Vector2d& tilt_deg);

struct TiltRangeOptions {
  int edge_samples = 64;     // points per screen edge of each outline
  double near_edge_deg = 3;  // a base plane closer to an outline's edge than
                             // this is near the edge (tilts of its relief
                             // toward that edge get no highlight)
  void Check() const;        // throws InputError
};

// The measurable tilts at one point of the base plane.
struct TiltRegion {
  std::string screen;
  std::vector<Eigen::Vector2d> outline;  // tilts (deg) along the screen's edge
  Eigen::Vector2d min = Eigen::Vector2d::Zero(), max = Eigen::Vector2d::Zero();
  // Signed distance (deg) from the base plane's (0, 0) to the outline:
  // positive inside, negative outside.
  double base_margin_deg = 0;
};
struct TiltAtPoint {
  std::string where;  // "centre", "top-left", ...: the image point it sees
  Eigen::Vector3d point_in_camera = Eigen::Vector3d::Zero();
  std::vector<TiltRegion> screens;
  double base_margin_deg = 0;  // the best screen's
  Eigen::Vector2d base_tilt_at_centre = Eigen::Vector2d::Zero();
};
struct TiltReport {
  std::vector<TiltAtPoint> points;  // the image centre, then its 4 corners
  std::vector<std::string> warnings;
};

// Points where the rays through the image centre and corners meet the base
// plane. Throws InputError naming `where` when the base plane is not in view
// of all of them (behind the camera or parallel to a ray), or behind a screen.
TiltReport MeasurableTilts(const Setup& setup, const TiltRangeOptions& options,
                           const std::string& where = "setup");

// Whether tilt (deg) lies inside the region's outline.
bool InsideTiltRegion(const TiltRegion& region, const Eigen::Vector2d& tilt);

// Whether a surface normal (sample frame) at `point_in_camera` on the base
// plane reflects the camera's view of it onto a screen: the test the report's
// outlines draw.
bool ReflectsAScreen(const Setup& setup, const Eigen::Vector3d& point_in_camera,
                     const Eigen::Vector3d& n_in_sample);

// The report's ranges as lines for the terminal (not its warnings).
std::string FormatTiltReport(const TiltReport& report);

}  // namespace mesoscan
