#include "mesoscan/acquisition/capture.h"

#include <gtest/gtest.h>

#include <fstream>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/illumination/phase_shift.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

mesoscan::Setup SmallSetup() {
  TwoScreenOptions o;
  o.camera_width = 64;
  o.camera_height = 48;
  return MakeTwoScreenSetup(o);
}

RenderOptions MirrorOptions() {
  RenderOptions o;
  o.perfect_mirror = true;
  o.footprint_samples = 1;
  o.noise_sigma = 0.002;
  return o;
}

// A camera that works `photos` times, then is "unplugged".
class FlakyCamera : public Camera16 {
 public:
  FlakyCamera(Camera16* inner, int photos) : inner_(inner), left_(photos) {}
  Plane<uint16_t> Grab() override {
    if (left_-- <= 0) throw InputError("camera: disconnected");
    return inner_->Grab();
  }
  std::string Describe() const override { return inner_->Describe(); }

 private:
  Camera16* inner_;
  int left_;
};

double MeanDegrees(const NormalMap& a, const NormalMap& b, long* n) {
  double sum = 0;
  *n = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (HasNormal(a.data()[i]) && HasNormal(b.data()[i])) {
      sum += std::acos(std::clamp(a.data()[i].dot(b.data()[i]), -1.f, 1.f)) *
             180 / M_PI;
      ++*n;
    }
  return *n ? sum / *n : 1e9;
}

TEST(CaptureTest, SimulatedCameraScanRecoversAccurateNormals) {
  // The whole loop with no hardware: show each pattern, photograph it with
  // the simulator, write the folder, recover. Phase shifting on mirror bumps
  // at a point footprint: the same 0.03 degree bound as the recovery tests.
  const fs::path dir = FreshTempDir("capture_sim");
  const mesoscan::Setup setup = SmallSetup();
  const Model model = CreatePhaseShiftModel({4096, 256, 32}, 4);
  RecordingDisplay display;
  SimulatedCamera camera(setup, MakeBuiltInSample("bumps"), MirrorOptions(),
                         display);
  CaptureOptions o;
  o.settle = std::chrono::milliseconds(0);
  const CaptureReport report =
      CaptureScan(dir, model, setup, &display, &camera, o);
  EXPECT_EQ(report.taken, 26);
  EXPECT_EQ(display.count(), 26);
  ASSERT_TRUE(fs::exists(dir / "manifest.json"));
  const Recovery r = RecoverCapture(dir, RecoverOptions());
  long n = 0;
  const double mean =
      MeanDegrees(r.normals, camera.renderer().truth_normals(), &n);
  EXPECT_GT(n, 500);
  EXPECT_LT(mean, 0.03);
}

TEST(CaptureTest, AnInterruptedCaptureResumesAndIsNeverTakenAsFinished) {
  const fs::path dir = FreshTempDir("capture_resume");
  const mesoscan::Setup setup = SmallSetup();
  const Model model = CreateModel(ModelType::kGrayComplements, 8, 8);
  RecordingDisplay display;
  SimulatedCamera camera(setup, MakeBuiltInSample("bumps"), MirrorOptions(),
                         display);
  CaptureOptions o;
  o.settle = std::chrono::milliseconds(0);
  FlakyCamera flaky(&camera, 5);
  EXPECT_THROW(CaptureScan(dir, model, setup, &display, &flaky, o), InputError);
  EXPECT_FALSE(fs::exists(dir / "manifest.json"));
  EXPECT_TRUE(fs::exists(dir / "pattern_0002.png"));  // 5th frame kept
  EXPECT_FALSE(fs::exists(dir / "pattern_0003.png"));
  EXPECT_THROW(RecoverCapture(dir, RecoverOptions()), InputError);
  const CaptureReport report =
      CaptureScan(dir, model, setup, &display, &camera, o);
  EXPECT_EQ(report.resumed, 5);
  EXPECT_EQ(report.taken, model.num_patterns() + 2 - 5);
  ASSERT_TRUE(fs::exists(dir / "manifest.json"));
  EXPECT_NO_THROW(RecoverCapture(dir, RecoverOptions()));
  // Another model into the same unfinished folder is refused.
  fs::remove(dir / "manifest.json");
  EXPECT_THROW(CaptureScan(dir, CreateModel(ModelType::kGray, 4, 4), setup,
                           &display, &camera, o),
               InputError);
}

TEST(CaptureTest, FolderCameraTakesNewFilesInOrderAndTimesOut) {
  const fs::path dir = FreshTempDir("capture_folder");
  Plane<uint16_t> old_photo(4, 3, 100), a(4, 3, 200), b(4, 3, 300);
  WriteGray16(dir / "IMG_0001.png", old_photo);  // there before: ignored
  FolderCamera camera(dir, std::chrono::milliseconds(300));
  WriteGray16(dir / "IMG_0003.png", b);
  WriteGray16(dir / "IMG_0002.png", a);
  EXPECT_EQ(camera.Grab()(0, 0), 200);
  EXPECT_EQ(camera.Grab()(0, 0), 300);
  try {
    camera.Grab();
    ADD_FAILURE() << "no photo, yet Grab returned";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no new photo"), std::string::npos);
  }
  EXPECT_THROW(FolderCamera(dir / "missing", std::chrono::milliseconds(1)),
               InputError);
  CaptureOptions o;
  o.average = 0;
  EXPECT_THROW(o.Check(), InputError);
}

}  // namespace
}  // namespace mesoscan
