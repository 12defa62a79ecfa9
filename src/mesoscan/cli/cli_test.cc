// Runs the commands as a user would and checks exit codes, outputs and the
// one-line errors for bad input.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "mesoscan/acquisition/display_check.h"
#include "mesoscan/acquisition/xvfb_test_util.h"
#include "mesoscan/calibration/synthetic_photos.h"
#include "mesoscan/cli/command.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/io/npy.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

int Mesoscan(std::vector<std::string> args) {
  args.insert(args.begin(), "mesoscan");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return RunMain(static_cast<int>(argv.size()), argv.data());
}

TEST(CliTest, ModelPatternsSimulateRecoverEvaluate) {
  const fs::path dir = FreshTempDir("cli");
  const std::string d = dir.string();
  ASSERT_EQ(Mesoscan({"setup", "two-screen", "--out", d + "/setup.json",
                      "--camera-px", "64x48", "--screen-px", "192x108",
                      "--pitch-mm", "2.745"}),
            0);
  ASSERT_EQ(Mesoscan({"model", "create", "--type", "CODEDILLUMINATION_GRAY",
                      "--horizontal", "8", "--vertical", "8", "--out",
                      d + "/model.xml"}),
            0);
  ASSERT_EQ(Mesoscan({"patterns", "--model", d + "/model.xml", "--setup",
                      d + "/setup.json", "--out", d + "/patterns"}),
            0);
  EXPECT_TRUE(fs::exists(dir / "patterns" / "pattern_006_right.png"));
  ASSERT_EQ(Mesoscan({"simulate", "--model", d + "/model.xml", "--setup",
                      d + "/setup.json", "--out", d + "/capture", "--sample",
                      "bumps"}),
            0);
  ASSERT_EQ(Mesoscan({"recover", "--captures", d + "/capture", "--out",
                      d + "/result", "--filter"}),
            0);
  const NormalMap n = ReadNormalsNpy(dir / "result" / "normals.npy");
  EXPECT_EQ(n.width(), 64);
  ASSERT_EQ(Mesoscan({"evaluate", "--normals", d + "/result/normals.npy",
                      "--truth", d + "/capture/truth/normals.npy",
                      "--sees-screen", d + "/capture/truth/sees_screen.png"}),
            0);
  // The errors by confidence; a confidence of another size or none at all
  // is an error.
  EXPECT_EQ(Mesoscan({"evaluate", "--normals", d + "/result/normals.npy",
                      "--truth", d + "/capture/truth/normals.npy",
                      "--confidence", d + "/result/confidence.png"}),
            0);
  EXPECT_NE(Mesoscan({"evaluate", "--normals", d + "/result/normals.npy",
                      "--truth", d + "/capture/truth/normals.npy",
                      "--confidence", d + "/patterns/pattern_006_right.png"}),
            0);
  EXPECT_NE(Mesoscan({"evaluate", "--normals", d + "/result/normals.npy",
                      "--truth", d + "/capture/truth/normals.npy",
                      "--confidence", d + "/result/no_such.png"}),
            0);
  ASSERT_EQ(
      Mesoscan({"filter", "--normals", d + "/result/normals.npy", "--out",
                d + "/filtered", "--setup", d + "/setup.json", "--fill-holes"}),
      0);
  EXPECT_TRUE(fs::exists(dir / "filtered" / "normals.png"));
}

TEST(CliTest, PhaseShiftScanIntegratesIntoHeightMeshAndFigure) {
  const fs::path dir = FreshTempDir("cli_phase");
  const std::string d = dir.string();
  ASSERT_EQ(Mesoscan({"setup", "two-screen", "--out", d + "/setup.json",
                      "--camera-px", "64x48"}),
            0);
  ASSERT_EQ(Mesoscan({"model", "create", "--type", "PHASESHIFT", "--periods",
                      "4096,256,32", "--steps", "4", "--out", d + "/ps.xml"}),
            0);
  ASSERT_EQ(Mesoscan({"simulate", "--model", d + "/ps.xml", "--setup",
                      d + "/setup.json", "--out", d + "/capture", "--sample",
                      "bumps", "--perfect-mirror"}),
            0);
  ASSERT_EQ(Mesoscan({"recover", "--captures", d + "/capture", "--out",
                      d + "/result", "--diffuse-fallback"}),
            0);
  EXPECT_TRUE(fs::exists(dir / "result" / "confidence.png"));
  EXPECT_TRUE(fs::exists(dir / "result" / "gloss.npy"));
  EXPECT_TRUE(fs::exists(dir / "result" / "error_deg.npy"));
  EXPECT_TRUE(fs::exists(dir / "result" / "within_1deg.png"));
  // The stated shares of a mirror's normals, with their own evaluation.
  EXPECT_EQ(Mesoscan({"evaluate", "--normals", d + "/result/normals.npy",
                      "--truth", d + "/capture/truth/normals.npy",
                      "--confidence", d + "/result/within_1deg.png"}),
            0);
  ASSERT_EQ(Mesoscan({"recover", "--captures", d + "/capture", "--out",
                      d + "/no_estimate", "--no-error-estimate"}),
            0);
  EXPECT_TRUE(fs::exists(dir / "no_estimate" / "normals.npy"));
  EXPECT_FALSE(fs::exists(dir / "no_estimate" / "error_deg.npy"));
  EXPECT_FALSE(fs::exists(dir / "no_estimate" / "within_1deg.png"));
  ASSERT_EQ(Mesoscan({"integrate", "--normals", d + "/result/normals.npy",
                      "--capture", d + "/capture", "--out", d + "/surface"}),
            0);
  for (const char* f :
       {"height.npy", "height.png", "height.png.json", "height.exr", "mesh.ply",
        "mesh.obj", "relit.png", "figure.png"})
    EXPECT_TRUE(fs::exists(dir / "surface" / f)) << f;
  // Bad input: one line, exit 1, nothing written.
  EXPECT_EQ(Mesoscan({"integrate", "--normals", d + "/result/normals.npy",
                      "--out", d + "/none"}),
            1);
  EXPECT_EQ(
      Mesoscan({"integrate", "--normals", d + "/result/normals.npy", "--setup",
                d + "/setup.json", "--method", "magic", "--out", d + "/none"}),
      1);
  EXPECT_EQ(Mesoscan({"integrate", "--normals", d + "/setup.json", "--setup",
                      d + "/setup.json", "--out", d + "/none"}),
            1);
  EXPECT_FALSE(fs::exists(dir / "none"));
  EXPECT_EQ(Mesoscan({"model", "create", "--type", "PHASESHIFT", "--periods",
                      "64,1", "--out", d + "/bad.xml"}),
            1);
  EXPECT_FALSE(fs::exists(dir / "bad.xml"));
}

