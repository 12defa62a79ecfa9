// Each hardware fault a capture meets, injected on schedule: the folder
// never holds a corrupt or partial frame, the capture retakes or stops with
// what it took, the same call resumes, and recover refuses a folder with a
// missing or bad frame, naming it.
#include "mesoscan/acquisition/faults.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <random>
#include <thread>

#include "mesoscan/acquisition/capture.h"
#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/illumination/patterns.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

// A small two-screen rig photographing mirror bumps with room light (the
// black frame then has a level of its own, as real ones do).
struct Rig {
  Setup setup = [] {
    TwoScreenOptions o;
    o.camera_width = 64;
    o.camera_height = 48;
    return MakeTwoScreenSetup(o);
  }();
  RecordingDisplay display;
  SimulatedCamera camera{setup, MakeBuiltInSample("bumps"),
                         [] {
                           RenderOptions o;
                           o.perfect_mirror = true;
                           o.footprint_samples = 1;
                           o.noise_sigma = 0.002;
                           o.ambient = 0.05;
                           return o;
                         }(),
                         display};
};

CaptureOptions Quick() {
  CaptureOptions o;
  o.settle = std::chrono::milliseconds(0);
  o.retry_wait = std::chrono::milliseconds(0);
  return o;
}

const Model& TestModel() {
  static const Model model = CreateModel(ModelType::kGray, 4, 4);
  return model;
}

// Every frame file in `dir` decodes to the camera's size, and (unless a
// killed process may have left them) no temporary is left beside them.
void ExpectOnlyWholeFrames(const fs::path& dir, const Setup& setup,
                           bool temporaries_allowed = false) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const bool temporary = name.rfind(".tmp", 0) == 0;
    EXPECT_TRUE(temporaries_allowed || !temporary)
        << "temporary left: " << name;
    if (temporary || e.path().extension() != ".png") continue;
    Plane<uint16_t> image;
    ASSERT_NO_THROW(image = ReadIntensity(e.path())) << name;
    EXPECT_EQ(image.width(), setup.camera.width) << name;
    EXPECT_EQ(image.height(), setup.camera.height) << name;
  }
}

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FaultsTest, ParsesSchedulesAndRejectsBadOnes) {
  const std::vector<Fault> f = ParseFaults("timeout@3,disconnect@5x2,black@9");
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[1].kind, FaultKind::kDisconnect);
  EXPECT_EQ(f[1].first, 5);
  EXPECT_EQ(f[1].count, 2);
  EXPECT_EQ(FaultAt(f, 6, false), &f[1]);
  EXPECT_EQ(FaultAt(f, 7, false), nullptr);
  EXPECT_EQ(FaultAt(f, 3, true), nullptr);  // not a display fault
  EXPECT_TRUE(ParseFaults("").empty());
  for (const char* bad : {"timeout", "melt@3", "black@0", "black@-2",
                          "black@3x", "black@3x0", "black@99999999"}) {
    const std::string m = MessageOf([&] { ParseFaults(bad); });
    EXPECT_EQ(m.rfind("--sim-faults: '", 0), 0u) << bad << ": " << m;
  }
}

TEST(FaultsTest, FaultyCameraFailsOnlyWhereScheduled) {
  Rig rig;
  rig.display.Show(UniformScreenImages(rig.setup, 255));
  FaultyCamera camera(
      &rig.camera, ParseFaults("timeout@1,wrong-size@2,black@3,saturated@4"));
  EXPECT_THROW(camera.Grab(), InputError);
  EXPECT_EQ(camera.Grab().width(), rig.setup.camera.width / 2);
  const Plane<uint16_t> black = camera.Grab(), saturated = camera.Grab();
  EXPECT_EQ(*std::max_element(black.data(), black.data() + black.size()), 0);
  EXPECT_EQ(
      *std::min_element(saturated.data(), saturated.data() + saturated.size()),
      65535);
  const Plane<uint16_t> fine = camera.Grab();
  EXPECT_GT(*std::max_element(fine.data(), fine.data() + fine.size()), 1000);
}

