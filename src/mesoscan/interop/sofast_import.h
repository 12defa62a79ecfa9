// Import of a SOFAST fringe measurement (Sandia's OpenCSP): its camera,
// display shape, camera-screen orientation, image calibration and optional
// facet definition become a mesoscan capture folder that `recover` processes
// with its defaults.
//
// Conventions. OpenCSP's screen frame has its origin at the screen centre
// and (x, y) = (fx - 1/2, fy - 1/2) times the screen size for screen
// fractions (fx, fy); light leaves toward +z. mesoscan's screen has virtual
// pixels of `pixel_pitch_mm` with pixel (0, 0) at fractions (0, 1), so that
// its frame (x along columns, y along rows, light toward -z) is right-handed:
// sx / width = fx, sy / height = 1 - fy. OpenCSP's fringes have phase
// 2 pi p fx along x and 2 pi p (1 - fy) along y (p periods per screen), so
// on mesoscan's screen both grow from origin 0 with sx and sy.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "mesoscan/geometry/setup.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct SofastFiles {
  std::filesystem::path measurement;  // MeasurementSofastFringe
  std::filesystem::path camera;       // Camera
  std::filesystem::path display;      // DisplayShape
  std::filesystem::path orientation;  // SpatialOrientation
  std::filesystem::path calibration;  // ImageCalibration
  std::filesystem::path facet;        // optional: facet definition (JSON)
};

struct SofastImportOptions {
  // The virtual screen's pixel size: positions are continuous, so this only
  // sets the pixel grid the periods and lobe widths are counted in.
  double pixel_pitch_mm = 1.0;
  // A measured display grid is resampled this many times finer onto
  // mesoscan's regular grid (bilinear there is within ~0.1 mm of OpenCSP's
  // piecewise-linear interpolation).
  int shape_refine = 4;
  // The lowest display value the fringes showed; negative: SOFAST's rule
  // (SofastMinDisplayValue with `min_response_slope`; the highest is 255).
  double value_min = -1;
  double min_response_slope = 0.4;
  bool fit_facet = true;  // with a facet file: its corners fix its pose
  void Check() const;     // throws InputError
};

struct SofastImport {
  std::string name;
  Setup setup;
  Model model;
  std::vector<Plane<uint16_t>> patterns;  // mesoscan's order
  Plane<uint16_t> black, white;
  // 255 where the optic is: above SOFAST's active-pixel level in the
  // largest such region, and inside the fitted facet outline if fitted.
  Plane<uint8_t> facet_mask;
  // The sample plane's frame: the facet's pose from its corners (or the
  // expected pose of an undefined mirror), metres in the facet frame mapped
  // to mm in the camera frame.
  Eigen::Isometry3d camera_from_facet = Eigen::Isometry3d::Identity();
  bool facet_fitted = false;
  std::vector<Eigen::Vector2d> corners_px;  // fitted facet corners
  double reprojection_px = 0;               // RMS of the corner fit
};

// Reads and checks every file. Throws InputError naming the file (and the
// HDF5 dataset) for a missing or non-HDF5 file, a missing dataset, a frame
// count that does not match the periods, images that do not match the
// camera, a response that is not monotonic, an unknown display model.
SofastImport ImportSofast(const SofastFiles& files,
                          const SofastImportOptions& options);

// Writes the capture folder: pattern_NNNN.png, black.png, white.png,
// mask.png (the optic), setup.json, model.xml, manifest.json and import.json
// (what was derived). Built beside `dir` and renamed
// into place; `dir` must not exist or be empty.
void WriteSofastCapture(const std::filesystem::path& dir,
                        const SofastImport& import);

// The rotation of an OpenCSP rotation vector (axis times angle, radians).
Eigen::Matrix3d RotationOfVector(const Eigen::Vector3d& r);

// OpenCSP's screen fractions of mesoscan's screen fractions (sx / width,
// sy / height), and back: the map is its own inverse.
inline Eigen::Vector2d SofastFractions(const Eigen::Vector2d& f) {
  return {f.x(), 1 - f.y()};
}

// SOFAST's display-value range rule on a calibration (values, camera
// values): with both axes normalised by their maxima, the display value
// after the last step whose slope is below `min_slope` (the first value
// when none is): below it the camera barely sees the display's steps.
double SofastMinDisplayValue(const std::vector<double>& values,
                             const std::vector<double>& camera,
                             double min_slope);

}  // namespace mesoscan