TEST(CliTest, ModelCreateRecommendsAModelPerMaterial) {
  const fs::path dir = FreshTempDir("cli_material");
  const std::string d = dir.string();
  ASSERT_EQ(Mesoscan({"model", "create", "--material", "plastic", "--out",
                      d + "/plastic.xml"}),
            0);
  const Model plastic = ReadModel(dir / "plastic.xml");
  EXPECT_EQ(plastic.type, ModelType::kPhaseShift);
  EXPECT_EQ(plastic.phase.periods,
            RecommendedModel(Material::kDielectric).periods);
  // Given values win over the recommendation.
  ASSERT_EQ(Mesoscan({"model", "create", "--material", "mirror", "--periods",
                      "2048,128", "--out", d + "/mirror.xml"}),
            0);
  EXPECT_EQ(ReadModel(dir / "mirror.xml").phase.periods,
            (std::vector<double>{2048, 128}));
  EXPECT_EQ(Mesoscan({"model", "create", "--material", "wood", "--out",
                      d + "/wood.xml"}),
            1);
  EXPECT_FALSE(fs::exists(dir / "wood.xml"));
}

TEST(CliTest, SimulateTakesAGgxLobeAndRefusesABadRoughness) {
  const fs::path dir = FreshTempDir("cli_ggx");
  const std::string d = dir.string();
  ASSERT_EQ(Mesoscan({"setup", "camera-above-screen", "--out",
                      d + "/setup.json", "--camera-px", "32x24"}),
            0);
  ASSERT_EQ(Mesoscan({"model", "create", "--material", "metal", "--out",
                      d + "/m.xml"}),
            0);
  ASSERT_EQ(Mesoscan({"simulate", "--setup", d + "/setup.json", "--model",
                      d + "/m.xml", "--out", d + "/ggx", "--sample", "flat",
                      "--ggx-roughness", "0.1", "--lobe-samples", "4"}),
            0);
  EXPECT_TRUE(fs::exists(dir / "ggx" / "manifest.json"));
  EXPECT_NE(Mesoscan({"simulate", "--setup", d + "/setup.json", "--model",
                      d + "/m.xml", "--out", d + "/bad", "--sample", "flat",
                      "--ggx-roughness", "2"}),
            0);
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

TEST(CliTest, CaptureWithTheSimulatedCameraFeedsRecover) {
  const fs::path dir = FreshTempDir("cli_capture");
  const std::string d = dir.string();
  ASSERT_EQ(Mesoscan({"setup", "two-screen", "--out", d + "/setup.json",
                      "--camera-px", "48x36"}),
            0);
  ASSERT_EQ(Mesoscan({"model", "create", "--type",
                      "CODEDILLUMINATION_GRAY_COMPLEMENTS", "--horizontal", "8",
                      "--vertical", "8", "--out", d + "/m.xml"}),
            0);
  ASSERT_EQ(Mesoscan({"capture", "--model", d + "/m.xml", "--setup",
                      d + "/setup.json", "--out", d + "/scan", "--sample",
                      "bumps", "--settle-ms", "0", "--perfect-mirror"}),
            0);
  ASSERT_EQ(
      Mesoscan({"recover", "--captures", d + "/scan", "--out", d + "/result"}),
      0);
  EXPECT_TRUE(fs::exists(dir / "result" / "normals.npy"));
  // A dry run with faults: the camera goes away for good at the 4th photo
  // (exit 1, three frames kept), and the same command without the fault
  // resumes; bad fault lists and faults for a real camera are refused.
  const std::vector<std::string> faulty = {"capture",
                                           "--model",
                                           d + "/m.xml",
                                           "--setup",
                                           d + "/setup.json",
                                           "--out",
                                           d + "/faulty",
                                           "--sample",
                                           "bumps",
                                           "--settle-ms",
                                           "0",
                                           "--perfect-mirror",
                                           "--retry-wait-ms",
                                           "0",
                                           "--sim-faults",
                                           "timeout@2,disconnect@4x9"};
  EXPECT_EQ(Mesoscan(faulty), 1);
  EXPECT_TRUE(fs::exists(dir / "faulty" / "white.png"));
  EXPECT_FALSE(fs::exists(dir / "faulty" / "manifest.json"));
  std::vector<std::string> resume(faulty.begin(), faulty.end() - 2);
  EXPECT_EQ(Mesoscan(resume), 0);
  EXPECT_EQ(
      Mesoscan({"recover", "--captures", d + "/faulty", "--out", d + "/r0"}),
      0);
  std::vector<std::string> bad = faulty;
  bad[6] = d + "/faulty2";
  bad.back() = "melt@3";
  EXPECT_EQ(Mesoscan(bad), 1);
  bad.back() = "black@2";
  bad.push_back("--camera");
  bad.push_back("webcam:0");
  EXPECT_EQ(Mesoscan(bad), 1);
  EXPECT_FALSE(fs::exists(dir / "faulty2"));
  // The same photos, as an 8-bit image sequence (what OpenCV's sequence
  // reader delivers), replayed through the VideoCapture path: the capture
  // holds them unchanged and recovers.
  fs::create_directories(dir / "seq");
  std::vector<std::string> frames = {"black.png", "white.png"};
  for (int j = 0; j < 14; ++j) {
    char name[32];
    std::snprintf(name, sizeof(name), "pattern_%04d.png", j);
    frames.push_back(name);
  }
  std::vector<Plane<uint8_t>> eight;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%04zu.png", k);
    eight.push_back(ReadGray8(dir / "scan" / frames[k]));
    WriteGray8(dir / "seq" / name, eight.back());
  }
  ASSERT_EQ(
      Mesoscan({"capture", "--model", d + "/m.xml", "--setup",
                d + "/setup.json", "--out", d + "/replay", "--camera",
                "video:" + d + "/seq/frame_%04d.png", "--settle-ms", "0"}),
      0);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Plane<uint16_t> got = ReadIntensity(dir / "replay" / frames[k]);
    long wrong = 0;
    for (std::size_t i = 0; i < got.size(); ++i)
      wrong += got.data()[i] != eight[k].data()[i] * 257;
    EXPECT_EQ(wrong, 0) << frames[k];
  }
  EXPECT_EQ(
      Mesoscan({"recover", "--captures", d + "/replay", "--out", d + "/r2"}),
      0);
  // Cameras that are not there, or not known: one line, no folder.
  for (const std::string camera : {"webcam", "webcam:57", "gphoto2", "sim:x"}) {
    EXPECT_EQ(Mesoscan({"capture", "--model", d + "/m.xml", "--setup",
                        d + "/setup.json", "--out", d + "/scan2", "--camera",
                        camera, "--display", "none"}),
              1);
    EXPECT_FALSE(fs::exists(dir / "scan2")) << camera;
  }
  EXPECT_EQ(Mesoscan({"capture", "--model", d + "/m.xml", "--setup",
                      d + "/setup.json", "--out", d + "/scan2", "--settle-ms",
                      "soon"}),
            1);
  // A webcam with nothing on screen is refused before it is opened.
  EXPECT_EQ(Mesoscan({"capture", "--model", d + "/m.xml", "--setup",
                      d + "/setup.json", "--out", d + "/scan2", "--camera",
                      "webcam:0", "--display", "none"}),
            1);
  EXPECT_FALSE(fs::exists(dir / "scan2"));
}

