#include "mesoscan/recovery/capture_recovery.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/simulation/simulated_capture.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

fs::path SimulateSmall(const std::string& name, ModelType type,
                       bool single = false, int lights = 32) {
  const fs::path dir = FreshTempDir(name);
  TwoScreenOptions o;
  o.camera_width = 64;
  o.camera_height = 48;
  const auto sample = MakeBuiltInSample("wall");
  SimulateOptions options;
  options.single_sources = single;
  WriteSimulatedCapture(dir, MakeTwoScreenSetup(o),
                        CreateModel(type, lights, lights), *sample, options);
  return dir;
}

double MeanDegrees(const NormalMap& a, const NormalMap& b, long* count) {
  double sum = 0;
  *count = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!HasNormal(a.data()[i]) || !HasNormal(b.data()[i])) continue;
    sum += std::acos(std::clamp(a.data()[i].dot(b.data()[i]), -1.f, 1.f)) *
           180 / M_PI;
    ++*count;
  }
  return *count ? sum / *count : 1e9;
}

TEST(CaptureRecoveryTest, EveryMethodRecoversTheSimulatedWall) {
  // Bounds: 32x32 lights make blocks of ~7.5 x 2.1 degrees of light
  // direction, so snapping to block centres alone costs ~1 degree of normal
  // on average (up to ~1.9); `single` also keeps glossy spill into the gap
  // between the screens (thesis 5.8 has no test against it), worth ~0.7 more.
  // Decoding (T a) loses most pixels at many lights (thesis table 6.2), so it
  // runs at 16x16 lights, whose blocks alone cost ~1.8 degrees, and keeps
  // only a few percent of the 3072 pixels.
  struct Case {
    ModelType type;
    bool single;
    RecoveryMethod method;
    int lights;
    double bound;
    long min_count;
  };
  for (const Case& c :
       {Case{ModelType::kGrayComplements, false, RecoveryMethod::kAuto, 32, 1.5,
             1000},
        Case{ModelType::kCoded, false, RecoveryMethod::kDecode, 16, 2.5, 80},
        Case{ModelType::kSingle, true, RecoveryMethod::kAuto, 32, 2.0, 1000}}) {
    const fs::path dir = SimulateSmall("recover_" + ModelTypeName(c.type),
                                       c.type, c.single, c.lights);
    RecoverOptions options;
    options.method = c.method;
    const Recovery r = RecoverCapture(dir, options);
    const NormalMap truth = ReadNormalsNpy(dir / "truth" / "normals.npy");
    long count = 0;
    EXPECT_LT(MeanDegrees(r.normals, truth, &count), c.bound)
        << ModelTypeName(c.type);
    EXPECT_GT(count, c.min_count) << ModelTypeName(c.type);
    const fs::path out = dir / "out";
    WriteRecovery(out, r);
    const NormalMap back = ReadNormalsNpy(out / "normals.npy");
    EXPECT_EQ(back.width(), 64);
    EXPECT_TRUE(fs::exists(out / "normals.png"));
    EXPECT_EQ(ReadIntensity(out / "mask.png").width(), 64);
  }
}

void ExpectRejected(const fs::path& dir, const std::string& fragment) {
  try {
    RecoverCapture(dir, {});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << e.what();
  }
}

TEST(CaptureRecoveryTest, BadCaptures) {
  const fs::path dir = SimulateSmall("recover_bad", ModelType::kGray);
  auto manifest = nlohmann::json::parse(ReadTextFile(dir / "manifest.json"));
  // Wrong image count for the model.
  auto fewer = manifest;
  fewer["images"].erase(fewer["images"].size() - 1);
  WriteTextFile(dir / "manifest.json", fewer.dump());
  ExpectRejected(dir, "needs 11");
  WriteTextFile(dir / "manifest.json", manifest.dump());
  // An image of another size.
  const std::string third = manifest["images"][2];
  WriteGray16(dir / third, Plane<uint16_t>(32, 48, 0));
  ExpectRejected(dir, third);
  // A truncated image.
  WriteGray16(dir / third, Plane<uint16_t>(64, 48, 7));
  const std::string bytes = ReadTextFile(dir / third);
  WriteTextFile(dir / third, bytes.substr(0, bytes.size() / 3));
  ExpectRejected(dir, third);
  WriteGray16(dir / third, Plane<uint16_t>(64, 48, 7));
  // A missing matrix file.
  fs::remove(dir / "model.multiplex.txt");
  ExpectRejected(dir, "model.multiplex.txt");
}

TEST(CaptureRecoveryTest, FailedRecoveryWritesNothing) {
  const fs::path dir = SimulateSmall("recover_nothing", ModelType::kGray);
  fs::remove(dir / "pattern_0003.png");
  EXPECT_THROW(RecoverCapture(dir, {}), InputError);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace mesoscan
