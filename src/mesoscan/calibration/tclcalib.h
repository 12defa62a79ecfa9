// Reading (and, for tests and round trips, writing) the result file of
// tclcalib (thesis fig. 5.4), which wraps Heikkila's four-step calibration:
// 26 numbers, NDX NDY Sx Sy Asp f Cx Cy, k1 k2 p1 p2 (sensor millimetres),
// 8 inverse-distortion terms, Tx Ty Tz, Rx Ry Rz.
//
// The thesis's eq. 5.1 and 5.2 as printed are wrong (docs/calibration.md):
//  - eq. 5.1 multiplies f by Sx/NDX (mm per pixel); the focal length in
//    pixels divides by it: fx = f Asp NDX / Sx, fy = f NDY / Sy;
//  - eq. 5.2 is not a rotation (its (1,2) and (2,3) entries are wrong); the
//    model's rotation is R = Rz(Rz) Ry(Ry) Rx(Rx), x_in_camera = R x + T;
//  - Rx, Ry, Rz are in degrees although fig. 5.4 labels them [rad].
// The distortion is in millimetres on the sensor; in OpenCV's normalised
// model it becomes k1 f^2, k2 f^4, p1 f, p2 f.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>

#include "mesoscan/geometry/camera.h"

namespace mesoscan {

struct TclcalibOptions {
  bool angles_in_degrees = true;  // fig. 5.4's values (-170.9) are degrees
};

struct TclcalibCalibration {
  Camera camera;
  // The pose of the target of the photo the file belongs to.
  Eigen::Isometry3d camera_from_target = Eigen::Isometry3d::Identity();
};

// Accepts the numbers one per line, each optionally followed by a '#'
// comment and optionally preceded by a listing's "NN |". Throws InputError
// naming `path` for a missing file, too few or non-numeric values, or
// impossible sizes.
TclcalibCalibration ReadTclcalib(const std::filesystem::path& path,
                                 const TclcalibOptions& options = {});

// The inverse, for a camera of square pixels of `pixel_mm` (Sx = NDX
// pixel_mm); writes zeros for the inverse-distortion terms.
void WriteTclcalib(const std::filesystem::path& path,
                   const TclcalibCalibration& calibration, double pixel_mm);

// R = Rz(rz) Ry(ry) Rx(rx), angles in radians (Heikkila's convention).
Eigen::Matrix3d HeikkilaRotation(double rx, double ry, double rz);

}  // namespace mesoscan