// Ctrl-C while the folder camera waits for the user's photo: the capture
// stops at once with the resumable message, not after its time-out, and a
// photo that then arrives is taken by the resumed capture.
TEST(CliTest, CtrlCStopsAWaitingCaptureAndItResumes) {
  const fs::path dir = FreshTempDir("cli_ctrl_c");
  const std::string d = dir.string();
  ASSERT_EQ(Mesoscan({"setup", "two-screen", "--out", d + "/setup.json",
                      "--camera-px", "16x12"}),
            0);
  ASSERT_EQ(
      Mesoscan({"model", "create", "--type", "CODEDILLUMINATION_GRAY",
                "--horizontal", "2", "--vertical", "2", "--out", d + "/m.xml"}),
      0);
  fs::create_directories(dir / "camera");
  const auto start = std::chrono::steady_clock::now();
  // The capture writes model.xml once its camera and Ctrl-C handler are set
  // up: only then may the key be pressed or the photos arrive.
  const auto wait_for_capture = [&] {
    const auto give_up =
        std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!fs::exists(dir / "scan" / "model.xml") &&
           std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  };
  std::thread presser([&] {
    wait_for_capture();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::raise(SIGINT);
  });
  const int rc = Mesoscan({"capture", "--model", d + "/m.xml", "--setup",
                           d + "/setup.json", "--out", d + "/scan", "--camera",
                           "folder:" + d + "/camera", "--display", "none",
                           "--timeout-s", "20", "--settle-ms", "0"});
  presser.join();
  EXPECT_EQ(rc, 1);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
  EXPECT_FALSE(fs::exists(dir / "scan" / "manifest.json"));
  // The user's camera saves every frame now; the same command finishes.
  const int frames = 2 + ReadModel(dir / "m.xml").num_patterns();
  fs::remove(dir / "scan" / "model.xml");
  std::thread camera([&] {
    wait_for_capture();
    for (int f = 0; f < frames; ++f) {
      std::this_thread::sleep_for(std::chrono::milliseconds(60));
      char name[32];
      std::snprintf(name, sizeof(name), "IMG_%04d.png", f);
      WriteGray16(dir / "camera" / name, Plane<uint16_t>(16, 12, 1000 + f));
    }
  });
  EXPECT_EQ(Mesoscan({"capture", "--model", d + "/m.xml", "--setup",
                      d + "/setup.json", "--out", d + "/scan", "--camera",
                      "folder:" + d + "/camera", "--display", "none",
                      "--timeout-s", "20", "--settle-ms", "0"}),
            0);
  camera.join();
  EXPECT_TRUE(fs::exists(dir / "scan" / "manifest.json"));
  EXPECT_EQ(ReadIntensity(dir / "scan" / "white.png")(0, 0), 1001);
}

