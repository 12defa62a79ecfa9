#include "mesoscan/simulation/simulated_capture.h"

#include <cstdio>
#include <optional>

#include "mesoscan/geometry/light_grid.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/illumination/patterns.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/util/check.h"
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

// A SINGLE model's patterns are the single-source images.
bool RendersSingleSources(const Model& model, const SimulateOptions& options) {
  return options.single_sources || model.type == ModelType::kSingle;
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

SimulatedTruth RenderSimulatedCapture(const Setup& setup, const Model& model,
                                      const Sample& sample,
                                      const SimulateOptions& options,
                                      const SimulatedFrameSink& sink) {
  options.Check();
  model.Check();
  setup.Check();
  const bool screen_images = options.screen_images || model.IsPhaseShift();
  const bool single = RendersSingleSources(model, options);
  Require(!screen_images || !single, "simulate",
          "screen images are for pattern models, not single lights");
  const std::optional<LightGrid> grid = LightGridOf(model, setup);
  const Renderer renderer = grid
                                ? Renderer(setup, *grid, sample, options.render)
                                : Renderer(setup, sample, options.render);
  auto emit = [&](SimulatedFrame frame, int index, const Plane<float>& radiance,
                  double exposure, uint64_t noise_index) {
    sink(frame, index, renderer.Expose(radiance, exposure, noise_index));
  };
  double exposure = 0;
  if (single) {
    // Streamed: one light at a time.
    exposure = renderer.SingleSourceExposure();
    for (int l = 0; l < model.num_lights(); ++l)
      emit(SimulatedFrame::kImage, l, renderer.RenderSingle(l), exposure, l);
  } else if (screen_images) {
    // Patterns, then black and white, in one pass; white sets the exposure.
    const std::vector<Plane<float>> radiance =
        RenderShownPatterns(renderer, model, setup);
    exposure = renderer.PatternExposure(radiance);
    const int n = model.num_patterns();
    for (int j = 0; j < n; ++j)
      emit(SimulatedFrame::kImage, j, radiance[j], exposure, j);
    if (options.black_white) {
      emit(SimulatedFrame::kBlack, 0, radiance[n], exposure, 1u << 30);
      emit(SimulatedFrame::kWhite, 0, radiance[n + 1], exposure,
           (1u << 30) + 1);
    }
  } else {
    const std::vector<Plane<float>> radiance =
        renderer.RenderPatterns(model.multiplex);
    exposure = renderer.PatternExposure(radiance);
    for (int j = 0; j < model.num_patterns(); ++j)
      emit(SimulatedFrame::kImage, j, radiance[j], exposure, j);
  }
  if (options.black_white && !screen_images) {
    emit(SimulatedFrame::kBlack, 0, renderer.RenderUniform(0), exposure,
         1u << 30);
    emit(SimulatedFrame::kWhite, 0, renderer.RenderUniform(1), exposure,
         (1u << 30) + 1);
  }
  SimulatedTruth truth;
  truth.single = single;
  truth.normals = renderer.truth_normals().Clone();
  truth.sees_screen = renderer.sees_screen().Clone();
  return truth;
}

SimulatedCapture SimulateCapture(const Setup& setup, const Model& model,
                                 const Sample& sample,
                                 const SimulateOptions& options) {
  SimulatedCapture capture;
  capture.truth = RenderSimulatedCapture(
      setup, model, sample, options,
      [&](SimulatedFrame frame, int index, Plane<uint16_t> image) {
        if (frame == SimulatedFrame::kBlack) {
          capture.black = std::move(image);
        } else if (frame == SimulatedFrame::kWhite) {
          capture.white = std::move(image);
        } else {
          MESO_CHECK(index == static_cast<int>(capture.images.size()));
          capture.images.push_back(std::move(image));
        }
      });
  return capture;
}

int WriteSimulatedCapture(const fs::path& dir, const Setup& setup,
                          const Model& model, const Sample& sample,
                          const SimulateOptions& options) {
  // Checked before the folder is made.
  options.Check();
  model.Check();
  setup.Check();
  EnsureDirectory(dir);
  EnsureDirectory(dir / "truth");
  CaptureManifest manifest;
  manifest.setup = dir / "setup.json";
  manifest.model = dir / "model.xml";
  WriteSetup(manifest.setup, setup);
  WriteModel(manifest.model, model);
  const int bits = options.render.bit_depth;
  const bool single = RendersSingleSources(model, options);
  const SimulatedTruth truth = RenderSimulatedCapture(
      setup, model, sample, options,
      [&](SimulatedFrame frame, int index, Plane<uint16_t> image) {
        fs::path path;
        if (frame == SimulatedFrame::kBlack) {
          path = manifest.black = dir / "black.png";
        } else if (frame == SimulatedFrame::kWhite) {
          path = manifest.white = dir / "white.png";
        } else {
          path = dir / Numbered(single ? "light" : "pattern", index);
          manifest.images.push_back(path);
        }
        WriteCaptureImage(path, image, bits);
      });
  manifest.kind = truth.single ? "single" : "patterns";
  manifest.truth_normals = dir / "truth" / "normals.npy";
  manifest.truth_sees_screen = dir / "truth" / "sees_screen.png";
  WriteNormalsNpy(manifest.truth_normals, truth.normals);
  WriteNormalsPng(dir / "truth" / "normals.png", truth.normals,
                  setup.SampleFromCamera().cast<float>());
  WriteGray8(manifest.truth_sees_screen, truth.sees_screen);
  WriteCaptureManifest(dir, manifest);
  return static_cast<int>(manifest.images.size());
}

namespace {

// A recovery's normals as a sample: the pixel nearest a plane point's
// projection gives its normal (the footprint's sub-pixel rays share it).
class PixelNormalSample : public Sample {
 public:
  PixelNormalSample(const Setup& setup, const NormalMap& normals)
      : camera_(setup.camera),
        origin_(setup.sample.point),
        sample_from_camera_(setup.SampleFromCamera()),
        normals_(normals) {}
  Eigen::Vector3d NormalAt(double u, double v) const override {
    const Eigen::Vector3d p =
        origin_ + sample_from_camera_.transpose() * Eigen::Vector3d(u, v, 0);
    const Eigen::Vector2d px = camera_.Project(p);
    const int x = static_cast<int>(std::floor(px.x())),
              y = static_cast<int>(std::floor(px.y()));
    if (x < 0 || y < 0 || x >= normals_.width() || y >= normals_.height() ||
        !HasNormal(normals_(x, y)))
      return Eigen::Vector3d::UnitZ();
    return (sample_from_camera_ * normals_(x, y).cast<double>()).normalized();
  }

 private:
  const Camera& camera_;
  Eigen::Vector3d origin_;
  Eigen::Matrix3d sample_from_camera_;
  const NormalMap& normals_;
};

}  // namespace

Plane<uint16_t> RenderFromNormals(const Setup& setup,
                                  const NormalMap& normals_in_camera,
                                  const Model& model, int pattern,
                                  const RenderOptions& options) {
  setup.Check();
  model.Check();
  options.Check();
  Require(pattern >= kWhitePattern && pattern < model.num_patterns(),
          "render from normals",
          "pattern " + std::to_string(pattern) + " is not one of model '" +
              model.name + "''s " + std::to_string(model.num_patterns()));
  MESO_CHECK(normals_in_camera.width() == setup.camera.width &&
             normals_in_camera.height() == setup.camera.height);
  const PixelNormalSample sample(setup, normals_in_camera);
  const Renderer renderer(setup, sample, options);
  const std::optional<LightGrid> grid = LightGridOf(model, setup);
  // The white frame sets the exposure, as a capture's brightest photo would.
  std::vector<std::vector<Plane<uint8_t>>> shown;
  shown.push_back(UniformScreenImages(setup, 255));
  if (pattern >= 0)
    shown.push_back(
        RenderPatternScreens(model, grid ? &*grid : nullptr, setup, pattern));
  else if (pattern == kBlackPattern)
    shown.push_back(UniformScreenImages(setup, 0));
  const std::vector<Plane<float>> radiance = renderer.RenderScreenImages(shown);
  const double exposure = renderer.ChooseExposure(radiance[0]);
  return renderer.Expose(radiance.back(), exposure, 0);
}

}  // namespace mesoscan
