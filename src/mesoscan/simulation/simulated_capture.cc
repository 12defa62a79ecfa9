#include "mesoscan/simulation/simulated_capture.h"

#include <cstdio>
#include <optional>

#include "mesoscan/geometry/light_grid.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/illumination/patterns.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace fs = std::filesystem;
namespace {

void WriteCaptureImage(const fs::path& path, const Plane<uint16_t>& image,
                       int bit_depth) {
  if (bit_depth == 16) {
    WriteGray16(path, image);
    return;
  }
  Plane<uint8_t> eight(image.width(), image.height());
  for (std::size_t i = 0; i < image.size(); ++i)
    eight.data()[i] = static_cast<uint8_t>(image.data()[i] / 257);
  WriteGray8(path, eight);
}

std::string Numbered(const char* stem, int i) {
  char name[64];
  std::snprintf(name, sizeof(name), "%s_%04d.png", stem, i);
  return name;
}

}  // namespace

std::vector<Plane<float>> RenderShownPatterns(const Renderer& renderer,
                                              const Model& model,
                                              const Setup& setup) {
  std::vector<std::vector<Plane<uint8_t>>> images =
      RenderPatternImages(model, setup);
  for (uint8_t v : {uint8_t{0}, uint8_t{255}})
    images.push_back(UniformScreenImages(setup, v));
  return renderer.RenderScreenImages(images);
}

int WriteSimulatedCapture(const fs::path& dir, const Setup& setup,
                          const Model& model, const Sample& sample,
                          const SimulateOptions& options) {
  options.Check();
  model.Check();
  setup.Check();
  const bool screen_images = options.screen_images || model.IsPhaseShift();
  Require(!screen_images ||
              !(options.single_sources || model.type == ModelType::kSingle),
          "simulate",
          "screen images are for pattern models, not single lights");
  const std::optional<LightGrid> grid = LightGridOf(model, setup);
  const Renderer renderer = grid
                                ? Renderer(setup, *grid, sample, options.render)
                                : Renderer(setup, sample, options.render);
  EnsureDirectory(dir);
  EnsureDirectory(dir / "truth");
  CaptureManifest manifest;
  // A SINGLE model's patterns are the single-source images.
  const bool single =
      options.single_sources || model.type == ModelType::kSingle;
  manifest.kind = single ? "single" : "patterns";
  manifest.setup = dir / "setup.json";
  manifest.model = dir / "model.xml";
  WriteSetup(manifest.setup, setup);
  WriteModel(manifest.model, model);
  const int bits = options.render.bit_depth;
  double exposure = 0;
  int count = 0;
  if (single) {
    // Streamed: one light at a time.
    exposure = renderer.SingleSourceExposure();
    for (int l = 0; l < model.num_lights(); ++l) {
      const std::string name = Numbered("light", l);
      WriteCaptureImage(dir / name,
                        renderer.Expose(renderer.RenderSingle(l), exposure, l),
                        bits);
      manifest.images.push_back(dir / name);
    }
    count = model.num_lights();
  } else if (screen_images) {
    // Patterns, then black and white, in one pass; white sets the exposure.
    const std::vector<Plane<float>> radiance =
        RenderShownPatterns(renderer, model, setup);
    exposure = renderer.PatternExposure(radiance);
    const int n = model.num_patterns();
    for (int j = 0; j < n; ++j) {
      const std::string name = Numbered("pattern", j);
      WriteCaptureImage(dir / name, renderer.Expose(radiance[j], exposure, j),
                        bits);
      manifest.images.push_back(dir / name);
    }
    count = n;
    if (options.black_white) {
      manifest.black = dir / "black.png";
      manifest.white = dir / "white.png";
      WriteCaptureImage(manifest.black,
                        renderer.Expose(radiance[n], exposure, 1u << 30), bits);
      WriteCaptureImage(
          manifest.white,
          renderer.Expose(radiance[n + 1], exposure, (1u << 30) + 1), bits);
    }
  } else {
    const std::vector<Plane<float>> radiance =
        renderer.RenderPatterns(model.multiplex);
    exposure = renderer.PatternExposure(radiance);
    for (int j = 0; j < model.num_patterns(); ++j) {
      const std::string name = Numbered("pattern", j);
      WriteCaptureImage(dir / name, renderer.Expose(radiance[j], exposure, j),
                        bits);
      manifest.images.push_back(dir / name);
    }
    count = model.num_patterns();
  }
  if (options.black_white && !screen_images) {
    manifest.black = dir / "black.png";
    manifest.white = dir / "white.png";
    WriteCaptureImage(
        manifest.black,
        renderer.Expose(renderer.RenderUniform(0), exposure, 1u << 30), bits);
    WriteCaptureImage(
        manifest.white,
        renderer.Expose(renderer.RenderUniform(1), exposure, (1u << 30) + 1),
        bits);
  }
  manifest.truth_normals = dir / "truth" / "normals.npy";
  manifest.truth_sees_screen = dir / "truth" / "sees_screen.png";
  WriteNormalsNpy(manifest.truth_normals, renderer.truth_normals());
  WriteNormalsPng(dir / "truth" / "normals.png", renderer.truth_normals(),
                  setup.SampleFromCamera().cast<float>());
  WriteGray8(manifest.truth_sees_screen, renderer.sees_screen());
  WriteCaptureManifest(dir, manifest);
  return count;
}

}  // namespace mesoscan