// measure-display through the simulator's flat mirror: the profile's gamma
// is the simulated display's, and it flows into a PHASESHIFT model and a
// capture's settle time.
TEST(CliTest, MeasureDisplayProfileFeedsModelAndCapture) {
  const fs::path dir = FreshTempDir("cli_display_profile");
  const std::string d = dir.string();
  ASSERT_EQ(Mesoscan({"setup", "two-screen", "--out", d + "/setup.json",
                      "--camera-px", "32x24"}),
            0);
  ASSERT_EQ(Mesoscan({"measure-display", "--setup", d + "/setup.json",
                      "--camera", "sim", "--sample", "flat", "--perfect-mirror",
                      "--gamma", "1.9", "--levels", "9", "--average", "1",
                      "--out", d + "/display.json"}),
            0);
  const DisplayProfile profile = ReadDisplayProfile(dir / "display.json");
  EXPECT_NEAR(profile.gamma, 1.9, 0.03);
  EXPECT_GE(profile.settle_ms, 0);
  ASSERT_EQ(Mesoscan({"model", "create", "--type", "PHASESHIFT", "--periods",
                      "2048,128", "--display-profile", d + "/display.json",
                      "--out", d + "/ps.xml"}),
            0);
  EXPECT_NEAR(ReadModel(dir / "ps.xml").phase.gamma, profile.gamma, 1e-6);
  EXPECT_EQ(Mesoscan({"model", "create", "--type", "CODEDILLUMINATION_GRAY",
                      "--display-profile", d + "/display.json", "--out",
                      d + "/g.xml"}),
            1);
  ASSERT_EQ(Mesoscan({"capture", "--model", d + "/ps.xml", "--setup",
                      d + "/setup.json", "--out", d + "/scan", "--sample",
                      "flat", "--display-profile", d + "/display.json"}),
            0);
  EXPECT_NE(ReadTextFile(dir / "scan" / "camera.json")
                .find("\"settle_ms\": " + std::to_string(profile.settle_ms)),
            std::string::npos);
  EXPECT_EQ(Mesoscan({"measure-display", "--setup", d + "/setup.json",
                      "--camera", "sim", "--levels", "1"}),
            1);
  // The measured response into setup.json, and a model that leaves the
  // values linear (recover linearises the photos with that response).
  ASSERT_EQ(Mesoscan({"measure-display", "--setup", d + "/setup.json",
                      "--camera", "sim", "--sample", "flat", "--perfect-mirror",
                      "--gamma", "1.9", "--levels", "9", "--average", "1",
                      "--out", d + "/display2.json", "--save-response"}),
            0);
  const mesoscan::Setup with = ReadSetup(dir / "setup.json");
  ASSERT_EQ(with.response.values.size(), 9u);
  EXPECT_NEAR(with.response.ShareOfValue(127.5), std::pow(0.5, 1.9), 0.02);
  ASSERT_EQ(Mesoscan({"model", "create", "--type", "PHASESHIFT", "--periods",
                      "0.9,15,120", "--periods-y", "0.9,4.2,33.75", "--cycles",
                      "--values", "40,240", "--origin", "0.3,1", "--direction",
                      "-1,-1", "--linear", "--out", d + "/shown.xml"}),
            0);
  const Model shown = ReadModel(dir / "shown.xml");
  EXPECT_TRUE(shown.phase.cycles);
  EXPECT_EQ(shown.phase.periods_y.size(), 3u);
  EXPECT_DOUBLE_EQ(shown.phase.gamma, 1);
  EXPECT_DOUBLE_EQ(shown.phase.value_min, 40);
  EXPECT_EQ(shown.phase.direction[1], -1);
  EXPECT_EQ(
      Mesoscan({"model", "create", "--type", "PHASESHIFT", "--periods", "0.9",
                "--cycles", "--direction", "2,1", "--out", d + "/bad.xml"}),
      1);
  EXPECT_EQ(Mesoscan({"model", "create", "--type", "PHASESHIFT", "--linear",
                      "--gamma", "2.2", "--out", d + "/bad.xml"}),
            1);
  EXPECT_FALSE(fs::exists(dir / "bad.xml"));
}

