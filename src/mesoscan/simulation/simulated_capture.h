// A complete synthetic capture folder, as `mesoscan capture` would leave it:
// manifest.json, setup.json, the model, the images in pattern order, black
// and white frames, and the ground truth under truth/.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mesoscan/geometry/setup.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/simulation/renderer.h"
#include "mesoscan/simulation/samples.h"

namespace mesoscan {

struct SimulateOptions {
  RenderOptions render;
  bool single_sources = false;  // one image per light instead of the patterns
  bool black_white = true;      // also write black.png and white.png
  // Render the pattern images as the screens show them (area emitter,
  // pixel-exact) instead of one point light per block; always on for
  // PHASESHIFT models, which have no lights.
  bool screen_images = false;
  void Check() const { render.Check(); }
};

// Radiance of every pattern of `model` as the screens show it, then of an
// all-black and an all-white screen (screen-image renderer).
std::vector<Plane<float>> RenderShownPatterns(const Renderer& renderer,
                                              const Model& model,
                                              const Setup& setup);

// Which frame of a capture a rendered image is.
enum class SimulatedFrame { kImage, kBlack, kWhite };

// What the renderer knows that a capture does not: per pixel the true normal
// (camera frame, NaN off the sample) and 255 where its mirror reflection
// reaches a screen.
struct SimulatedTruth {
  bool single = false;  // the images are one per light, not patterns
  NormalMap normals;
  Plane<uint8_t> sees_screen;
};

// Renders every frame of the capture, handing each to `sink` as the camera
// gives it (Renderer::Expose): the images in order (index 0..), then black
// and white (index 0).
// Single-source images are streamed, one light at a time.
using SimulatedFrameSink =
    std::function<void(SimulatedFrame frame, int index, Plane<uint16_t> image)>;
SimulatedTruth RenderSimulatedCapture(const Setup& setup, const Model& model,
                                      const Sample& sample,
                                      const SimulateOptions& options,
                                      const SimulatedFrameSink& sink);

// The whole capture in memory.
struct SimulatedCapture {
  std::vector<Plane<uint16_t>> images;  // patterns or lights, in order
  Plane<uint16_t> black, white;         // empty without black_white
  SimulatedTruth truth;
};
SimulatedCapture SimulateCapture(const Setup& setup, const Model& model,
                                 const Sample& sample,
                                 const SimulateOptions& options);

// Writes the capture into `dir` (created if needed). Returns the number of
// images written (patterns or lights).
int WriteSimulatedCapture(const std::filesystem::path& dir, const Setup& setup,
                          const Model& model, const Sample& sample,
                          const SimulateOptions& options);

// Thesis 5.10: the photo the renderer predicts under pattern `pattern` of
// `model` (kBlackPattern, kWhitePattern: the black and white frames) for a
// sample whose normals are a recovery's (camera frame, one per pixel; flat
// where none), exposed as a capture's photos are: set against the photo to
// see where the normals do not explain it. Throws InputError for a pattern
// the model lacks.
constexpr int kBlackPattern = -1, kWhitePattern = -2;
Plane<uint16_t> RenderFromNormals(const Setup& setup,
                                  const NormalMap& normals_in_camera,
                                  const Model& model, int pattern,
                                  const RenderOptions& options);

}  // namespace mesoscan
