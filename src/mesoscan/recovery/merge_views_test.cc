#include "mesoscan/recovery/merge_views.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/simulation/samples.h"
#include "mesoscan/simulation/simulated_capture.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

// The thesis's two-screen setup, its screens turned about the sample point
// (the camera's y axis through it) by `degrees`: the sample stage with its
// camera tilted in front of the screens, in the camera's frame.
mesoscan::Setup View(double degrees) {
  TwoScreenOptions o;
  o.camera_width = 96;
  o.camera_height = 72;
  mesoscan::Setup setup = MakeTwoScreenSetup(o);
  const Eigen::Isometry3d turn =
      Eigen::Translation3d(setup.sample.point) *
      Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitY()) *
      Eigen::Translation3d(-setup.sample.point);
  for (Screen& s : setup.screens)
    s.camera_from_screen = turn * s.camera_from_screen;
  return setup;
}

double AngleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(a.dot(b), -1.f, 1.f)) * 180 / M_PI;
}

// Two views of the coin whose tilt ranges differ, phase-shift decoded: the
// merge covers more than either; each of its normals is one view's, so no
// pixel is worse than both views; where both have a normal, the best-lit
// choice is more accurate on average than either view alone (each view's
// error there, about 1 degree at this size, is mostly the base-plane
// assumption on the coin's relief, which differs between the views).
TEST(MergeViewsTest, TwoViewsCoverMoreThanEitherAndNoPixelIsWorse) {
  const fs::path dir = FreshTempDir("merge_views");
  const Model model = CreatePhaseShiftModel({4096, 256, 32}, 4);
  const std::unique_ptr<Sample> coin = MakeBuiltInSample("coin");
  std::vector<fs::path> captures;
  for (double degrees : {0.0, 18.0}) {
    captures.push_back(dir / ("view" + std::to_string(int(degrees))));
    WriteSimulatedCapture(captures.back(), View(degrees), model, *coin,
                          SimulateOptions());
  }
  const MergedViews m = MergeCaptures(captures, RecoverOptions(), {});
  const NormalMap truth = ReadNormalsNpy(captures[0] / "truth" / "normals.npy");
  std::vector<Recovery> single;
  for (const fs::path& c : captures)
    single.push_back(RecoverCapture(c, RecoverOptions()));
  ASSERT_EQ(m.count.size(), 2u);
  EXPECT_GT(m.merged_count, m.count[0] * 1.1);
  EXPECT_GT(m.merged_count, m.count[1] * 1.1);
  EXPECT_EQ(m.won[0] + m.won[1], m.merged_count);
  long both = 0;
  double sum_a = 0, sum_b = 0, sum_m = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Eigen::Vector3f& n = m.merged.normals.data()[i];
    const Eigen::Vector3f& a = single[0].normals.data()[i];
    const Eigen::Vector3f& b = single[1].normals.data()[i];
    EXPECT_EQ(HasNormal(n), HasNormal(a) || HasNormal(b));
    if (!HasNormal(n)) {
      EXPECT_EQ(m.view.data()[i], 0);
      continue;
    }
    const Eigen::Vector3f& from = m.view.data()[i] == 1 ? a : b;
    EXPECT_EQ(n, from);  // one view's normal, unchanged
    if (!HasNormal(a) || !HasNormal(b) || !HasNormal(truth.data()[i])) continue;
    ++both;
    sum_a += AngleDeg(a, truth.data()[i]);
    sum_b += AngleDeg(b, truth.data()[i]);
    sum_m += AngleDeg(n, truth.data()[i]);
  }
  EXPECT_GT(both, 50);
  // Measured: 1.247 and 1.079 degrees for the views, 0.983 merged.
  EXPECT_LT(sum_m, std::min(sum_a, sum_b));
  WriteMergedViews(dir / "merged", m);
  EXPECT_TRUE(fs::exists(dir / "merged" / "normals.npy"));
  const Plane<uint8_t> view = ReadGray8(dir / "merged" / "view.png");
  EXPECT_EQ(view.data()[0], m.view.data()[0]);
}

TEST(MergeViewsTest, ViewsThatSeeOtherPointsAreRefusedByName) {
  const fs::path dir = FreshTempDir("merge_refused");
  const Model model = CreateModel(ModelType::kGrayComplements, 8, 8);
  const std::unique_ptr<Sample> flat = MakeBuiltInSample("flat");
  const mesoscan::Setup base = View(0);
  mesoscan::Setup moved = base;
  moved.sample.point.z() += 5;  // the sample moved relative to the camera
  TwoScreenOptions small;
  small.camera_width = 48;
  small.camera_height = 36;
  WriteSimulatedCapture(dir / "a", base, model, *flat, SimulateOptions());
  WriteSimulatedCapture(dir / "b", moved, model, *flat, SimulateOptions());
  WriteSimulatedCapture(dir / "c", MakeTwoScreenSetup(small), model, *flat,
                        SimulateOptions());
  for (const char* other : {"b", "c"}) {
    try {
      MergeCaptures({dir / "a", dir / other}, RecoverOptions(), {});
      ADD_FAILURE() << "merged " << other;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find((dir / other).string()),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(MergeCaptures({dir / "a"}, RecoverOptions(), {}), InputError);
}

}  // namespace
}  // namespace mesoscan