// The full-screen display under a private X server: a chart, a pattern, the
// monitor list, and the errors.
TEST(CliTest, DisplayShowsChartsAndPatterns) {
  const fs::path dir = FreshTempDir("cli_display");
  const std::string d = dir.string();
  ASSERT_EQ(
      Mesoscan({"setup", "camera-above-screen", "--out", d + "/setup.json",
                "--camera-px", "32x24", "--screen-px", "320x200"}),
      0);
  EXPECT_EQ(Mesoscan({"display", "--setup", d + "/setup.json", "--chart",
                      "sparkles"}),
            1);
  Xvfb x({"320x200"});
  if (!Xvfb::Found()) GTEST_SKIP() << "Xvfb not installed (xvfb)";
  ASSERT_TRUE(x.running());
  EXPECT_EQ(Mesoscan({"display", "--list"}), 0);
  for (const std::string chart : {"ids", "checker", "ramp", "grey:128"})
    EXPECT_EQ(Mesoscan({"display", "--setup", d + "/setup.json", "--chart",
                        chart, "--seconds", "0.05"}),
              0)
        << chart;
  ASSERT_EQ(
      Mesoscan({"model", "create", "--type", "CODEDILLUMINATION_GRAY",
                "--horizontal", "8", "--vertical", "8", "--out", d + "/m.xml"}),
      0);
  EXPECT_EQ(Mesoscan({"display", "--setup", d + "/setup.json", "--model",
                      d + "/m.xml", "--pattern", "3", "--seconds", "0.05"}),
            0);
  EXPECT_EQ(Mesoscan({"display", "--setup", d + "/setup.json", "--model",
                      d + "/m.xml", "--pattern", "99"}),
            1);
  EXPECT_EQ(
      Mesoscan({"display", "--setup", d + "/setup.json", "--monitors", "0,x"}),
      1);
  // An image file on a named screen (a calibration board), shown 1:1 only.
  WriteGray8(dir / "board.png", Plane<uint8_t>(320, 200, 200));
  WriteGray8(dir / "small.png", Plane<uint8_t>(300, 200, 200));
  const std::string screen = ReadSetup(dir / "setup.json").screens[0].name;
  EXPECT_EQ(
      Mesoscan({"display", "--setup", d + "/setup.json", "--image",
                d + "/board.png", "--screen", screen, "--seconds", "0.05"}),
      0);
  EXPECT_EQ(Mesoscan({"display", "--setup", d + "/setup.json", "--image",
                      d + "/small.png", "--seconds", "0.05"}),
            1);
  EXPECT_EQ(Mesoscan({"display", "--setup", d + "/setup.json", "--image",
                      d + "/board.png", "--screen", "nowhere"}),
            1);
  // A whole scan on the real display, photographed by the simulator.
  ASSERT_EQ(
      Mesoscan({"capture", "--model", d + "/m.xml", "--setup",
                d + "/setup.json", "--out", d + "/simscan", "--camera", "sim",
                "--display", "sdl", "--settle-ms", "0", "--sample", "bumps"}),
      0);
  EXPECT_TRUE(fs::exists(dir / "simscan" / "manifest.json"));
  EXPECT_NE(ReadTextFile(dir / "simscan" / "camera.json").find("SDL2"),
            std::string::npos);
  // With the patterns on screen, cameras that are not there: exit 1 with
  // one line, and no capture folder.
  for (const std::string camera : {"webcam:57", "gphoto2"}) {
    EXPECT_EQ(
        Mesoscan({"capture", "--model", d + "/m.xml", "--setup",
                  d + "/setup.json", "--out", d + "/scan", "--camera", camera}),
        1);
    EXPECT_FALSE(fs::exists(dir / "scan")) << camera;
  }
}

TEST(CliTest, DemoRunsSmallWithItsDefaultRelativeFolder) {
  const fs::path dir = FreshTempDir("cli_demo");
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  const int rc = Mesoscan({"demo", "--size", "80x60", "--lights", "16"});
  fs::current_path(cwd);
  ASSERT_EQ(rc, 0);
  EXPECT_TRUE(fs::exists(dir / "mesoscan-demo" / "metrics.md"));
  EXPECT_TRUE(fs::exists(dir / "mesoscan-demo" / "result" / "error.png"));
  EXPECT_TRUE(fs::exists(dir / "mesoscan-demo" / "result" / "relit.png"));
  EXPECT_TRUE(fs::exists(dir / "mesoscan-demo" / "result" / "figure.png"));
  EXPECT_TRUE(fs::exists(dir / "mesoscan-demo" / "result" / "mesh.ply"));
  EXPECT_TRUE(fs::exists(dir / "mesoscan-demo" / "result" / "height.npy"));
}

// Every rig runs; an unknown rig or an impossible tilt writes nothing.
TEST(CliTest, DemoRigsAndBadRigs) {
  const fs::path dir = FreshTempDir("cli_demo_rigs");
  for (const std::string rig : {"monitor", "laptop", "two-screen"}) {
    const std::string out = (dir / rig).string();
    EXPECT_EQ(Mesoscan({"demo", "--out", out, "--size", "48x36", "--lights",
                        "8", "--rig", rig}),
              0)
        << rig;
    EXPECT_TRUE(fs::exists(dir / rig / "metrics.md")) << rig;
  }
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"--rig", "webcam"},
                                             {"--sample-tilt-deg", "95"},
                                             {"--lights", "many"},
                                             {"--lights", "0"}}) {
    std::vector<std::string> argv = {"demo", "--out", (dir / "bad").string(),
                                     "--size", "48x36"};
    argv.insert(argv.end(), args.begin(), args.end());
    EXPECT_EQ(Mesoscan(argv), 1) << args[0];
    EXPECT_FALSE(fs::exists(dir / "bad")) << args[0];
  }
}

