#include "mesoscan/evaluation/model_comparison.h"

#include <chrono>
#include <cmath>
#include <optional>

#include "mesoscan/evaluation/metrics.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/simulation/samples.h"
#include "mesoscan/simulation/simulated_capture.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

struct Entry {
  std::string label;
  Model model;
};

// Images of every pattern plus black and white, rendered from the screens.
std::vector<Plane<uint16_t>> Capture(const Renderer& renderer,
                                     const Model& model, const Setup& setup) {
  const std::vector<Plane<float>> radiance =
      RenderShownPatterns(renderer, model, setup);
  const double exposure = renderer.PatternExposure(radiance);
  std::vector<Plane<uint16_t>> images;
  for (std::size_t j = 0; j < radiance.size(); ++j)
    images.push_back(renderer.Expose(radiance[j], exposure, j));
  return images;
}

// Recovery as `mesoscan recover` does it, from the images in memory.
NormalMap Recover(const Model& model, const Setup& setup,
                  std::vector<Plane<uint16_t>> images,
                  const RecoverOptions& o) {
  Plane<uint16_t> white = std::move(images.back());
  images.pop_back();
  Plane<uint16_t> black = std::move(images.back());
  images.pop_back();
  return RecoverImages(setup, model, std::move(images), std::move(black),
                       std::move(white), o)
      .normals;
}

}  // namespace

ModelComparisonOptions::ModelComparisonOptions() {
  setup.camera_width = 320;
  setup.camera_height = 240;
  render.noise_sigma = 0.002;
}

void ModelComparisonOptions::Check() const {
  setup.Check();
  render.Check();
  recover.Check();
  for (const auto* list : {&mirror_samples, &glossy_samples, &plastic_samples})
    for (const auto& s : *list) MakeBuiltInSample(s);
  Require(glossy_phong >= 1, "model comparison", "Phong exponent must be >= 1");
}

std::string RunModelComparison(const ModelComparisonOptions& o,
                               std::FILE* progress) {
  o.Check();
  const Setup setup = MakeTwoScreenSetup(o.setup);
  // 23-27 images each (black and white included).
  std::vector<Entry> models;
  models.push_back({"binary, 1024 x 1024 lights",
                    CreateModel(ModelType::kCoded, 1024, 1024)});
  models.push_back(
      {"Gray, 1024 x 1024 lights", CreateModel(ModelType::kGray, 1024, 1024)});
  models.push_back({"Gray + complements, 64 x 64 lights",
                    CreateModel(ModelType::kGrayComplements, 64, 64)});
  models.push_back({"phase shift 4096/256/32 px x 4",
                    CreatePhaseShiftModel({4096, 256, 32}, 4)});
  models.push_back({"micro phase shift 97/89/83/79 px x 3",
                    CreatePhaseShiftModel({97, 89, 83, 79}, 3)});
  models.push_back({"wide micro phase shift 523/457/389 px x 4",
                    CreatePhaseShiftModel({523, 457, 389}, 4)});
  struct Material {
    std::string name;
    RenderOptions render;
    const std::vector<std::string>* samples;
  };
  std::vector<Material> materials;
  RenderOptions mirror = o.render, glossy = o.render, plastic = o.render;
  mirror.perfect_mirror = true;
  glossy.phong_exponent = o.glossy_phong;
  plastic.phong_exponent = o.glossy_phong;
  plastic.specular = 0.04;
  plastic.diffuse_albedo = 0.25;
  materials.push_back({"mirror", mirror, &o.mirror_samples});
  materials.push_back(
      {"glossy n=" + std::to_string(std::lround(o.glossy_phong)), glossy,
       &o.glossy_samples});
  materials.push_back({"plastic", plastic, &o.plastic_samples});
  std::string table =
      "| sample | model | images | mean deg | median deg | <=1 deg % | "
      "coverage % | wrong (>5 deg) | seconds |\n|---|---|---|---|---|---|---|"
      "---|---|\n";
  for (const Material& m : materials)
    for (const std::string& name : *m.samples) {
      const auto sample = MakeBuiltInSample(name);
      const Renderer renderer(setup, *sample, m.render);
      for (const Entry& e : models) {
        const auto start = std::chrono::steady_clock::now();
        const NormalMap normals = Recover(
            e.model, setup, Capture(renderer, e.model, setup), o.recover);
        const Metrics r =
            Evaluate(normals, renderer.truth_normals(), renderer.sees_screen());
        const double seconds = std::chrono::duration<double>(
                                   std::chrono::steady_clock::now() - start)
                                   .count();
        // Images a scan takes: patterns, black and white (with complements
        // the MSB's complement is the black frame).
        const int count =
            e.model.num_patterns() + (e.model.HasComplements() ? 1 : 2);
        char row[512];
        std::snprintf(row, sizeof(row),
                      "| %s (%s) | %s | %d | %.3f | %.3f | %.1f | %.1f | %ld | "
                      "%.1f |\n",
                      name.c_str(), m.name.c_str(), e.label.c_str(), count,
                      r.mean_deg, r.median_deg, r.within_1deg_percent,
                      r.coverage_percent, r.wrong, seconds);
        table += row;
        if (progress) std::fprintf(progress, "%s", row);
      }
    }
  return table;
}

}  // namespace mesoscan