TEST(FaultsTest, FrameProblemNamesBlackAndSaturatedPhotos) {
  Plane<uint16_t> black(16, 8, 2000), photo(16, 8, 2100);
  EXPECT_EQ(FrameProblem(photo, black), "");
  EXPECT_NE(FrameProblem(Plane<uint16_t>(16, 8, 0), black).find("darker"),
            std::string::npos);
  EXPECT_NE(
      FrameProblem(Plane<uint16_t>(16, 8, 65535), black).find("saturated"),
      std::string::npos);
  // A black frame of about 0 cannot judge darkness.
  EXPECT_EQ(FrameProblem(Plane<uint16_t>(16, 8, 0), Plane<uint16_t>(16, 8, 3)),
            "");
}

// Timeouts, a camera that is gone for two photos and comes back, a photo
// of the wrong size, a black one and a saturated one: each is taken again
// and the scan is as good as one without faults.
TEST(FaultsTest, TransientCameraFaultsAreRetaken) {
  const fs::path dir = FreshTempDir("faults_transient");
  Rig rig;
  FaultyCamera camera(&rig.camera,
                      ParseFaults("timeout@2,disconnect@4x2,wrong-size@7,"
                                  "black@9,saturated@11"));
  const CaptureReport report =
      CaptureScan(dir, TestModel(), rig.setup, &rig.display, &camera, Quick());
  EXPECT_EQ(report.retaken, 6);
  EXPECT_EQ(report.taken, TestModel().num_patterns() + 2);
  ExpectOnlyWholeFrames(dir, rig.setup);
  // The photos are those of a scan without faults (same seeded noise is not
  // expected: the simulator's frame counter moved on).
  const fs::path clean = FreshTempDir("faults_clean");
  Rig other;
  CaptureScan(clean, TestModel(), other.setup, &other.display, &other.camera,
              Quick());
  const Recovery a = RecoverCapture(dir, RecoverOptions());
  const Recovery b = RecoverCapture(clean, RecoverOptions());
  long both = 0, differ = 0;
  for (std::size_t i = 0; i < a.normals.size(); ++i) {
    const bool ha = HasNormal(a.normals.data()[i]),
               hb = HasNormal(b.normals.data()[i]);
    both += ha && hb;
    differ += ha != hb;
  }
  EXPECT_GT(both, 200);
  EXPECT_LE(differ, both / 50);  // noise flips a few boundary pixels at most
}

