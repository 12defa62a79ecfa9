// A result folder as `mesoscan recover` (or `demo`) wrote it, read back for
// viewing: its planes, its capture's setup and truth where they can be
// found, pictures of each layer and the values at one pixel.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mesoscan/evaluation/visualize.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct ResultFolder {
  std::filesystem::path dir;          // holds normals.npy
  std::filesystem::path capture_dir;  // its capture; empty when not found
  std::optional<Setup> setup;         // the capture's (or the result's)
  NormalMap normals;                  // camera frame
  NormalMap truth;                    // camera frame; empty without truth
  Plane<uint8_t> mask;                // 255: highlight, 128: diffuse fallback
  Plane<uint8_t> confidence;          // 0..255
  Plane<uint8_t> within_1deg;         // 255 x P(error < 1 deg)
  Plane<float> expected_error;        // error_deg.npy: expected RMS, degrees
  Plane<uint8_t> screen_index;        // screen + 1; 0: none
  Plane<float> gloss;                 // Phong exponent; empty unless phase
  Plane<float> height;                // mm; empty when not integrated
  Plane<Eigen::Vector2f> slopes;      // dz/dx, dz/dy (sample frame)
  Plane<Eigen::Vector3f> screen_points;  // camera frame, mm
  int width() const { return normals.width(); }
  int height_px() const { return normals.height(); }
};

// `dir` is a result folder (normals.npy) or a folder holding result/ (a
// demo's). The capture is the one recovery.json names, else a capture/
// beside the result. Throws InputError naming the file for a folder
// without normals.npy or a file whose size differs from the normals'.
// kNormals reads the normals, setup and capture only (what a viewer shows
// first); ReadResultLayers reads the rest (truth, mask, confidence, error
// estimate, screen index, gloss, height, slopes, screen points), its files
// over the threads.
enum class ResultParts { kAll, kNormals };
ResultFolder ReadResultFolder(const std::filesystem::path& dir,
                              ResultParts parts = ResultParts::kAll);
void ReadResultLayers(ResultFolder* result);

// The rotation to the sample frame (identity without a setup) and the
// normals in that frame, as normals.png and relighting show them.
Eigen::Matrix3f SampleFromCameraOf(const ResultFolder& result);
NormalMap NormalsInSampleFrame(const ResultFolder& result);

enum class ResultLayer {
  kNormals,         // sample-frame colours (thesis eq. 5.7)
  kMask,            // white: highlight, grey: diffuse fallback
  kConfidence,      // grey
  kGloss,           // log Phong exponent, ramp
  kScreenPosition,  // screen point's x (red) and y (green) across the screens
  kHeight,          // ramp from low (blue) to high (yellow)
  kError,           // angle to the truth, 0 (blue) to 2 deg (red), white beyond
  kExpectedError,   // error_deg.npy in the same colours
};
std::vector<ResultLayer> AllResultLayers();
std::string ResultLayerName(ResultLayer layer);
bool HasResultLayer(const ResultFolder& result, ResultLayer layer);
// width x height RGB; black where the layer has no value. A layer the
// folder lacks (HasResultLayer) is all black.
Plane<Rgb8> ResultLayerImage(const ResultFolder& result, ResultLayer layer);

// What the result says at one pixel; NaN (or -1) for what it lacks.
struct PixelReport {
  int x = 0, y = 0;
  bool has_normal = false;
  Eigen::Vector3f normal_in_camera = Eigen::Vector3f::Constant(NAN);
  Eigen::Vector3f normal_in_sample = Eigen::Vector3f::Constant(NAN);
  Eigen::Vector2f slope = Eigen::Vector2f::Constant(NAN);  // dz/dx, dz/dy
  double tilt_deg = NAN;     // angle to the base plane's normal
  double confidence = NAN;   // 0..1
  double within_1deg = NAN;  // stated probability of an error below 1 deg
  double expected_error_deg = NAN;  // expected RMS error, degrees
  double gloss = NAN;               // Phong exponent
  double height = NAN;              // mm
  int screen = -1;                  // 0-based
  Eigen::Vector3f screen_point = Eigen::Vector3f::Constant(NAN);  // camera, mm
  double error_deg = NAN;  // against the truth
};
// (x, y) must lie in the image.
PixelReport InspectPixel(const ResultFolder& result, int x, int y);

// The folder's height as a mesh to look at: every `step`-th pixel of each
// axis (step >= 1), mm in the sample frame, with the sample-frame normals.
// Empty without a height or a setup.
struct Mesh;
Mesh ViewMesh(const ResultFolder& result, int step);

// One photo's value at a pixel, 0..1 of full scale.
struct PhotoValue {
  std::string name;  // file name
  double value = 0;
};
// Every photo of the capture at (x, y): black, white, then the patterns in
// the model's order. Throws InputError naming the file for a missing photo
// or a pixel outside it.
std::vector<PhotoValue> PhotoValuesAt(const std::filesystem::path& capture_dir,
                                      int x, int y);

}  // namespace mesoscan
