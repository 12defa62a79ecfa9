#include "mesoscan/acquisition/exposure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include "mesoscan/acquisition/display_check.h"
#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;
using Ms = std::chrono::milliseconds;

// A linear sensor looking at a ramp of radiance 0 ... `peak` (full scale at
// relative exposure 1 is radiance 1), clipped at 65535.
class RampCamera : public Camera16 {
 public:
  RampCamera(double peak, bool settable) : peak_(peak), settable_(settable) {}
  Plane<uint16_t> Grab() override {
    Plane<uint16_t> out(100, 50);
    for (int i = 0; i < 5000; ++i)
      out.data()[i] = static_cast<uint16_t>(std::min(
          65535.0, std::round(peak_ * i / 4999.0 * relative_ * 65535)));
    return out;
  }
  std::string Describe() const override { return "ramp"; }
  double SetExposure(double relative) override {
    if (!settable_) return 0;
    relative_ = relative;
    return relative;
  }

 private:
  double peak_;
  bool settable_;
  double relative_ = 1;
};

std::vector<Plane<uint8_t>> WhiteScreen() {
  std::vector<Plane<uint8_t>> out;
  out.emplace_back(4, 4, 255);
  return out;
}

TEST(ExposureTest, PercentileOfARamp) {
  Plane<uint16_t> ramp(1000, 1);
  for (int i = 0; i < 1000; ++i) ramp.data()[i] = static_cast<uint16_t>(i * 10);
  EXPECT_EQ(Percentile(ramp, 0.5), 5000);
  EXPECT_EQ(Percentile(ramp, 0.999), 9990);
  EXPECT_EQ(Percentile(ramp, 0.0), 0);
}

// Highlights 5x over full scale: auto exposure must find an exposure with
// the 99.9th percentile in [60 %, 90 %], i.e. a relative exposure in
// [0.6, 0.9] / (5 * 0.999).
TEST(ExposureTest, HistogramAndSaturatedShareCountEveryPixel) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> level(0, 65535);
  Plane<uint16_t> image(97, 31);
  for (std::size_t i = 0; i < image.size(); ++i)
    image.data()[i] = static_cast<uint16_t>(level(rng));
  image.data()[0] = 65535;  // the top bin
  image.data()[1] = 0;
  for (int bins : {1, 16, 256}) {
    const std::vector<long> h = LevelHistogram(image, bins);
    ASSERT_EQ(static_cast<int>(h.size()), bins);
    long total = 0, saturated = 0;
    for (long c : h) total += c;
    EXPECT_EQ(total, static_cast<long>(image.size()));
    for (std::size_t i = 0; i < image.size(); ++i)
      saturated += image.data()[i] >= 0.98 * 65535;
    EXPECT_DOUBLE_EQ(SaturatedShare(image), double(saturated) / image.size());
    // Each pixel in the band of its level.
    long in_first = 0;
    for (std::size_t i = 0; i < image.size(); ++i)
      in_first += image.data()[i] < 65536 / bins;
    EXPECT_EQ(h[0], in_first);
  }
}

TEST(ExposureTest, AutoExposureBringsSaturatedHighlightsIntoRange) {
  for (double peak : {5.0, 0.05}) {  // over- and under-exposed
    RampCamera camera(peak, true);
    RecordingDisplay display;
    const AutoExposureResult r =
        AutoExpose(&display, WhiteScreen(), &camera, AutoExposureOptions{});
    EXPECT_TRUE(r.converged) << peak;
    EXPECT_GE(r.level, 0.6);
    EXPECT_LE(r.level, 0.9);
    EXPECT_NEAR(r.relative * peak * 0.999, r.level, 1e-3);
    EXPECT_LE(r.steps, 4);
    EXPECT_EQ(display.count(), 1);
  }
  RampCamera fixed(5.0, false);
  RecordingDisplay display;
  EXPECT_THROW(
      AutoExpose(&display, WhiteScreen(), &fixed, AutoExposureOptions{}),
      InputError);
}

// Three exposures (1, 1/4, 1/16) of radiance up to 12x full scale: the
// merge recovers the radiance on the 1/16 scale everywhere, to within the
// rounding of the exposure that measured it (1/16 of a level plus half).
TEST(ExposureTest, BracketMergeIsLinearAcrossSaturation) {
  const std::vector<double> exposures = {1, 0.25, 0.0625};
  std::vector<Plane<uint16_t>> photos;
  for (double e : exposures) {
    RampCamera camera(12.0, true);
    camera.SetExposure(e);
    photos.push_back(camera.Grab());
  }
  const Plane<uint16_t> merged = MergeBracket(photos, exposures);
  double worst = 0;
  for (int i = 0; i < 5000; ++i) {
    const double truth = 12.0 * i / 4999.0 * 0.0625 * 65535;
    worst = std::max(worst, std::abs(merged.data()[i] - truth));
  }
  EXPECT_LT(worst, 1.0);
  // Saturated in every photo: the shortest's value.
  std::vector<Plane<uint16_t>> all_high;
  for (int k = 0; k < 3; ++k) all_high.emplace_back(1, 1, 65535 - k);
  EXPECT_EQ(MergeBracket(all_high, exposures)(0, 0), 65533);
}