// A camera gone for longer than the retries: the capture stops naming the
// frame and the fault, keeps what it took, and the same call resumes.
TEST(FaultsTest, ALongDisconnectStopsAndResumes) {
  const fs::path dir = FreshTempDir("faults_disconnect");
  Rig rig;
  FaultyCamera camera(&rig.camera, ParseFaults("disconnect@5x3"));
  const std::string m = MessageOf([&] {
    CaptureScan(dir, TestModel(), rig.setup, &rig.display, &camera, Quick());
  });
  EXPECT_NE(m.find("pattern_0002.png: camera: disconnected"), std::string::npos)
      << m;
  EXPECT_NE(m.find("(3 tries)"), std::string::npos) << m;
  EXPECT_NE(m.find("4 frames kept"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(dir / "manifest.json"));
  ExpectOnlyWholeFrames(dir, rig.setup);
  // recover refuses the unfinished folder.
  EXPECT_THROW(RecoverCapture(dir, RecoverOptions()), InputError);
  const CaptureReport report =
      CaptureScan(dir, TestModel(), rig.setup, &rig.display, &camera, Quick());
  EXPECT_EQ(report.resumed, 4);
  EXPECT_NO_THROW(RecoverCapture(dir, RecoverOptions()));
}

// A black photo with no retakes allowed is refused by name, not written.
TEST(FaultsTest, ABlackPhotoIsNeverWritten) {
  const fs::path dir = FreshTempDir("faults_black");
  Rig rig;
  FaultyCamera camera(&rig.camera, ParseFaults("black@6"));
  CaptureOptions o = Quick();
  o.retries = 0;
  const std::string m = MessageOf([&] {
    CaptureScan(dir, TestModel(), rig.setup, &rig.display, &camera, o);
  });
  EXPECT_NE(m.find("pattern_0003.png: darker than the black frame"),
            std::string::npos)
      << m;
  EXPECT_FALSE(fs::exists(dir / "pattern_0003.png"));
  ExpectOnlyWholeFrames(dir, rig.setup);
}

// The monitor lost mid-sequence: the capture stops at once (a lost display
// is not retried), keeps the frames and resumes once it is back.
TEST(FaultsTest, ALostDisplayStopsAndResumes) {
  const fs::path dir = FreshTempDir("faults_display");
  Rig rig;
  FaultyDisplay display(&rig.display, ParseFaults("display-lost@6"));
  const std::string m = MessageOf([&] {
    CaptureScan(dir, TestModel(), rig.setup, &display, &rig.camera, Quick());
  });
  EXPECT_NE(m.find("display: the monitor was disconnected"), std::string::npos)
      << m;
  EXPECT_NE(m.find("5 frames kept"), std::string::npos) << m;
  ExpectOnlyWholeFrames(dir, rig.setup);
  const CaptureReport report = CaptureScan(dir, TestModel(), rig.setup,
                                           &rig.display, &rig.camera, Quick());
  EXPECT_EQ(report.resumed, 5);
  EXPECT_NO_THROW(RecoverCapture(dir, RecoverOptions()));
}

// A disk that fills up: a real small tmpfs (needs root, as CI has). The
// capture stops naming the file that did not fit, leaves no partial frame
// or temporary, and resumes once there is room.
TEST(FaultsTest, AFullDiskStopsCleanlyAndResumes) {
  const fs::path mount_point = FreshTempDir("faults_tmpfs");
  if (::mount("tmpfs", mount_point.c_str(), "tmpfs", 0, "size=1m") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root): "
                 << std::strerror(errno);
  struct Unmount {
    fs::path at;
    ~Unmount() { ::umount2(at.c_str(), MNT_DETACH); }
  } unmount{mount_point};
  const fs::path dir = mount_point / "scan";
  // A filler leaves 60 kB: the setup, the model and a few 64x48 frames
  // (5 kB each, 8 kB in tmpfs pages), not all 7.
  WriteTextFile(mount_point / "filler", std::string(964 * 1024, 'x'));
  Rig rig;
  const std::string m = MessageOf([&] {
    CaptureScan(dir, TestModel(), rig.setup, &rig.display, &rig.camera,
                Quick());
  });
  EXPECT_NE(m.find("frames kept"), std::string::npos) << m;
  EXPECT_EQ(m.find(" 0 frames kept"), std::string::npos) << m;
  EXPECT_NE(m.find(dir.string()), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(dir / "manifest.json"));
  ExpectOnlyWholeFrames(dir, rig.setup);
  fs::remove(mount_point / "filler");
  const CaptureReport report = CaptureScan(dir, TestModel(), rig.setup,
                                           &rig.display, &rig.camera, Quick());
  EXPECT_GT(report.resumed, 0);
  ExpectOnlyWholeFrames(dir, rig.setup);
  EXPECT_NO_THROW(RecoverCapture(dir, RecoverOptions()));
  // recover's outputs do not fit either: nothing half-written in --out.
  const auto room = fs::space(mount_point).available;
  ASSERT_GT(room, 16u * 1024);
  WriteTextFile(mount_point / "filler", std::string(room - 16 * 1024, 'x'));
  EXPECT_THROW(
      WriteRecovery(mount_point / "out", RecoverCapture(dir, RecoverOptions())),
      InputError);
  EXPECT_FALSE(fs::exists(mount_point / "out"));
}

// SIGKILL at random moments of a capture (often while a photo is being
// written): after each kill the folder holds only whole frames, and a
// capture resumes; the last one finishes and recovers.
TEST(FaultsTest, KilledMidWriteNeverLeavesAPartialFrame) {
  const fs::path dir = FreshTempDir("faults_kill");
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> delay_us(2000, 60000);
  int kills = 0;
  for (int round = 0; round < 12; ++round) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      try {
        Rig rig;
        CaptureScan(dir, TestModel(), rig.setup, &rig.display, &rig.camera,
                    Quick());
      } catch (...) {
        ::_exit(3);
      }
      ::_exit(0);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    kills += WIFSIGNALED(status);
    ASSERT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 3)
        << "the capture failed instead of being killed";
    if (fs::exists(dir)) ExpectOnlyWholeFrames(dir, Rig().setup, true);
    if (fs::exists(dir / "manifest.json")) break;
  }
  EXPECT_GT(kills, 0);
  Rig rig;
  CaptureScan(dir, TestModel(), rig.setup, &rig.display, &rig.camera, Quick());
  ExpectOnlyWholeFrames(dir, rig.setup);
  EXPECT_NO_THROW(RecoverCapture(dir, RecoverOptions()));
}

}  // namespace
}  // namespace mesoscan
