#include "mesoscan/evaluation/experiments.h"

#include <chrono>
#include <cstdio>

#include "mesoscan/decoding/single_source.h"
#include "mesoscan/recovery/normals.h"
#include "mesoscan/simulation/samples.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

struct Scene {
  Setup setup;
  std::unique_ptr<Sample> sample;
};

Scene MakeScene(const std::string& name, const ExperimentOptions& o) {
  Scene s;
  s.setup = MakeTwoScreenSetup(o.setup);
  s.sample = MakeBuiltInSample(name);
  return s;
}

std::string Fmt(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, v);
  return buffer;
}

}  // namespace

void ExperimentOptions::Check() const {
  setup.Check();
  render.Check();
  threshold.Check();
  codify.Check();
  bilateral.Check();
  spill.Check();
  Require(!samples.empty(), "experiments", "no samples");
  for (const auto& s : samples) MakeBuiltInSample(s);
}

ExperimentResult RunExperiment(const std::string& name, const ExperimentCase& c,
                               const ExperimentOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const Scene scene = MakeScene(name, o);
  const LightGrid grid(scene.setup, c.horizontal, c.vertical);
  const Renderer renderer(scene.setup, grid, *scene.sample, o.render);
  const int w = renderer.width(), h = renderer.height();
  ExperimentResult result;
  LightMap lights;
  if (c.method == RecoveryMethod::kSingle) {
    // Streamed: render, expose and threshold one light at a time.
    const double exposure = renderer.SingleSourceExposure();
    SingleSourceAccumulator accumulator(w, h, o.threshold);
    for (int l = 0; l < grid.num_lights(); ++l)
      accumulator.Add(
          l, renderer.Expose(renderer.RenderSingle(l), exposure, l).View());
    lights = accumulator.TakeResult();
    result.images = grid.num_lights();
  } else {
    const Model model = CreateModel(c.type, c.horizontal, c.vertical);
    const std::vector<Plane<float>> radiance =
        renderer.RenderPatterns(model.multiplex);
    const double exposure = renderer.PatternExposure(radiance);
    std::vector<Plane<uint16_t>> images;
    for (int j = 0; j < model.num_patterns(); ++j)
      images.push_back(renderer.Expose(radiance[j], exposure, j));
    result.images = model.num_patterns();
    if (c.method == RecoveryMethod::kDecode) {
      lights = RecoverDecoded(model.demultiplex, ViewsOf(images), o.threshold);
    } else {
      Plane<uint16_t> black;
      if (!model.HasComplements())
        black = renderer.Expose(renderer.RenderUniform(0), exposure, 999);
      lights = Codify(model, ViewsOf(images), black.View(), o.codify);
      if (c.reject_spill) {
        RejectSpill(grid, scene.setup, SurfacePoints(scene.setup),
                    lights.strength.View(), o.spill, &lights);
      }
    }
  }
  // Recovery with the (possibly wrong) calibrated screen pose.
  Setup believed = scene.setup;
  for (Screen& screen : believed.screens) {
    Eigen::Isometry3d centre = Eigen::Isometry3d::Identity();
    centre.translation() =
        Eigen::Vector3d(screen.width_px * screen.pixel_pitch_mm.x() / 2,
                        screen.height_px * screen.pixel_pitch_mm.y() / 2, 0);
    screen.camera_from_screen =
        screen.camera_from_screen * centre * c.screen_error * centre.inverse();
  }
  const LightGrid believed_grid(believed, c.horizontal, c.vertical);
  NormalMap normals =
      NormalsFromLights(believed_grid, SurfacePoints(scene.setup), lights);
  if (c.filtered) normals = BilateralFilterNormals(normals, o.bilateral);
  result.metrics =
      Evaluate(normals, renderer.truth_normals(), renderer.sees_screen());
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  return result;
}