// `sample` writes a built-in relief's heights as .npy, which `simulate
// --height-map` reads back; bad names and grids write nothing.
TEST(CliTest, SampleWritesAHeightMapThatSimulateReads) {
  const fs::path dir = FreshTempDir("cli_sample");
  const std::string d = dir.string();
  ASSERT_EQ(Mesoscan({"sample", "--name", "coin", "--size", "40x30",
                      "--mm-per-pixel", "0.5", "--out", d + "/coin.npy"}),
            0);
  const NpyArray a = ReadNpy(dir / "coin.npy");
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{30, 40}));
  ASSERT_EQ(Mesoscan({"setup", "two-screen", "--out", d + "/s.json",
                      "--camera-px", "32x24"}),
            0);
  ASSERT_EQ(Mesoscan({"model", "create", "--horizontal", "8", "--vertical", "8",
                      "--out", d + "/m.xml"}),
            0);
  EXPECT_EQ(Mesoscan({"simulate", "--setup", d + "/s.json", "--model",
                      d + "/m.xml", "--out", d + "/cap", "--height-map",
                      d + "/coin.npy", "--mm-per-pixel", "0.5"}),
            0);
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"--name", "moon"}, {"--size", "1x5"}, {"--mm-per-pixel", "0"}}) {
    std::vector<std::string> argv = {"sample", "--out", d + "/bad.npy"};
    argv.insert(argv.end(), args.begin(), args.end());
    EXPECT_EQ(Mesoscan(argv), 1) << args[0];
    EXPECT_FALSE(fs::exists(dir / "bad.npy")) << args[0];
  }
}

TEST(CliTest, CalibrateCameraMergesIntoSetup) {
  const fs::path data = fs::path(MESOSCAN_SHARED_DATA) / "circle-grid-640x512";
  if (!fs::exists(data)) GTEST_SKIP() << "no shared data";
  const fs::path dir = FreshTempDir("cli_calibrate");
  const std::string d = dir.string();
  ASSERT_EQ(Mesoscan({"setup", "two-screen", "--out", d + "/setup.json",
                      "--camera-px", "640x512"}),
            0);
  std::vector<std::string> args = {"calibrate", "camera", "--setup",
                                   d + "/setup.json"};
  for (int i = 1; i <= 8; ++i)
    args.push_back((data / ("left0" + std::to_string(i) + ".jpg")).string());
  ASSERT_EQ(Mesoscan(args), 0);
  const std::string text = ReadTextFile(dir / "setup.json");
  EXPECT_EQ(text.find("3333"),
            std::string::npos);  // the two-screen default focal length is gone
  EXPECT_NE(Mesoscan({"calibrate", "camera", "--setup", d + "/setup.json",
                      d + "/nothing.jpg"}),
            0);
}

// The screen calibration as a user runs it: write the patterns, photograph
// the mirror (rendered here), calibrate; a guessed screen pose in setup.json
// is replaced by the calibrated one, and a bad photo changes nothing.
TEST(CliTest, CalibrateScreenWithAMirror) {
  const fs::path dir = FreshTempDir("cli_mirror");
  const std::string d = dir.string();
  const MirrorRig rig = MakeMirrorRig(3, true);
  mesoscan::Setup guess;
  guess.camera = rig.camera;
  guess.screens = {rig.screen};
  guess.screens[0].camera_from_screen.translation() +=
      Eigen::Vector3d(20, -10, 15);
  WriteSetup(dir / "setup.json", guess);
  ASSERT_EQ(Mesoscan({"calibrate", "screen-pattern", "--setup",
                      d + "/setup.json", "--screen", "left", "--out",
                      d + "/patterns", "--print-dpi", "150"}),
            0);
  int w = 0, h = 0;
  ReadImageSize(dir / "patterns" / "screen-board.png", &w, &h);
  EXPECT_EQ(w, 1920);
  EXPECT_EQ(h, 1080);
  EXPECT_TRUE(fs::exists(dir / "patterns" / "code-43.png"));  // 2 x (11 + 11)
  std::vector<std::string> args = {"calibrate", "screen-mirror",
                                   "--setup",   d + "/setup.json",
                                   "--screen",  "left"};
  for (std::size_t i = 0; i < rig.scenes.size(); ++i) {
    PhotoRenderOptions o;
    o.noise_sigma = 1;
    o.seed = i + 1;
    const std::string photo = d + "/mirror" + std::to_string(i) + ".png";
    WriteGray8(photo, RenderMirrorPhoto(rig.camera, rig.scenes[i], o));
    args.push_back(photo);
  }
  const std::string before = ReadTextFile(dir / "setup.json");
  WriteGray8(dir / "blank.png", Plane<uint8_t>(640, 480, 90));
  std::vector<std::string> bad = args;
  bad.push_back(d + "/blank.png");
  EXPECT_NE(Mesoscan(bad), 0);
  EXPECT_EQ(ReadTextFile(dir / "setup.json"), before);
  ASSERT_EQ(Mesoscan(args), 0);
  const mesoscan::Setup calibrated = ReadSetup(dir / "setup.json");
  EXPECT_LT((calibrated.screens[0].camera_from_screen.translation() -
             rig.screen.camera_from_screen.translation())
                .norm(),
            2.0);
  EXPECT_NE(Mesoscan({"calibrate", "screen-mirror", "--setup",
                      d + "/setup.json", "--screen", "nope", args.back()}),
            0);
}

