#include "mesoscan/acquisition/capture.h"

#include <gtest/gtest.h>

#include <atomic>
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

// The hardware-free rig of these tests: the small setup, a recording display
// and the simulator photographing mirror bumps through it.
struct SimulatedRig {
  mesoscan::Setup setup = SmallSetup();
  RecordingDisplay display;
  SimulatedCamera camera{setup, MakeBuiltInSample("bumps"), MirrorOptions(),
                         display};
};

CaptureOptions NoSettle() {
  CaptureOptions o;
  o.settle = std::chrono::milliseconds(0);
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
  SimulatedRig rig;
  auto& [setup, display, camera] = rig;
  const Model model = CreatePhaseShiftModel({4096, 256, 32}, 4);
  CaptureOptions o = NoSettle();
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
  SimulatedRig rig;
  auto& [setup, display, camera] = rig;
  const Model model = CreateModel(ModelType::kGrayComplements, 8, 8);
  CaptureOptions o = NoSettle();
  FlakyCamera flaky(&camera, 5);
  EXPECT_THROW(CaptureScan(dir, model, setup, &display, &flaky, o), InputError);
  EXPECT_FALSE(fs::exists(dir / "manifest.json"));
  EXPECT_TRUE(fs::exists(dir / "pattern_0002.png"));  // 5th frame kept
  EXPECT_FALSE(fs::exists(dir / "pattern_0003.png"));
  EXPECT_THROW(RecoverCapture(dir, RecoverOptions()), InputError);
  // The callback sees each frame taken now, in order, with its photo.
  std::vector<CaptureStep> steps;
  std::vector<uint16_t> first_values;
  o.on_frame = [&](const CaptureStep& step) {
    steps.push_back(step);
    first_values.push_back((*step.photo)(0, 0));
  };
  const CaptureReport report =
      CaptureScan(dir, model, setup, &display, &camera, o);
  ASSERT_EQ(static_cast<int>(steps.size()), report.taken);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    EXPECT_EQ(steps[i].frame, 5 + static_cast<int>(i));
    EXPECT_EQ(steps[i].frames, model.num_patterns() + 2);
    EXPECT_GE(steps[i].seconds_left, 0);
    EXPECT_EQ(first_values[i], ReadIntensity(dir / steps[i].file)(0, 0));
  }
  EXPECT_EQ(steps.back().seconds_left, 0);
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

// progress.json round-trips; a torn one means "not begun"; one of another
// model or of the wrong JSON types is refused naming the file.
TEST(CaptureTest, ABadProgressFileIsNamed) {
  const fs::path dir = FreshTempDir("capture_progress");
  const Model model = CreateModel(ModelType::kGray, 4, 4);
  CaptureProgress p;
  p.done = {"black.png", "white.png"};
  p.times["black.png"] = "2026-12-16T10:00:00Z";
  p.exposure = 0.5;
  WriteCaptureProgress(dir / "progress.json", model, p);
  const CaptureProgress back =
      ReadCaptureProgress(dir / "progress.json", model);
  EXPECT_EQ(back.done, p.done);
  EXPECT_EQ(back.times, p.times);
  EXPECT_EQ(back.exposure, p.exposure);
  WriteTextFile(dir / "progress.json", "{\"model\": \"gr");
  EXPECT_TRUE(ReadCaptureProgress(dir / "progress.json", model).done.empty());
  const std::string name = "\"model\": \"" + model.name + "\", \"patterns\": " +
                           std::to_string(model.num_patterns());
  for (const std::string& bad : std::vector<std::string>{
           "[1, 2]", "{\"model\": 3}", "{" + name + ", \"done\": 7}",
           "{" + name + ", \"done\": [1]}", "{" + name + ", \"times\": []}",
           "{" + name + ", \"exposure\": -1}",
           std::string("{\"model\": \"other\", \"patterns\": 5}")}) {
    WriteTextFile(dir / "progress.json", bad);
    try {
      ReadCaptureProgress(dir / "progress.json", model);
      FAIL() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("progress.json"), std::string::npos)
          << e.what();
    }
  }
}

// A disk that fails while the 6th frame is written (here: its name is taken
// by a folder, which fails even for root): a clear error naming the file,
// the 5 frames before it kept, and a resume once the disk is fixed.
TEST(CaptureTest, AWriteFailureKeepsWhatWasTakenAndResumes) {
  const fs::path dir = FreshTempDir("capture_disk");
  SimulatedRig rig;
  auto& [setup, display, camera] = rig;
  const Model model = CreateModel(ModelType::kGray, 4, 4);
  CaptureOptions o = NoSettle();
  fs::create_directories(dir / "pattern_0003.png" / "blocker");
  try {
    CaptureScan(dir, model, setup, &display, &camera, o);
    FAIL() << "a failed write went unnoticed";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("pattern_0003.png"), std::string::npos) << m;
    EXPECT_NE(m.find("5 frames kept"), std::string::npos) << m;
  }
  EXPECT_FALSE(fs::exists(dir / "manifest.json"));
  for (const auto& e : fs::directory_iterator(dir))  // no temporaries left
    EXPECT_NE(e.path().filename().string().rfind(".tmp", 0), 0u) << e.path();
  fs::remove_all(dir / "pattern_0003.png");
  const CaptureReport report =
      CaptureScan(dir, model, setup, &display, &camera, o);
  EXPECT_EQ(report.resumed, 5);
  EXPECT_NO_THROW(RecoverCapture(dir, RecoverOptions()));
}