// A display whose camera sees the new pattern only `lag` after Show: the
// measured settle time must cover the lag, and not by much.
class LaggyRig : public Display, public Camera16 {
 public:
  explicit LaggyRig(Ms lag) : lag_(lag) {}
  void Show(const std::vector<Plane<uint8_t>>& s) override {
    previous_ = current_;
    current_ = s[0].data()[0];
    shown_ = std::chrono::steady_clock::now();
  }
  Plane<uint16_t> Grab() override {
    std::this_thread::sleep_for(Ms(5));  // a frame's exposure
    const bool late = std::chrono::steady_clock::now() - shown_ < lag_;
    const int v = late ? previous_ : current_;
    return Plane<uint16_t>(8, 8, static_cast<uint16_t>(1000 + 200 * v));
  }
  std::string Describe() const override { return "laggy"; }

 private:
  Ms lag_;
  int previous_ = 0, current_ = 0;
  std::chrono::steady_clock::time_point shown_;
};

TEST(DisplayCheckTest, SettleTimeCoversTheDisplaysLag) {
  TwoScreenOptions so;
  so.camera_width = 8;
  so.camera_height = 8;
  const mesoscan::Setup setup = MakeTwoScreenSetup(so);
  DisplayCheckOptions o;
  o.steady = Ms(200);
  for (int lag : {0, 120}) {
    LaggyRig rig{Ms(lag)};
    const Ms settle = MeasureSettle(&rig, &rig, setup, o);
    EXPECT_GE(settle.count(), lag) << lag;
    EXPECT_LE(settle.count(), lag * 1.25 + 40) << lag;
  }
  // A camera that never sees the change.
  LaggyRig never{Ms(100000)};
  o.timeout = Ms(300);
  EXPECT_THROW(MeasureSettle(&never, &never, setup, o), InputError);
}

// Through the simulator (a flat mirror reflects the screens): the fitted
// gamma and black level are the renderer's display model, so they must
// come back for two different displays.
TEST(DisplayCheckTest, ResponseRecoversTheSimulatedDisplaysGammaAndBlack) {
  TwoScreenOptions so;
  so.camera_width = 48;
  so.camera_height = 36;
  const mesoscan::Setup setup = MakeTwoScreenSetup(so);
  for (double gamma : {2.2, 1.8}) {
    RenderOptions ro;
    ro.perfect_mirror = true;
    ro.footprint_samples = 1;
    ro.noise_sigma = 0.001;
    ro.display_gamma = gamma;
    ro.black_level = 0.02;
    RecordingDisplay display;
    SimulatedCamera camera(setup, MakeBuiltInSample("flat"), ro, display);
    DisplayCheckOptions o;
    o.levels = 9;
    o.average = 1;
    const DisplayProfile p =
        MeasureResponse(&display, &camera, setup, Ms(0), o);
    EXPECT_NEAR(p.gamma, gamma, 0.03);
    EXPECT_NEAR(p.black_to_white, 0.02, 0.003);
    EXPECT_GT(p.pixels, 100);
    ASSERT_EQ(p.levels.size(), 9u);
    EXPECT_NEAR(p.response[4], std::pow(p.levels[4] / 255.0, gamma), 0.01);
  }
}

TEST(DisplayCheckTest, ProfileRoundTripAndBadFiles) {
  const fs::path dir = FreshTempDir("display_profile");
  DisplayProfile p;
  p.levels = {0, 128, 255};
  p.response = {0, 0.21, 1};
  p.gamma = 2.25;
  p.black_to_white = 0.015;
  p.pixels = 1234;
  p.settle_ms = 180;
  WriteDisplayProfile(dir / "display.json", p);
  const DisplayProfile q = ReadDisplayProfile(dir / "display.json");
  EXPECT_EQ(q.levels, p.levels);
  EXPECT_DOUBLE_EQ(q.gamma, 2.25);
  EXPECT_EQ(q.settle_ms, 180);
  WriteTextFile(dir / "bad.json", "{\"levels\": [0, 255]}");
  EXPECT_THROW(ReadDisplayProfile(dir / "bad.json"), InputError);
  EXPECT_THROW(ReadDisplayProfile(dir / "missing.json"), InputError);
  p.gamma = 40;
  WriteDisplayProfile(dir / "odd.json", p);
  EXPECT_THROW(ReadDisplayProfile(dir / "odd.json"), InputError);
}

}  // namespace
}  // namespace mesoscan
