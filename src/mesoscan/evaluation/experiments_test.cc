#include "mesoscan/evaluation/experiments.h"

#include <gtest/gtest.h>

#include "mesoscan/evaluation/model_comparison.h"

namespace mesoscan {
namespace {

ExperimentOptions Small() {
  ExperimentOptions o;
  o.setup.camera_width = 96;
  o.setup.camera_height = 72;
  return o;
}

// The target for the thesis's method done right: near the light
// grid's floor (each true reflection snapped to its block centre), >= 95 % of
// the pixels that see a screen, no normal more than 5 degrees off, and
// glossy spill off the screens rejected. 4096 lights as in tables 6.4/6.5 on
// a small image. The mean stays within 1.6x of the floor here; the
// target's 1.5x is met at 640 x 480 (1.45-1.48x, docs/experiments.md) but only
// just: n = 200 lobes are about 4 light rows wide.
TEST(ExperimentsTest, GrayComplementsNearTheLightGridFloor) {
  const ExperimentOptions o = Small();
  for (const char* sample : {"wall", "bumps", "coin"}) {
    const Metrics floor = FloorMetrics(sample, 64, 64, o);
    const ExperimentResult r = RunExperiment(
        sample,
        {ModelType::kGrayComplements, 64, 64, RecoveryMethod::kCodify, false},
        o);
    EXPECT_EQ(r.images, 26);
    EXPECT_LE(r.metrics.mean_deg, 1.6 * floor.mean_deg) << sample;
    EXPECT_GE(r.metrics.coverage_percent, 95.0) << sample;
    EXPECT_EQ(r.metrics.wrong, 0) << sample;
    EXPECT_LE(r.metrics.off_screen, 0.08 * r.metrics.recovered) << sample;
  }
}

TEST(ExperimentsTest, ScreenPoseErrorsShowInTheNormals) {
  // A screen believed off by 5 mm moves every light by 5 mm, a fraction of a
  // degree of light direction at 300-500 mm; it adds to the light grid's own
  // error (in random directions), so the mean grows by less than that, but
  // it grows, and more for larger errors.
  const ExperimentOptions o = Small();
  ExperimentCase c{ModelType::kGrayComplements, 64, 64, RecoveryMethod::kCodify,
                   false};
  const double exact = RunExperiment("wall", c, o).metrics.mean_deg;
  c.screen_error.translation() = Eigen::Vector3d(1, 0, 0);
  const double one_mm = RunExperiment("wall", c, o).metrics.mean_deg;
  c.screen_error.translation() = Eigen::Vector3d(5, 0, 0);
  const double five_mm = RunExperiment("wall", c, o).metrics.mean_deg;
  EXPECT_GT(one_mm, exact);
  EXPECT_GT(five_mm, one_mm + 0.05);
  EXPECT_LT(five_mm, exact + 1.0);
}

TEST(ExperimentsTest, GrayBeatsBinaryAtStripeEdges) {
  // Binary codes misread at stripe edges (0111 vs 1000) and land far away.
  const ExperimentOptions o = Small();
  const ExperimentResult binary = RunExperiment(
      "bumps", {ModelType::kCoded, 64, 64, RecoveryMethod::kCodify, false}, o);
  const ExperimentResult gray = RunExperiment(
      "bumps", {ModelType::kGray, 64, 64, RecoveryMethod::kCodify, false}, o);
  EXPECT_LT(gray.metrics.mean_deg, 0.7 * binary.metrics.mean_deg);
  EXPECT_LT(gray.metrics.max_deg, binary.metrics.max_deg);
}

TEST(ExperimentsTest, CodedMatchesTheOriginalTechnique) {
  // Thesis 6.3: codification sees at least what the N single-source images
  // see (more here: it needs no single light to pass the threshold t).
  const ExperimentOptions o = Small();
  const ExperimentResult single = RunExperiment(
      "bumps", {ModelType::kSingle, 8, 8, RecoveryMethod::kSingle, false}, o);
  const ExperimentResult coded = RunExperiment(
      "bumps", {ModelType::kGray, 8, 8, RecoveryMethod::kCodify, false}, o);
  EXPECT_EQ(single.images, 64);
  EXPECT_EQ(coded.images, 7);
  EXPECT_GE(coded.metrics.coverage_percent,
            single.metrics.coverage_percent - 2.0);
  EXPECT_LE(coded.metrics.mean_deg, 1.3 * single.metrics.mean_deg);
}

}  // namespace
}  // namespace mesoscan

namespace mesoscan {
namespace {

TEST(ModelComparisonTest, PhaseShiftBeatsBlockCodesOnAMirror) {
  // 96x72 mirror bumps: block codes are limited by their blocks (Gray +
  // complements at 64 x 64 lights: ~1 degree per block); phase shifting
  // is not quantised. A point footprint: a 96x72 pixel spans 0.5 mm of a
  // bump, and its mean reflection is not the centre's normal (docs/beyond.md).
  ModelComparisonOptions o;
  o.render.footprint_samples = 1;
  o.setup.camera_width = 96;
  o.setup.camera_height = 72;
  o.mirror_samples = {"bumps"};
  o.glossy_samples.clear();
  o.plastic_samples.clear();
  const std::string table = RunModelComparison(o);
  auto mean_of = [&](const std::string& label) {
    const std::size_t at = table.find(label);
    EXPECT_NE(at, std::string::npos) << label;
    // | sample | model | images | mean deg | ...
    std::size_t bar = table.find('|', at);
    bar = table.find('|', bar + 1);
    return std::stod(table.substr(bar + 1));
  };
  const double gray = mean_of("Gray + complements, 64 x 64 lights");
  const double phase = mean_of("phase shift 4096/256/32 px x 4");
  EXPECT_LT(phase, 0.25 * gray);
  EXPECT_LT(phase, 0.1);
}

}  // namespace
}  // namespace mesoscan
