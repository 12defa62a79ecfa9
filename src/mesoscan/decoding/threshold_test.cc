#include "mesoscan/decoding/threshold.h"

#include <gtest/gtest.h>

#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

TEST(ThresholdTest, ThresholdAndRange) {
  Plane<float> image(4, 1);
  image(0, 0) = 0.05f;
  image(1, 0) = 0.3f;
  image(2, 0) = 0.8f;
  image(3, 0) = 0.9f;
  ThresholdOptions options;
  options.threshold = 0.2;
  Plane<float> f = SpecularityField(image.View(), options);
  EXPECT_EQ(f(0, 0), 0.f);
  EXPECT_EQ(f(1, 0), 0.3f);
  EXPECT_EQ(f(3, 0), 0.9f);
  options.range = 0.15;  // keep [0.75, 0.9]
  f = SpecularityField(image.View(), options);
  EXPECT_EQ(f(1, 0), 0.f);
  EXPECT_EQ(f(2, 0), 0.8f);
  EXPECT_EQ(f(3, 0), 0.9f);
}

TEST(ThresholdTest, RejectsBadOptions) {
  ThresholdOptions o;
  o.threshold = -0.1;
  EXPECT_THROW(o.Check(), InputError);
  o = {};
  o.range = 0;
  EXPECT_THROW(o.Check(), InputError);
}

}  // namespace
}  // namespace mesoscan