TEST(CliTest, BadInputExitsNonZeroAndWritesNothing) {
  const fs::path dir = FreshTempDir("cli_bad");
  const std::string d = dir.string();
  EXPECT_EQ(Mesoscan({"nonsense"}), 2);
  EXPECT_NE(
      Mesoscan({"recover", "--captures", d + "/missing", "--out", d + "/out"}),
      0);
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_NE(Mesoscan({"model", "create", "--type", "HADAMARD", "--horizontal",
                      "4", "--vertical", "4", "--out", d + "/h.xml"}),
            0);
  EXPECT_FALSE(fs::exists(dir / "h.xml"));
  EXPECT_NE(Mesoscan({"recover", "--captures", d, "--out", d + "/o", "--method",
                      "guess"}),
            0);
  // The lobe fit's and the neighbour test's options are checked too.
  EXPECT_NE(Mesoscan({"recover", "--captures", d, "--out", d + "/o",
                      "--lobe-max-residual", "0"}),
            0);
  EXPECT_NE(Mesoscan({"recover", "--captures", d, "--out", d + "/o",
                      "--lobe-falloff", "-3"}),
            0);
  EXPECT_NE(Mesoscan({"recover", "--captures", d, "--out", d + "/o",
                      "--min-neighbours", "9"}),
            0);
  EXPECT_FALSE(fs::exists(dir / "o"));
  EXPECT_NE(Mesoscan({"setup", "two-screen", "--out", d + "/s.json",
                      "--camera-px", "64by48"}),
            0);
  EXPECT_NE(Mesoscan({"setup", "two-screen", "--out", d + "/s.json",
                      "--distance-mm", "-5"}),
            0);
  EXPECT_FALSE(fs::exists(dir / "s.json"));
}

// `setup` centres the flat base's reflection on a screen by default (the
// report in setup.json says it is inside), keeps the thesis's parallel
// sample on request (and warns that its base stays black), and refuses tilts
// that leave the sample out of view.
TEST(CliTest, SetupReportsTheMeasurableTilts) {
  const fs::path dir = FreshTempDir("cli_setup_tilts");
  const std::string d = dir.string();
  for (const char* form : {"two-screen", "camera-above-screen"}) {
    ASSERT_EQ(Mesoscan({"setup", form, "--out", d + "/auto.json", "--camera-px",
                        "64x48"}),
              0);
    const nlohmann::json j =
        nlohmann::json::parse(ReadTextFile(dir / "auto.json"));
    EXPECT_GT(j["report"]["measurable_tilts"][0]["base_plane_margin_deg"]
                  .get<double>(),
              3)
        << form;
    EXPECT_TRUE(j["report"]["warnings"].empty()) << form;
    // setup.png beside it: the two scene views and the tilt map.
    const Plane<uint16_t> picture = ReadIntensity(dir / "auto.png");
    EXPECT_EQ(picture.width(), 1200);
    EXPECT_EQ(picture.height(), 420);
    long drawn = 0;
    for (std::size_t i = 0; i < picture.size(); ++i)
      drawn += picture.data()[i] < 60000;
    EXPECT_GT(drawn, 5000) << form;
    ASSERT_EQ(Mesoscan({"setup", form, "--out", d + "/parallel.json",
                        "--camera-px", "64x48", "--sample-tilt-deg", "0"}),
              0);
    const nlohmann::json p =
        nlohmann::json::parse(ReadTextFile(dir / "parallel.json"));
    EXPECT_LT(p["report"]["measurable_tilts"][0]["base_plane_margin_deg"]
                  .get<double>(),
              0)
        << form;
    EXPECT_FALSE(p["report"]["warnings"].empty()) << form;
  }
  EXPECT_NE(Mesoscan({"setup", "two-screen", "--out", d + "/bad.json",
                      "--sample-tilt-deg", "steep"}),
            0);
  // Out of view: at this field of view the image's edge rays run past the
  // steep plane.
  EXPECT_NE(Mesoscan({"setup", "two-screen", "--out", d + "/bad.json",
                      "--fov-mm", "1000", "--sample-tilt-deg", "70"}),
            0);
  EXPECT_NE(Mesoscan({"setup", "camera-above-screen", "--out", d + "/bad.json",
                      "--sample-tilt-deg", "80"}),
            0);
  EXPECT_FALSE(fs::exists(dir / "bad.json"));
}

