#include "mesoscan/evaluation/calibration_experiments.h"

#include <gtest/gtest.h>

#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

// A small run: noise-free corners give a zero error in every mirror row, so
// the table's first noise column must read 0.000 deg for all seven rows.
TEST(CalibrationExperimentsTest, NoiseFreeRowsAreExact) {
  CalibrationNoiseOptions o;
  o.corner_noise_px = {0.0};
  o.trials = 1;
  o.ball_trials = 0;
  const std::string table = RunCalibrationNoiseExperiments(o);
  int rows = 0;
  for (std::size_t at = table.find("| 0.0 | 0.000 | 0.000 | 0.00 | 0.00 |");
       at != std::string::npos;
       at = table.find("| 0.0 | 0.000 | 0.000 | 0.00 | 0.00 |", at + 1))
    ++rows;
  EXPECT_EQ(rows, 7) << table;
  o.trials = 0;
  EXPECT_THROW(RunCalibrationNoiseExperiments(o), InputError);
}

}  // namespace
}  // namespace mesoscan
