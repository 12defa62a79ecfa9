// Camera intrinsics from photos of a planar target (thesis 2.1, 5.5.1):
// chessboards, symmetric or asymmetric circle grids (the thesis's dotted
// pattern) and ChArUco boards, OpenCV's detectors and calibrateCamera
// underneath. Also reading an existing OpenCV calibration file.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "mesoscan/calibration/target.h"
#include "mesoscan/geometry/camera.h"
#include "mesoscan/geometry/setup.h"

namespace mesoscan {

struct CameraCalibrationOptions {
  TargetOptions target;
  bool fix_k3 = true;  // estimate k1, k2, p1, p2 only (k3 overfits small sets)
  int min_images = 3;  // fewer photos with the target found: an error
  void Check() const;
};

struct CalibrationImage {
  std::filesystem::path path;
  bool found = false;
  int points = 0;     // target points found
  double rms_px = 0;  // reprojection RMS of this photo (found ones)
};

struct CameraCalibration {
  Camera camera;
  double rms_px = 0;  // over all points of all used photos
  std::vector<CalibrationImage> images;
};

// Photos where the target is not found are listed (found = false) and
// skipped. Throws InputError for unreadable photos, photos of different
// sizes, or fewer than min_images usable photos.
CameraCalibration CalibrateCamera(
    const std::vector<std::filesystem::path>& photos,
    const CameraCalibrationOptions& options);

// The same from photos in memory (grey, one size); photos[i] names
// images[i] in messages and in the result.
CameraCalibration CalibrateCameraImages(
    const std::vector<Plane<uint8_t>>& images,
    const std::vector<std::filesystem::path>& photos,
    const CameraCalibrationOptions& options);

// A FileStorage file (XML/YAML) from OpenCV's calibration sample:
// camera_matrix, distortion_coefficients, image_width, image_height.
Camera ReadOpenCvCalibration(const std::filesystem::path& path);

// The base plane under a target at camera_from_target whose printed face is
// thickness_mm above it; the normal faces the camera.
SamplePlane SamplePlaneFromTargetPose(
    const Eigen::Isometry3d& camera_from_target, double thickness_mm);

// The sample's base plane from one photo of a target laid where the sample
// will be (thesis 5.5): the target's pose by PnP with the calibrated camera,
// its plane moved down by the target's thickness. Throws InputError when the
// target is not found or the photo is not the camera's size.
struct SamplePoseResult {
  Eigen::Vector3d point =
      Eigen::Vector3d::Zero();  // on the base plane, camera frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // toward the camera
  double rms_px = 0;                                  // PnP reprojection RMS
};
SamplePoseResult EstimateSamplePlane(const Camera& camera,
                                     const std::filesystem::path& photo,
                                     const TargetOptions& target,
                                     double thickness_mm);

// Replaces the camera of `setup_path` (which must exist) atomically.
void MergeCameraIntoSetup(const std::filesystem::path& setup_path,
                          const Camera& camera);

}  // namespace mesoscan