// `merge` recovers two views and writes recover's files plus view.png; a
// view of the sample tilted otherwise is registered; views of another
// camera are refused, writing nothing.
TEST(CliTest, MergeTwoViews) {
  const fs::path dir = FreshTempDir("cli_merge");
  const std::string d = dir.string();
  ASSERT_EQ(Mesoscan({"model", "create", "--type",
                      "CODEDILLUMINATION_GRAY_COMPLEMENTS", "--horizontal",
                      "16", "--vertical", "16", "--out", d + "/m.xml"}),
            0);
  for (const char* tilt : {"0", "15"}) {
    ASSERT_EQ(
        Mesoscan({"setup", "two-screen", "--out", d + "/s" + tilt + ".json",
                  "--camera-px", "48x36", "--sample-tilt-deg", tilt}),
        0);
  }
  // The same camera and sample plane, the screens elsewhere: the second
  // view's screens as the first view's, turned about the sample.
  mesoscan::Setup a = ReadSetup(dir / "s0.json"), b = a;
  for (Screen& s : b.screens)
    s.camera_from_screen = Eigen::Translation3d(a.sample.point) *
                           Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()) *
                           Eigen::Translation3d(-a.sample.point) *
                           s.camera_from_screen;
  WriteSetup(dir / "b.json", b);
  for (const char* v : {"a", "b"})
    ASSERT_EQ(Mesoscan({"simulate", "--setup",
                        std::string(v) == "a" ? d + "/s0.json" : d + "/b.json",
                        "--model", d + "/m.xml", "--out", d + "/" + v,
                        "--sample", "coin"}),
              0);
  ASSERT_EQ(Mesoscan({"merge", "--captures", d + "/a", d + "/b", "--out",
                      d + "/merged"}),
            0);
  EXPECT_TRUE(fs::exists(dir / "merged" / "view.png"));
  EXPECT_TRUE(fs::exists(dir / "merged" / "normals.npy"));
  ASSERT_EQ(Mesoscan({"simulate", "--setup", d + "/s15.json", "--model",
                      d + "/m.xml", "--out", d + "/c", "--sample", "coin"}),
            0);
  EXPECT_EQ(Mesoscan({"merge", "--captures", d + "/a", d + "/c", "--out",
                      d + "/tilted"}),
            0);
  EXPECT_TRUE(fs::exists(dir / "tilted" / "view.png"));
  ASSERT_EQ(Mesoscan({"setup", "two-screen", "--out", d + "/small.json",
                      "--camera-px", "40x30"}),
            0);
  ASSERT_EQ(Mesoscan({"simulate", "--setup", d + "/small.json", "--model",
                      d + "/m.xml", "--out", d + "/e", "--sample", "coin"}),
            0);
  EXPECT_NE(Mesoscan({"merge", "--captures", d + "/a", d + "/e", "--out",
                      d + "/refused"}),
            0);
  EXPECT_FALSE(fs::exists(dir / "refused"));
}

TEST(CliTest, ImportSofastThenRecoverWithDefaults) {
  const fs::path data = fs::path(MESOSCAN_SHARED_DATA) / "opencsp-sofast-facet";
  if (!fs::exists(data)) GTEST_SKIP() << "no shared data";
  const fs::path dir = FreshTempDir("cli_sofast");
  const std::string d = dir.string(), s = data.string();
  std::vector<std::string> args = {
      "import",        "sofast",
      "--measurement", s + "/measurement_facet.h5",
      "--camera",      s + "/camera_sofast_downsampled.h5",
      "--display",     s + "/display_distorted_2d.h5",
      "--orientation", s + "/spatial_orientation.h5",
      "--calibration", s + "/image_calibration.h5",
      "--facet",       s + "/Facet_NSTTF.json",
      "--out",         d + "/capture"};
  ASSERT_EQ(Mesoscan(args), 0);
  ASSERT_EQ(Mesoscan({"recover", "--captures", d + "/capture", "--out",
                      d + "/result"}),
            0);
  for (const char* f :
       {"normals.npy", "slopes.npy", "screen_points.npy", "screen_index.png",
        "mask.png", "error_deg.npy", "within_1deg.png"})
    EXPECT_TRUE(fs::exists(dir / "result" / f)) << f;
  EXPECT_EQ(Mesoscan({"evaluate", "--sofast-expected", s + "/expected/data.h5",
                      "--capture", d + "/capture"}),
            0);
  // A bad file: exit 1, nothing written.
  WriteTextFile(dir / "not.h5", "not hdf5\n");
  args[3] = (dir / "not.h5").string();
  args.back() = d + "/bad";
  EXPECT_EQ(Mesoscan(args), 1);
  EXPECT_FALSE(fs::exists(dir / "bad"));
  // A mask that is not an image file or mode.
  EXPECT_NE(Mesoscan({"recover", "--captures", d + "/capture", "--out",
                      d + "/r2", "--mask", "biggest"}),
            0);
  EXPECT_FALSE(fs::exists(dir / "r2"));
  EXPECT_NE(Mesoscan({"recover", "--captures", d + "/capture", "--out",
                      d + "/r3", "--mask-polygon", "1,2,3"}),
            0);
  EXPECT_FALSE(fs::exists(dir / "r3"));
  // A polygon around the facet's left half: normals only there.
  ASSERT_EQ(Mesoscan({"recover", "--captures", d + "/capture", "--out",
                      d + "/r4", "--mask-polygon", "0,0,110,0,110,153,0,153"}),
            0);
  const NormalMap left = ReadNormalsNpy(dir / "r4" / "normals.npy");
  long right = 0, kept = 0;
  for (int y = 0; y < left.height(); ++y)
    for (int x = 0; x < left.width(); ++x) {
      right += x > 110 && HasNormal(left(x, y));
      kept += HasNormal(left(x, y));
    }
  EXPECT_EQ(right, 0);
  EXPECT_GT(kept, 3000);
}

}  // namespace
}  // namespace mesoscan