// Ctrl-C (or Escape on the display) between photos: a clear error, the
// photos kept, and the same call finishes the scan.
TEST(CaptureTest, AStopRequestKeepsThePhotosAndTheCaptureResumes) {
  const fs::path dir = FreshTempDir("capture_stop");
  SimulatedRig rig;
  auto& [setup, display, camera] = rig;
  const Model model = CreateModel(ModelType::kGray, 4, 4);
  std::atomic<bool> stop{false};
  // A camera that presses Ctrl-C on its 4th photo.
  class Pressing : public Camera16 {
   public:
    Pressing(Camera16* inner, std::atomic<bool>* stop)
        : inner_(inner), stop_(stop) {}
    Plane<uint16_t> Grab() override {
      if (++n_ == 4) *stop_ = true;
      return inner_->Grab();
    }
    std::string Describe() const override { return "pressing"; }

   private:
    Camera16* inner_;
    std::atomic<bool>* stop_;
    int n_ = 0;
  } pressing(&camera, &stop);
  CaptureOptions o = NoSettle();
  o.stop = &stop;
  try {
    CaptureScan(dir, model, setup, &display, &pressing, o);
    FAIL() << "a stop request did not stop the capture";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stopped after 4 of"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "manifest.json"));
  stop = false;
  const CaptureReport report =
      CaptureScan(dir, model, setup, &display, &camera, o);
  EXPECT_EQ(report.resumed, 4);
  EXPECT_TRUE(fs::exists(dir / "manifest.json"));
}

// A camera set 6x too bright (the highlights clip). Either auto exposure
// brings the white frame's highlights below saturation, or bracketing (3
// exposures 2 stops apart: 6x, 1.5x, 0.375x) recovers the clipped pixels
// from the shorter exposures; both scans must recover to 0.03 degree.
TEST(CaptureTest, AutoExposureOrBracketingRescuesAnOverexposedCamera) {
  const Model model = CreatePhaseShiftModel({4096, 256, 32}, 4);
  class TooBright : public Camera16 {
   public:
    explicit TooBright(SimulatedCamera* inner) : inner_(inner) {
      inner_->SetExposure(6);
    }
    Plane<uint16_t> Grab() override { return inner_->Grab(); }
    std::string Describe() const override { return inner_->Describe(); }
    double SetExposure(double r) override {
      return inner_->SetExposure(6 * r) / 6;
    }

   private:
    SimulatedCamera* inner_;
  };
  enum Rescue { kNone, kAutoExposure, kBracket };
  for (const Rescue rescue : {kNone, kAutoExposure, kBracket}) {
    const fs::path dir =
        FreshTempDir("capture_rescue" + std::to_string(rescue));
    SimulatedRig rig;
    TooBright bright(&rig.camera);
    CaptureOptions o = NoSettle();
    o.auto_exposure = rescue == kAutoExposure;
    o.bracket = rescue == kBracket ? 3 : 1;
    const CaptureReport report =
        CaptureScan(dir, model, rig.setup, &rig.display, &bright, o);
    if (rescue == kNone) {  // the highlights clip
      EXPECT_GT(report.saturated, 0.01);
      continue;
    }
    // Bracketed frames are on the shortest exposure's scale: no clipping.
    EXPECT_LT(report.saturated, 0.001);
    if (rescue == kBracket)
      EXPECT_EQ(report.exposure, 1);
    else
      EXPECT_LT(report.exposure, 1.0 / 6 * 1.2);
    const Recovery r = RecoverCapture(dir, RecoverOptions());
    long n = 0;
    const double mean =
        MeanDegrees(r.normals, rig.camera.renderer().truth_normals(), &n);
    EXPECT_GT(n, 500) << "rescue " << rescue;
    EXPECT_LT(mean, 0.03) << "rescue " << rescue;
  }
  CaptureOptions o;
  o.bracket = 0;
  EXPECT_THROW(o.Check(), InputError);
}

TEST(CaptureTest, FolderCameraTakesNewFilesInOrderAndTimesOut) {
  const fs::path dir = FreshTempDir("capture_folder");
  Plane<uint16_t> old_photo(4, 3, 100), a(4, 3, 200), b(4, 3, 300);
  WriteGray16(dir / "IMG_0001.png", old_photo);  // there before: ignored
  std::FILE* prompts = std::tmpfile();
  FolderCamera camera(dir, std::chrono::milliseconds(300), nullptr, prompts);
  WriteGray16(dir / "IMG_0003.png", b);
  WriteGray16(dir / "IMG_0002.png", a);
  EXPECT_EQ(camera.Grab()(0, 0), 200);
  EXPECT_EQ(camera.Grab()(0, 0), 300);
  // The user was asked for photos 1 and 2 (the old file does not count).
  std::rewind(prompts);
  char line[512];
  ASSERT_TRUE(std::fgets(line, sizeof(line), prompts));
  EXPECT_NE(std::string(line).find("take photo 1 now"), std::string::npos);
  ASSERT_TRUE(std::fgets(line, sizeof(line), prompts));
  EXPECT_NE(std::string(line).find("take photo 2 now"), std::string::npos);
  try {
    camera.Grab();
    ADD_FAILURE() << "no photo, yet Grab returned";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no new photo"), std::string::npos);
  }
  std::fclose(prompts);  // only now: the camera prints to it
  EXPECT_THROW(FolderCamera(dir / "missing", std::chrono::milliseconds(1)),
               InputError);
  CaptureOptions o;
  o.average = 0;
  EXPECT_THROW(o.Check(), InputError);
}

}  // namespace
}  // namespace mesoscan