Metrics FloorMetrics(const std::string& name, int horizontal, int vertical,
                     const ExperimentOptions& o) {
  const Scene scene = MakeScene(name, o);
  const LightGrid grid(scene.setup, horizontal, vertical);
  RenderOptions quick = o.render;
  const Renderer renderer(scene.setup, grid, *scene.sample, quick);
  return Evaluate(LightGridFloor(scene.setup, grid, renderer.truth_normals()),
                  renderer.truth_normals(), renderer.sees_screen());
}

std::string ScreenPoseSensitivity(const std::string& sample,
                                  const ExperimentOptions& o) {
  o.Check();
  std::string out =
      "| screen-pose error | mean deg | median deg | max deg | mean deg "
      "increase |\n|---|---|---|---|---|\n";
  const ExperimentCase base{ModelType::kGrayComplements, 64, 64,
                            RecoveryMethod::kCodify, false};
  const double reference = RunExperiment(sample, base, o).metrics.mean_deg;
  struct Row {
    const char* label;
    double degrees, mm;
  };
  const Row rows[] = {{"none", 0, 0},
                      {"0.1 deg about the screen's vertical", 0.1, 0},
                      {"0.2 deg about the screen's vertical", 0.2, 0},
                      {"0.5 deg about the screen's vertical", 0.5, 0},
                      {"1 deg about the screen's vertical", 1.0, 0},
                      {"0.5 mm along the rows", 0, 0.5},
                      {"1 mm along the rows", 0, 1.0},
                      {"2 mm along the rows", 0, 2.0},
                      {"5 mm along the rows", 0, 5.0}};
  for (const Row& row : rows) {
    ExperimentCase c = base;
    c.screen_error.linear() =
        Eigen::AngleAxisd(row.degrees * M_PI / 180, Eigen::Vector3d::UnitY())
            .toRotationMatrix();
    c.screen_error.translation() = Eigen::Vector3d(row.mm, 0, 0);
    const Metrics m = RunExperiment(sample, c, o).metrics;
    char line[256];
    std::snprintf(line, sizeof(line), "| %s | %.3f | %.3f | %.2f | %+.3f |\n",
                  row.label, m.mean_deg, m.median_deg, m.max_deg,
                  m.mean_deg - reference);
    out += line;
  }
  return out;
}

