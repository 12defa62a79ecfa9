// Recovery of a capture folder (manifest.json + images): reads and checks
// every input, decodes with the chosen method, computes normals.
#pragma once

#include <filesystem>
#include <string>

#include "mesoscan/decoding/codify.h"
#include "mesoscan/decoding/light_map.h"
#include "mesoscan/decoding/phase_shift_decode.h"
#include "mesoscan/decoding/threshold.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/recovery/bilateral_filter.h"
#include "mesoscan/recovery/diffuse_fallback.h"
#include "mesoscan/recovery/diffuse_removal.h"
#include "mesoscan/recovery/error_estimate.h"
#include "mesoscan/recovery/lobe_correction.h"
#include "mesoscan/recovery/normals.h"
#include "mesoscan/recovery/pixel_mask.h"
#include "mesoscan/recovery/spill_rejection.h"

namespace mesoscan {

enum class RecoveryMethod {
  kAuto,    // single-source captures: kSingle; coded models: kCodify; else
            // kDecode
  kSingle,  // one image per light (thesis 5.8)
  kDecode,  // single-source estimates T a, then 5.8 (thesis 5.6)
  kCodify,  // one-pass pixel codification (thesis 5.9)
  kPhase,   // phase-shift decoding to sub-pixel screen positions
};
std::string RecoveryMethodName(RecoveryMethod method);
RecoveryMethod ParseRecoveryMethod(
    const std::string& name);  // throws InputError

struct RecoverOptions {
  RecoveryMethod method = RecoveryMethod::kAuto;
  ThresholdOptions threshold;  // kSingle and kDecode
  CodifyOptions codify;        // kCodify
  PhaseDecodeOptions phase;    // kPhase
  bool correct_lobes = true;   // kPhase: glossy lobes' mirror points
  LobeCorrectionOptions lobe;
  NeighbourOptions neighbours;  // kPhase models without a screen-wide period
  bool subtract_black = true;   // subtract the capture's black frame, if any
  SpillOptions spill;           // glossy-spill rejection; needs a white level:
                                // codify has it, other methods use white.png
  // kPhase: integrate the normals, put each surface point at that height
  // (the lowest 2 % of each region on the base plane) instead of on the
  // base plane, and solve the normals again; this many times (0: thesis's
  // base-plane assumption, eq. 5.4-5.6).
  int refine_height = 0;
  bool diffuse_fallback = false;  // photometric stereo where no highlight
  DiffuseFallbackOptions diffuse;
  // kCodify with complements and kPhase: subtract the lit screens' predicted
  // diffuse reflection from the photos before decoding (a dielectric's
  // diffuse light would decide coarse bits and shift coarse phases).
  DiffuseRemovalOptions diffuse_removal;
  bool filter = false;  // bilateral-filter the normal map
  BilateralOptions bilateral;
  // Each normal's expected error and its probability of lying within
  // error.within_deg of the truth (error_deg.npy, within_1deg.png).
  bool estimate_errors = true;
  ErrorEstimateOptions error;
  // Which pixels may get a normal (needs a white frame; without one, all):
  // lit ones by default. A capture's own mask (manifest.json "mask") and
  // `mask_image` (nonzero: may) narrow it further.
  MaskMode mask = MaskMode::kLit;
  std::filesystem::path mask_image;
  // A polygon in image pixels (x, y; pixel centres at integers): only the
  // pixels whose centre lies inside may get a normal. Empty: none.
  std::vector<Eigen::Vector2d> mask_polygon;
  void Check() const;
};

struct Recovery {
  std::filesystem::path capture_dir;  // the folder read; empty for images
  Setup setup;
  Model model;
  RecoveryMethod method = RecoveryMethod::kAuto;
  LightMap lights;     // light-grid methods
  PhaseMap positions;  // kPhase
  NormalMap normals;   // camera frame, NaN where none
  // Per pixel, 0..1: how much the normal can be trusted (kPhase: the finest
  // period's relative contrast). Empty for the light-grid methods: 1 where
  // there is a normal (a 4 bytes/pixel plane would say no more).
  Plane<float> confidence;
  // Per pixel Phong exponent of the lobe, from its width on the screen
  // (kPhase; NaN where the periods could not tell, e.g. a mirror).
  Plane<float> gloss;
  // 255 where the normal came from the diffuse fallback (empty: not run).
  Plane<uint8_t> diffuse;
  // kPhase with the lobe fit: the display falloff cos^k it assumed.
  double lcd_falloff = 0;
  // With refine_height: the height (mm above the base plane) used last.
  Plane<float> height;
  // 255 where a pixel could get a normal (PixelMask and the mask images);
  // empty where every pixel could.
  Plane<uint8_t> mask;
  // The screen point each normal came from (before filtering).
  ScreenPointMap screen_points;
  // The photos were linearised with the setup's display response.
  bool linearised = false;
  // What the diffuse removal found and did.
  DiffuseRemovalReport diffuse_removal;
  // Per pixel: expected RMS angular error (degrees, NaN: no normal) and the
  // probability that the error is below RecoverOptions::error.within_deg
  // (EstimateNormalErrors); empty without RecoverOptions::estimate_errors.
  ErrorEstimate errors;
};

// Throws InputError naming the file for a wrong image count, images of
// different sizes or not the camera's size, unreadable or truncated images,
// a bad model or setup.
Recovery RecoverCapture(const std::filesystem::path& capture_dir,
                        const RecoverOptions& options);

// The same from images in memory (a simulation, the model comparison):
// `patterns` in the model's order (consumed: decoding subtracts black in
// place), black and white empty when there are none.
// `capture_mask` plays manifest.json's "mask" (nonzero: may get a normal;
// empty: none; else the camera's size).
Recovery RecoverImages(const Setup& setup, const Model& model,
                       std::vector<Plane<uint16_t>> patterns,
                       Plane<uint16_t> black, Plane<uint16_t> white,
                       const RecoverOptions& options,
                       const Plane<uint8_t>& capture_mask = Plane<uint8_t>());

// A mask image (nonzero: may get a normal) of the camera's size; empty for
// an empty path. Throws InputError naming the file otherwise.
Plane<uint8_t> ReadCaptureMask(const std::filesystem::path& path,
                               const Camera& camera);

// True when recovery linearises a capture's photos with the setup's display
// response: a PHASESHIFT model whose values were not pre-compensated
// (gamma 1) and a setup with a measured response.
bool LinearisesByResponse(const Model& model, const Setup& setup);

// Maps each photo from camera values to the display value it shows (as a
// share of 255, times 65535) through the response, per pixel between its
// black and white levels; black becomes 0 and white 65535. Throws
// InputError naming `where` without a black or white frame.
void LinearisePhotos(const DisplayResponse& response, const std::string& where,
                     std::vector<Plane<uint16_t>>* photos,
                     Plane<uint16_t>* black, Plane<uint16_t>* white);

// Empty, or a one-line warning when the capture is a dielectric's (the
// diffuse removal ran) and its model suits one poorly: a phase model whose
// periods step by more than 4.5x on an axis (the coarse position left once
// the diffuse light is removed cannot place the next period), or a quarter
// of the lit pixels refused; says what to do.
std::string DielectricWarning(const Recovery& recovery);

// The share of the sample's pixels with a normal. The sample's pixels are
// those with a true normal when `truth` is given (a simulated capture),
// else those the mask lets get one, else all.
struct SampleCoverage {
  long sample_pixels = 0;
  long with_normal = 0;  // of the sample's pixels
  std::string basis;     // "truth", "mask" or "image"
  double percent() const {
    return sample_pixels ? 100.0 * with_normal / sample_pixels : 0;
  }
};
SampleCoverage CoverageOfSample(const Recovery& recovery,
                                const NormalMap* truth = nullptr);

// Writes normals.npy, normals.png (sample frame, eq. 5.7), mask.png (255:
// from a highlight, 128: from the diffuse fallback), confidence.png,
// error_deg.npy (H x W, the expected RMS error in degrees; NaN: none),
// within_1deg.png (255 x the probability of an error below the stated angle),
// slopes.npy (H x W x 2, dz/dx and dz/dy in the sample frame),
// screen_points.npy (H x W x 3, camera frame, mm; NaN: none),
// screen_index.png (screen index + 1; 0: none), for kPhase gloss.npy, the
// setup (setup.json) and recovery.json (the method and the capture folder,
// absolute, or null) into `out_dir`, all or none: staged beside it, then
// moved in.
void WriteRecovery(const std::filesystem::path& out_dir,
                   const Recovery& recovery);
// The same files written straight into an existing folder (a stage).
void WriteRecoveryFiles(const std::filesystem::path& dir,
                        const Recovery& recovery);

}  // namespace mesoscan
