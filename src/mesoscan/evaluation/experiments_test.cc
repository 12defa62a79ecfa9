#include "mesoscan/evaluation/experiments.h"

#include <gtest/gtest.h>

namespace mesoscan {
namespace {

ExperimentOptions Small() {
  ExperimentOptions o;
  o.setup.camera_width = 96;
  o.setup.camera_height = 72;
  return o;
}

// The target for the thesis's method done right: within 1.5x of the
// light grid's floor, >= 95 % of the pixels that see a screen, no normal
// more than 5 degrees off. 16x16 lights keep the test fast; the 64x64 numbers
// are in docs/experiments.md.
TEST(ExperimentsTest, GrayComplementsReachTheLightGridFloor) {
  const ExperimentOptions o = Small();
  for (const char* sample : {"wall", "bumps", "coin"}) {
    const Metrics floor = FloorMetrics(sample, 16, 16, o);
    const ExperimentResult r =
        RunExperiment(sample, {ModelType::kGrayComplements, 16, 16, RecoveryMethod::kCodify, false}, o);
    EXPECT_EQ(r.images, 18);
    EXPECT_LE(r.metrics.mean_deg, 1.5 * floor.mean_deg) << sample;
    EXPECT_GE(r.metrics.coverage_percent, 95.0) << sample;
    EXPECT_EQ(r.metrics.wrong, 0) << sample;
  }
}

TEST(ExperimentsTest, CodedMatchesTheOriginalTechnique) {
  // Thesis 6.3: codification sees what the N single-source images see.
  const ExperimentOptions o = Small();
  const ExperimentResult single =
      RunExperiment("bumps", {ModelType::kSingle, 8, 8, RecoveryMethod::kSingle, false}, o);
  const ExperimentResult coded =
      RunExperiment("bumps", {ModelType::kGray, 8, 8, RecoveryMethod::kCodify, false}, o);
  EXPECT_EQ(single.images, 64);
  EXPECT_EQ(coded.images, 7);
  EXPECT_NEAR(coded.metrics.coverage_percent, single.metrics.coverage_percent, 5.0);
  EXPECT_LE(coded.metrics.mean_deg, 1.3 * single.metrics.mean_deg);
}

}  // namespace
}  // namespace mesoscan