std::string RunThesisExperiments(const ExperimentOptions& o,
                                 std::FILE* progress) {
  o.Check();
  std::string out;
  auto run = [&](const std::string& sample, const ExperimentCase& c,
                 const std::string& label) {
    const ExperimentResult r = RunExperiment(sample, c, o);
    if (progress)
      std::fprintf(
          progress,
          "%s %s: %d images, %.3f deg mean, %.1f %% coverage (%.1f s)\n",
          sample.c_str(), label.c_str(), r.images, r.metrics.mean_deg,
          r.metrics.coverage_percent, r.seconds);
    return r;
  };
  for (const std::string& sample : o.samples) {
    out += "## Sample `" + sample + "`\n\n";
    if (o.run_decoded) {
      out += "### Table 6.2: decoded vs original single-source images\n\n";
      std::string header = "| Light sources |", sep = "|---|";
      std::string rows[6] = {
          "| Black px %, original |", "| Black px %, decoded |",
          "| Difference black px |",  "| Mean deg, original |",
          "| Mean deg, decoded |",    "| Coverage %, decoded |"};
      for (int g : o.small_grids) {
        const ExperimentResult single = run(
            sample, {ModelType::kSingle, g, g, RecoveryMethod::kSingle, false},
            std::to_string(g * g) + " single");
        const ExperimentResult decoded = run(
            sample, {ModelType::kCoded, g, g, RecoveryMethod::kDecode, false},
            std::to_string(g * g) + " decoded");
        header += Fmt(" %.0f |", g * g);
        sep += "---|";
        rows[0] += Fmt(" %.2f |", single.metrics.black_percent);
        rows[1] += Fmt(" %.2f |", decoded.metrics.black_percent);
        rows[2] += Fmt(" %.2f |", decoded.metrics.black_percent -
                                      single.metrics.black_percent);
        rows[3] += Fmt(" %.3f |", single.metrics.mean_deg);
        rows[4] += Fmt(" %.3f |", decoded.metrics.mean_deg);
        rows[5] += Fmt(" %.1f |", decoded.metrics.coverage_percent);
      }
      out += header + "\n" + sep + "\n";
      for (const auto& r : rows) out += r + "\n";
      out += "\n";
    }
    out +=
        "### Table 6.3: original (single-source) vs coded (one-pass "
        "codification, binary code)\n\n";
    std::vector<int> grids = o.small_grids;
    grids.push_back(o.large_grid);
    std::string header = "| Light sources |", sep = "|---|";
    std::string rows[6] = {"| Black px % |",    "| Average error (6.1) |",
                           "| Highest error |", "| Mean deg |",
                           "| Coverage % |",    "| Images |"};
    for (int g : grids) {
      const bool single_ok = g != o.large_grid || o.run_single_large;
      ExperimentResult single;
      if (single_ok)
        single = run(sample,
                     {ModelType::kSingle, g, g, RecoveryMethod::kSingle, false},
                     std::to_string(g * g) + " single");
      const ExperimentResult coded =
          run(sample, {ModelType::kCoded, g, g, RecoveryMethod::kCodify, false},
              std::to_string(g * g) + " coded");
      header += Fmt(" %.0f orig |", g * g) + Fmt(" %.0f coded |", g * g);
      sep += "---|---|";
      auto cell = [&](const char* f, double v, bool ok) {
        return ok ? Fmt(f, v) : std::string(" - |");
      };
      rows[0] += cell(" %.2f |", single.metrics.black_percent, single_ok) +
                 Fmt(" %.2f |", coded.metrics.black_percent);
      rows[1] += cell(" %.4f |", single.metrics.mean_distance, single_ok) +
                 Fmt(" %.4f |", coded.metrics.mean_distance);
      rows[2] += cell(" %.4f |", single.metrics.max_distance, single_ok) +
                 Fmt(" %.4f |", coded.metrics.max_distance);
      rows[3] += cell(" %.3f |", single.metrics.mean_deg, single_ok) +
                 Fmt(" %.3f |", coded.metrics.mean_deg);
      rows[4] += cell(" %.1f |", single.metrics.coverage_percent, single_ok) +
                 Fmt(" %.1f |", coded.metrics.coverage_percent);
      rows[5] += cell(" %.0f |", single.images, single_ok) +
                 Fmt(" %.0f |", coded.images);
    }
    out += header + "\n" + sep + "\n";
    for (const auto& r : rows) out += r + "\n";
    out += "\n";
    const int g = o.large_grid;
    out += "### Tables 6.4/6.5: " + std::to_string(g * g) +
           " lights, codification\n\n" + MetricsHeader();
    struct Row {
      ModelType type;
      bool filtered;
      const char* label;
    };
    const Row table[] = {
        {ModelType::kCoded, false, "binary, 13 patterns, not filtered"},
        {ModelType::kCoded, true, "binary, 13 patterns, bilateral filtered"},
        {ModelType::kCodedComplements, false,
         "binary + complements, 26, not filtered"},
        {ModelType::kCodedComplements, true,
         "binary + complements, 26, bilateral filtered"},
        {ModelType::kGray, false, "Gray, 13 patterns, not filtered"},
        {ModelType::kGrayComplements, false,
         "Gray + complements, 26, not filtered"},
        {ModelType::kGrayComplements, true,
         "Gray + complements, 26, bilateral filtered"},
    };
    for (const Row& row : table) {
      const ExperimentResult r =
          run(sample, {row.type, g, g, RecoveryMethod::kCodify, row.filtered},
              row.label);
      std::string label = row.label;
      if (g != 64) label += " (" + std::to_string(r.images) + " images)";
      out += MetricsRow(label, r.metrics);
    }
    out += MetricsRow(
        "light-grid floor (true reflection snapped to its block centre)",
        FloorMetrics(sample, g, g, o));
    out += "\n";
  }
  return out;
}

}  // namespace mesoscan
