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
    // ... with that view's error estimate.
    const Recovery& won = single[m.view.data()[i] - 1];
    EXPECT_EQ(m.merged.errors.within.data()[i], won.errors.within.data()[i]);
    EXPECT_EQ(m.merged.errors.rms_deg.data()[i], won.errors.rms_deg.data()[i]);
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
  EXPECT_TRUE(fs::exists(dir / "merged" / "within_1deg.png"));
  const Plane<uint8_t> view = ReadGray8(dir / "merged" / "view.png");
  EXPECT_EQ(view.data()[0], m.view.data()[0]);
}

// Slopes up to 15 degrees that change by under a degree per pixel at the
// test's size, so that nearest-pixel resampling costs little.
class Ripple : public HeightFieldSample {
 public:
  double HeightAt(double u, double v) const override {
    const double k = 2 * M_PI / 50;  // a 50 mm wavelength
    return 2.1 * std::cos(k * u) * std::cos(k * v);
  }
};

// The sample tilted toward a laptop's screen by two angles, the camera
// fixed: the second view is registered to the first through the sample
// frames. Its normals, turned back into the first view's frame, agree with
// the first view's truth as closely as with its own (nearest-pixel
// resampling adds at most a pixel's relief); the merge covers more than
// either view.
TEST(MergeViewsTest, ViewsOfATiltedSampleAreRegistered) {
  const fs::path dir = FreshTempDir("merge_tilted");
  const Model model = CreateModel(ModelType::kGrayComplements, 64, 64);
  const Ripple ripple;
  CameraAboveScreenOptions o;
  o.camera_width = 128;
  o.camera_height = 96;
  std::vector<fs::path> captures;
  for (double tilt : {8.0, 22.0}) {
    o.sample_tilt_deg = tilt;
    captures.push_back(dir / ("tilt" + std::to_string(int(tilt))));
    WriteSimulatedCapture(captures.back(), MakeCameraAboveScreenSetup(o), model,
                          ripple, SimulateOptions());
  }
  const MergedViews m = MergeCaptures(captures, RecoverOptions(), {});
  const NormalMap truth = ReadNormalsNpy(captures[0] / "truth" / "normals.npy");
  const NormalMap truth1 =
      ReadNormalsNpy(captures[1] / "truth" / "normals.npy");
  const Recovery first = RecoverCapture(captures[0], RecoverOptions());
  const Recovery second = RecoverCapture(captures[1], RecoverOptions());
  const ViewRegistration reg =
      RegisterView(first.setup, second.setup, "second", 1e-6);
  ASSERT_FALSE(reg.identity);
  // Over the first view's pixels that see a normal of the second: the
  // registered truth against the first view's (nearest-pixel resampling of
  // the ripple: measured 0.19 degrees), the registered normals against the
  // first view's truth (0.58) and the second's own error there (0.54).
  double truth_gap = 0, registered = 0, own = 0, unregistered = 0;
  long count = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const int j = reg.source[i];
    if (j < 0 || !HasNormal(second.normals.data()[j])) continue;
    const Eigen::Vector3f n = reg.first_from_other * second.normals.data()[j];
    const Eigen::Vector3f t = reg.first_from_other * truth1.data()[j];
    truth_gap += AngleDeg(t, truth.data()[i]);
    registered += AngleDeg(n, truth.data()[i]);
    own += AngleDeg(second.normals.data()[j], truth1.data()[j]);
    unregistered += AngleDeg(second.normals.data()[j], truth.data()[i]);
    ++count;
  }
  ASSERT_GT(count, 2000);
  EXPECT_LT(truth_gap / count, 0.25);
  EXPECT_LT(registered / count, own / count + 0.1);
  // Without the turn back, the normals are off by the tilts' difference
  // (13.8 degrees).
  EXPECT_GT(unregistered / count, 10.0);
  // The merge covers more than either view (11738 pixels against 7934 and
  // 6720); its second-view normals are the registered ones.
  EXPECT_GT(m.merged_count, m.count[0] * 1.05);
  EXPECT_GT(m.merged_count, m.count[1] * 1.05);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (m.view.data()[i] != 2) continue;
    EXPECT_EQ(m.merged.normals.data()[i],
              Eigen::Vector3f(reg.first_from_other *
                              second.normals.data()[reg.source[i]]));
  }
}

TEST(MergeViewsTest, ViewsOfAnotherCameraAreRefusedByName) {
  const fs::path dir = FreshTempDir("merge_refused");
  const Model model = CreateModel(ModelType::kGrayComplements, 8, 8);
  const std::unique_ptr<Sample> flat = MakeBuiltInSample("flat");
  const mesoscan::Setup base = View(0);
  mesoscan::Setup zoomed = base;
  zoomed.camera.K(0, 0) *= 1.1;  // another focal length
  mesoscan::Setup away = base;
  away.sample.point.x() += 1e4;  // the sample out of the camera's view
  TwoScreenOptions small;
  small.camera_width = 48;
  small.camera_height = 36;
  WriteSimulatedCapture(dir / "a", base, model, *flat, SimulateOptions());
  WriteSimulatedCapture(dir / "b", zoomed, model, *flat, SimulateOptions());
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
  std::vector<mesoscan::View> views(2);
  for (mesoscan::View& v : views)
    v.recovery = RecoverCapture(dir / "a", RecoverOptions());
  views[1].name = "far";
  views[1].recovery.setup = away;
  try {
    MergeViews(views, {});
    ADD_FAILURE() << "merged a view that sees none of the sample";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("far", 0), 0u) << e.what();
  }
  EXPECT_THROW(MergeCaptures({dir / "a"}, RecoverOptions(), {}), InputError);
}

}  // namespace
}  // namespace mesoscan
