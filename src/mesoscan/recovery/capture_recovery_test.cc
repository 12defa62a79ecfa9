#include "mesoscan/recovery/capture_recovery.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/geometry/light_grid.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/io/npy.h"
#include "mesoscan/simulation/simulated_capture.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/parallel.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

// A simulated capture of a built-in sample in the two-screen setup, the
// camera `width` x 3/4 of it, in a fresh folder.
fs::path Simulate(const std::string& name, int width, const Model& model,
                  const std::string& sample, const SimulateOptions& options) {
  const fs::path dir = FreshTempDir(name);
  TwoScreenOptions o;
  o.camera_width = width;
  o.camera_height = width * 3 / 4;
  WriteSimulatedCapture(dir, MakeTwoScreenSetup(o), model,
                        *MakeBuiltInSample(sample), options);
  return dir;
}

fs::path SimulateSmall(const std::string& name, ModelType type,
                       bool single = false, int lights = 32) {
  SimulateOptions options;
  options.single_sources = single;
  return Simulate(name, 64, CreateModel(type, lights, lights), "wall", options);
}

std::size_t HasNormalCount(const NormalMap& n) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < n.size(); ++i) count += HasNormal(n.data()[i]);
  return count;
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

// LCD panels dim away from their normal (cos^k, thesis fig. 4.1). White
// normalisation cancels it for the bits, but the glossy-spill test compares
// white levels across the screen: without the fitted falloff it took the
// dimming for a lumpy lobe and switched itself off (1316 wrong normals on
// 320x240 bumps at k = 4). The fitted falloff (used only where it explains
// the spread, so k = 0 keeps the plain model) must reject spill as k = 0 does:
// no normal off by more than 5 degrees, and a mean within 0.1 degree.
// RecoverImages on the capture's images read back must give RecoverCapture's
// normals bit for bit.
void ExpectInMemoryRecoveryEqualsFiles(const fs::path& dir,
                                       const RecoverOptions& options) {
  const Recovery files = RecoverCapture(dir, options);
  const CaptureManifest m = ReadCaptureManifest(dir);
  std::vector<Plane<uint16_t>> patterns;
  for (const fs::path& p : m.images) patterns.push_back(ReadIntensity(p));
  const Recovery memory = RecoverImages(
      files.setup, files.model, std::move(patterns), ReadIntensity(m.black),
      m.white.empty() ? Plane<uint16_t>() : ReadIntensity(m.white), options);
  ASSERT_EQ(memory.normals.size(), files.normals.size());
  long differ = 0, with_normal = 0;
  for (std::size_t i = 0; i < files.normals.size(); ++i) {
    const Eigen::Vector3f a = memory.normals.data()[i],
                          b = files.normals.data()[i];
    with_normal += HasNormal(b);
    differ += HasNormal(a) != HasNormal(b) || (HasNormal(b) && a != b);
  }
  EXPECT_EQ(differ, 0) << dir;
  EXPECT_GT(with_normal, 50) << dir;
}

TEST(CaptureRecoveryTest, InMemoryRecoveryEqualsRecoveryFromTheFiles) {
  ExpectInMemoryRecoveryEqualsFiles(
      SimulateSmall("memory_codify", ModelType::kGrayComplements),
      RecoverOptions());
  RecoverOptions decode;
  decode.method = RecoveryMethod::kDecode;
  ExpectInMemoryRecoveryEqualsFiles(
      SimulateSmall("memory_decode", ModelType::kCoded, false, 16), decode);
}

TEST(CaptureRecoveryTest, SpillRejectionCopesWithLcdFalloff) {
  TwoScreenOptions o;
  o.camera_width = 160;
  o.camera_height = 120;
  double means[2];
  for (int i = 0; i < 2; ++i) {
    const fs::path dir = FreshTempDir("recover_falloff" + std::to_string(i));
    SimulateOptions options;
    options.render.lcd_falloff = i == 0 ? 0 : 4;
    const auto sample = MakeBuiltInSample("bumps");
    WriteSimulatedCapture(dir, MakeTwoScreenSetup(o),
                          CreateModel(ModelType::kGrayComplements, 64, 64),
                          *sample, options);
    const Recovery r = RecoverCapture(dir, RecoverOptions());
    const NormalMap truth = ReadNormalsNpy(dir / "truth" / "normals.npy");
    long count = 0, wrong = 0;
    means[i] = MeanDegrees(r.normals, truth, &count);
    for (std::size_t p = 0; p < truth.size(); ++p)
      if (HasNormal(r.normals.data()[p]) && HasNormal(truth.data()[p]) &&
          r.normals.data()[p].dot(truth.data()[p]) < std::cos(5 * M_PI / 180))
        ++wrong;
    EXPECT_EQ(wrong, 0) << "falloff " << options.render.lcd_falloff;
    EXPECT_GT(count, 4000);
  }
  EXPECT_NEAR(means[1], means[0], 0.1);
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

TEST(CaptureRecoveryTest, AMissingFrameIsRefusedByName) {
  const fs::path dir = SimulateSmall("recover_missing", ModelType::kGray);
  fs::remove(dir / "pattern_0003.png");
  ExpectRejected(dir,
                 "lists missing image " + (dir / "pattern_0003.png").string());
}

// Outputs go in all together or not at all: a write that cannot finish
// (here: a folder where slopes.npy goes) leaves --out as it was, and a
// re-run into a folder of earlier results replaces them.
TEST(CaptureRecoveryTest, WriteRecoveryIsAllOrNothing) {
  const fs::path dir = SimulateSmall("recover_all_or_none", ModelType::kGray);
  const Recovery r = RecoverCapture(dir, {});
  const fs::path out = dir / "out";
  WriteRecovery(out, r);
  WriteTextFile(out / "notes.txt", "mine");
  const auto written = fs::last_write_time(out / "normals.npy");
  fs::remove(out / "slopes.npy");
  fs::create_directories(out / "slopes.npy" / "blocker");
  EXPECT_THROW(WriteRecovery(out, r), InputError);
  EXPECT_EQ(fs::last_write_time(out / "normals.npy"), written);
  fs::remove_all(out / "slopes.npy");
  WriteRecovery(out, r);
  EXPECT_TRUE(fs::exists(out / "slopes.npy"));
  EXPECT_EQ(ReadTextFile(out / "notes.txt"), "mine");
  int temporaries = 0;
  for (const auto& e : fs::directory_iterator(dir))
    temporaries += e.path().filename().string().rfind(".tmp", 0) == 0;
  EXPECT_EQ(temporaries, 0);
  // A broken write leaves no --out at all when there was none.
  EXPECT_THROW(WriteRecovery(dir / "black.png" / "out", r), InputError);
}

}  // namespace
}  // namespace mesoscan

namespace mesoscan {
namespace {

// A PHASESHIFT capture of `sample` (96x72 unless `width` is given, 4:3),
// rendered from the pattern images.
fs::path SimulatePhase(const std::string& name, const std::string& sample,
                       bool mirror, double phong, int footprint = 3,
                       bool relief_heights = false, int width = 96,
                       double specular = 1, double albedo = 0) {
  SimulateOptions options;
  options.render.perfect_mirror = mirror;
  options.render.footprint_samples = footprint;
  options.render.relief_heights = relief_heights;
  options.render.phong_exponent = phong;
  options.render.specular = specular;
  options.render.diffuse_albedo = albedo;
  options.render.noise_sigma = 0.002;
  return Simulate(name, width, CreatePhaseShiftModel({4096, 256, 32}, 4),
                  sample, options);
}

// Mean angular error and coverage of the pixels whose mirror ray sees a
// screen.
void Score(const fs::path& dir, const Recovery& r, double* mean,
           double* coverage) {
  const NormalMap truth = ReadNormalsNpy(dir / "truth" / "normals.npy");
  const Plane<uint8_t> sees = ReadGray8(dir / "truth" / "sees_screen.png");
  long count = 0, seen = 0, decoded = 0;
  *mean = MeanDegrees(r.normals, truth, &count);
  for (std::size_t i = 0; i < sees.size(); ++i)
    if (sees.data()[i]) {
      ++seen;
      decoded += HasNormal(r.normals.data()[i]);
    }
  *coverage = seen ? double(decoded) / seen : 0;
}

TEST(PhaseRecoveryTest, MirrorNormalsAreNotQuantised) {
  // 24 patterns + black + white. One screen pixel (0.27 mm) at ~500 mm of
  // mirror path moves a normal by ~0.016 degrees; the decoder resolves a
  // small fraction of that: the bound is the 0.03-degree aim for mirrors. Truth
  // is the normal at the pixel centre, so the footprint is point-sampled here:
  // a 96x72 pixel spans 0.5 mm of a curved bump, whose mean reflection is
  // not its centre's (the 320x240 runs in docs/ measure that).
  for (const char* sample : {"flat", "bumps"}) {
    const fs::path dir =
        SimulatePhase(std::string("phase_") + sample, sample, true, 200, 1);
    const Recovery r = RecoverCapture(dir, RecoverOptions());
    EXPECT_EQ(r.method, RecoveryMethod::kPhase);
    double mean, coverage;
    Score(dir, r, &mean, &coverage);
    EXPECT_LT(mean, 0.03) << sample;
    EXPECT_GT(coverage, 0.85) << sample;
    EXPECT_EQ(CoarseContrastWarning(r.positions, PhaseDecodeOptions()), "")
        << sample;
    // Confidence is the fine period's contrast: near 1 on a mirror.
    long confident = 0, with_normal = 0;
    for (std::size_t i = 0; i < r.normals.size(); ++i)
      if (HasNormal(r.normals.data()[i])) {
        ++with_normal;
        confident += r.confidence.data()[i] > 0.5;
      }
    EXPECT_GT(confident, 0.8 * with_normal) << sample;
  }
}

// Normals more than `degrees` from the truth at their pixel centre.
long WrongNormals(const fs::path& dir, const Recovery& r, double degrees) {
  const NormalMap truth = ReadNormalsNpy(dir / "truth" / "normals.npy");
  long wrong = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Eigen::Vector3f a = r.normals.data()[i], b = truth.data()[i];
    if (HasNormal(a) && HasNormal(b) &&
        std::atan2(a.cross(b).norm(), a.dot(b)) > degrees * M_PI / 180)
      ++wrong;
  }
  return wrong;
}

TEST(PhaseRecoveryTest, FootprintsThatMostlySeeNoScreenAreRejected) {
  // A 3x3-sampled footprint on a brick edge or the coin's rim has facets
  // that reflect no screen: the rest decodes cleanly to a normal that need
  // not be the pixel centre's (tens of degrees off). Their white level gives
  // them away; without the test many are reported. (The coin keeps a few at
  // this size whose footprint sees two screen places: its rim changes its
  // normal by 20-40 degrees from one pixel to the next.)
  for (const char* sample : {"wall", "coin"}) {
    const fs::path dir = SimulatePhase(std::string("phase_mixed_") + sample,
                                       sample, true, 200, 3, false, 192);
    const Recovery r = RecoverCapture(dir, RecoverOptions());
    long with_normal = 0;
    for (std::size_t i = 0; i < r.normals.size(); ++i)
      with_normal += HasNormal(r.normals.data()[i]);
    const long wrong = WrongNormals(dir, r, 5);
    EXPECT_LE(wrong, 0.001 * with_normal) << sample;
    double mean, coverage;
    Score(dir, r, &mean, &coverage);
    EXPECT_GT(coverage, 0.4) << sample;
    RecoverOptions off;
    off.phase.min_white_share = 0;
    off.mask = MaskMode::kAll;  // the lit mask alone rejects most of them
    EXPECT_GT(WrongNormals(dir, RecoverCapture(dir, off), 5),
              10 * std::max(1L, wrong))
        << sample;
  }
}

TEST(PhaseRecoveryTest, MicroPeriodChanceAgreementsAreRejectedByNeighbours) {
  // Micro periods only (no screen-wide one): a coin footprint that saw two
  // places can agree with a third by chance. Such normals stand alone or
  // disagree with all around them (measured at 192x144: 29 normals > 5 deg
  // off without the test, none with it, at 32 % of the pixels against 39 %).
  SimulateOptions options;
  options.render.perfect_mirror = true;
  options.render.noise_sigma = 0.002;
  const fs::path dir =
      Simulate("phase_micro_coin", 192,
               CreatePhaseShiftModel({97, 89, 83, 79}, 3), "coin", options);
  const Recovery r = RecoverCapture(dir, RecoverOptions());
  EXPECT_EQ(WrongNormals(dir, r, 5), 0);
  double mean, coverage;
  Score(dir, r, &mean, &coverage);
  EXPECT_LT(mean, 0.05);
  EXPECT_GT(coverage, 0.25);
  RecoverOptions off;
  off.neighbours.min_neighbours = 0;
  EXPECT_GT(WrongNormals(dir, RecoverCapture(dir, off), 5), 10);
}

TEST(PhaseRecoveryTest, DiffuseLightOnPlasticIsRemovedBeforeDecoding) {
  // Plastic (albedo 0.25, a 4 % highlight): the screen-wide period's diffuse
  // reflection shifts its phase, and every finer period agrees with the
  // shifted place. The lit screen's predicted diffuse light is removed
  // first (measured: median diffuse share 0.66), and a pixel whose
  // highlight does not clear the prediction's uncertainty is refused.
  const fs::path dir = SimulatePhase("phase_plastic", "bumps", false, 200, 3,
                                     false, 96, 0.04, 0.25);
  const Recovery r = RecoverCapture(dir, RecoverOptions());
  EXPECT_TRUE(r.diffuse_removal.applied);
  EXPECT_GT(r.diffuse_removal.diffuse_share, 0.5);
  // This simulator's highlight (Phong k_s 0.04 over albedo 0.25 lit by the
  // whole screen) is too weak for the diffuse level's uncertainty nearly
  // everywhere: the uncertainty could move the 4096-px period by more than
  // a quarter of the 256-px one. Those pixels are refused, none is decoded
  // wrong. (Measured: 6912 of 6912 refused. On Cycles's plastic, whose
  // highlight is a third of its diffuse level, the removal decodes it:
  // reference_render_test.cc.)
  EXPECT_EQ(WrongNormals(dir, r, 2), 0);
  EXPECT_GT(r.diffuse_removal.refused, r.diffuse_removal.lit / 2);
  // Without the removal the contrast test refuses most pixels, and the
  // user is told why and what to do.
  RecoverOptions off;
  off.diffuse_removal.enabled = false;
  const Recovery kept = RecoverCapture(dir, off);
  EXPECT_EQ(WrongNormals(dir, kept, 2), 0);
  EXPECT_GT(kept.positions.low_coarse_contrast, kept.positions.lit / 2);
  EXPECT_NE(CoarseContrastWarning(kept.positions, PhaseDecodeOptions())
                .find("--display-profile"),
            std::string::npos);
  // Without that test too nearly every pixel gets a normal degrees off.
  off.phase.min_coarse_contrast = 0;
  // (The coarse contrast alone also says "a wide lobe": the edge margin of
  // one lobe sigma and the lobe fit reject most of them too. Both are off
  // to test this rule alone.)
  off.correct_lobes = false;
  off.phase.edge_margin = 0;
  EXPECT_GT(WrongNormals(dir, RecoverCapture(dir, off), 2), 500);
}

TEST(PhaseRecoveryTest, RefiningAtTheIntegratedHeightBeatsTheBasePlane) {
  // Rendered at the bumps' true heights (up to ~1 mm above the plane): the
  // base-plane assumption puts each surface point up to 1 mm off along its
  // ray, which tilts L and V by up to ~0.2 mrad. One pass at the integrated
  // height removes most of it (measured at 320x240: 0.021 -> 0.011 deg).
  const fs::path dir =
      SimulatePhase("phase_heights", "bumps", true, 200, 1, true);
  RecoverOptions o;
  double plain, refined, coverage;
  const Recovery r0 = RecoverCapture(dir, o);
  Score(dir, r0, &plain, &coverage);
  o.refine_height = 1;
  const Recovery r1 = RecoverCapture(dir, o);
  Score(dir, r1, &refined, &coverage);
  EXPECT_LT(refined, 0.75 * plain);
  // The height it used rests on the plane and reaches the bumps' ~1 mm.
  float top = 0;
  for (std::size_t i = 0; i < r1.height.size(); ++i)
    if (std::isfinite(r1.height.data()[i]))
      top = std::max(top, r1.height.data()[i]);
  EXPECT_GT(top, 0.5);
  EXPECT_LT(top, 1.5);
}

// Median of the recovered Phong exponents (NaN with fewer than 100).
float MedianGloss(const Recovery& r) {
  std::vector<float> gloss;
  for (std::size_t i = 0; i < r.gloss.size(); ++i)
    if (std::isfinite(r.gloss.data()[i])) gloss.push_back(r.gloss.data()[i]);
  if (gloss.size() < 100) return std::numeric_limits<float>::quiet_NaN();
  std::nth_element(gloss.begin(), gloss.begin() + gloss.size() / 2,
                   gloss.end());
  return gloss[gloss.size() / 2];
}

TEST(PhaseRecoveryTest, GlossyLobeCentreAndGloss) {
  // Phong n = 200: the lobe (sigma ~ 1/sqrt(n) = 4 degrees of light
  // direction, ~70 screen pixels) wipes out the 32 px period; the lobe's
  // centre from the coarser ones is within the 0.5-degree aim for glossy
  // samples on average, and its width gives back a Phong exponent of the right
  // order.
  const fs::path dir = SimulatePhase("phase_glossy", "bumps", false, 200);
  const Recovery r = RecoverCapture(dir, RecoverOptions());
  double mean, coverage;
  Score(dir, r, &mean, &coverage);
  EXPECT_LT(mean, 0.5);
  EXPECT_GT(coverage, 0.3);  // lobes cut by an edge or the gap are rejected
  const float median = MedianGloss(r);
  EXPECT_GT(median, 100);
  EXPECT_LT(median, 400);
}

TEST(PhaseRecoveryTest, WideGlossyLobesAreTracedToTheirMirrorPoints) {
  // Phong n = 30: a lobe of ~10 degrees (sigma ~ 180 screen pixels) that
  // only the 4096 px period resolves. Its centroid on the oblique screens
  // lies ~1.4 degrees of normal off the mirror point (measured 1.42 on this
  // capture); the fitted lobe puts it back within the 0.5-degree aim
  // (measured 0.27), and its exponent is the simulated one's order.
  const fs::path dir = SimulatePhase("phase_glossy30", "bumps", false, 30);
  RecoverOptions plain;
  plain.correct_lobes = false;
  const Recovery uncorrected = RecoverCapture(dir, plain);
  const Recovery r = RecoverCapture(dir, RecoverOptions());
  double mean_plain, coverage_plain, mean, coverage;
  Score(dir, uncorrected, &mean_plain, &coverage_plain);
  Score(dir, r, &mean, &coverage);
  EXPECT_GT(mean_plain, 1.0);
  EXPECT_LT(mean, 0.5);
  EXPECT_LT(mean, 0.4 * mean_plain);
  EXPECT_GT(coverage, 0.8 * coverage_plain);  // fits that miss are rejected
  EXPECT_EQ(WrongNormals(dir, r, 5), 0);
  EXPECT_NEAR(MedianGloss(r), 30, 10);
}

TEST(PhaseRecoveryTest, DisplayFalloffIsFittedToTheWhiteLevels) {
  // A mirror under a display that dims as cos^4 off its normal: the white
  // level of each pixel is that falloff at its decoded screen point. Without
  // falloff the fit finds nothing to explain and assumes none.
  for (const double k : {0.0, 4.0}) {
    SimulateOptions options;
    options.render.perfect_mirror = true;
    options.render.footprint_samples = 1;
    options.render.lcd_falloff = k;
    options.render.noise_sigma = 0.002;
    const fs::path dir =
        Simulate("phase_falloff", 96, CreatePhaseShiftModel({4096, 256, 32}, 4),
                 "bumps", options);
    const Recovery r = RecoverCapture(dir, RecoverOptions());
    double explained = 0;
    const double fitted = EstimateLcdFalloff(r.setup, SurfacePoints(r.setup),
                                             r.positions, &explained);
    if (k == 0) {
      EXPECT_EQ(r.lcd_falloff, 0);
      EXPECT_LT(fitted, 0.5);
    } else {
      EXPECT_NEAR(fitted, k, 0.3);
      EXPECT_GT(explained, 0.8);
      EXPECT_NEAR(r.lcd_falloff, k, 0.3);
    }
  }
}

TEST(PhaseRecoveryTest, BadLobeCorrectionOptionsAreInputErrors) {
  const std::vector<std::function<void(LobeCorrectionOptions*)>> spoilers = {
      [](LobeCorrectionOptions* o) { o->lobe_samples = 1; },
      [](LobeCorrectionOptions* o) { o->iterations = 0; },
      [](LobeCorrectionOptions* o) { o->lcd_falloff = -2; },  // -1: fit it
      [](LobeCorrectionOptions* o) { o->min_falloff_share = 1.5; },
      [](LobeCorrectionOptions* o) { o->max_residual = 0; },
      [](LobeCorrectionOptions* o) { o->max_width_error = 0; },
      [](LobeCorrectionOptions* o) { o->window = -1; },
      [](LobeCorrectionOptions* o) { o->min_blur = -1; },
  };
  for (std::size_t k = 0; k < spoilers.size(); ++k) {
    RecoverOptions o;
    spoilers[k](&o.lobe);
    EXPECT_THROW(o.Check(), InputError) << "spoiler " << k;
  }
}

TEST(PhaseRecoveryTest, InMemoryRecoveryEqualsRecoveryFromTheFiles) {
  RecoverOptions options;
  options.refine_height = 1;
  ExpectInMemoryRecoveryEqualsFiles(
      SimulatePhase("phase_memory", "bumps", true, 200), options);
}

TEST(PhaseRecoveryTest, WrongImageCountAndMethodAreInputErrors) {
  const fs::path dir = SimulatePhase("phase_bad", "flat", true, 200);
  RecoverOptions o;
  o.method = RecoveryMethod::kCodify;
  EXPECT_THROW(RecoverCapture(dir, o), InputError);
  // And the other way round: phase decoding or height refinement of a
  // light-grid capture.
  const fs::path coded = SimulateSmall("phase_bad_coded", ModelType::kGray);
  o.method = RecoveryMethod::kPhase;
  EXPECT_THROW(RecoverCapture(coded, o), InputError);
  o = RecoverOptions();
  o.refine_height = 1;
  EXPECT_THROW(RecoverCapture(coded, o), InputError);
  nlohmann::json j = nlohmann::json::parse(ReadTextFile(dir / "manifest.json"));
  j["images"].erase(j["images"].size() - 1);
  WriteTextFile(dir / "manifest.json", j.dump());
  try {
    RecoverCapture(dir, RecoverOptions());
    ADD_FAILURE() << "accepted 23 images";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs 24"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mesoscan

namespace mesoscan {
namespace {

TEST(DiffuseFallbackTest, MatteBumpsGetPhotometricStereoNormals) {
  // No highlight at all (k_s = 0, albedo 0.5): codification finds nothing;
  // the fallback fits a N . D_j to the 26 diffuse responses. The renderer's
  // point lights (64 x 64 block centres) and the fallback's 32 px screen
  // cells describe the same light to well under a degree; the bound leaves
  // room for the bumps' slopes near the image edge, where D_j is
  // interpolated from a coarse grid.
  SimulateOptions options;
  options.render.specular = 0;
  options.render.diffuse_albedo = 0.5;
  options.render.noise_sigma = 0.001;
  const fs::path dir = Simulate(
      "diffuse_fallback", 96, CreateModel(ModelType::kGrayComplements, 64, 64),
      "bumps", options);
  // Directly on the images: every pixel is a candidate.
  const CaptureManifest manifest = ReadCaptureManifest(dir);
  std::vector<Plane<uint16_t>> images;
  for (const auto& p : manifest.images) images.push_back(ReadIntensity(p));
  const Plane<uint16_t> black = ReadIntensity(manifest.black);
  const mesoscan::Setup setup = ReadSetup(manifest.setup);
  NormalMap normals(96, 72, NoNormal());
  Plane<uint8_t> flags;
  const long filled =
      DiffuseFallback(ReadModel(manifest.model), setup, ViewsOf(images),
                      black.View(), DiffuseFallbackOptions(), &normals, &flags);
  const NormalMap truth = ReadNormalsNpy(dir / "truth" / "normals.npy");
  long count = 0;
  const double mean = MeanDegrees(normals, truth, &count);
  EXPECT_GT(filled, 0.9 * 96 * 72);
  EXPECT_EQ(count, filled);
  EXPECT_LT(mean, 2.0);
  // Through recover: matte pixels that codification left empty are filled
  // and marked 128 in mask.png.
  RecoverOptions ro;
  ro.diffuse_fallback = true;
  const Recovery r = RecoverCapture(dir, ro);
  WriteRecovery(dir / "out", r);
  const Plane<uint8_t> mask = ReadGray8(dir / "out" / "mask.png");
  long marked = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) marked += mask.data()[i] == 128;
  long diffuse = 0;
  for (std::size_t i = 0; i < r.diffuse.size(); ++i)
    diffuse += r.diffuse.data()[i] == 255;
  EXPECT_GT(marked, 0);
  EXPECT_EQ(marked, diffuse);
  // Codification reports no highlight on a matte pixel: every normal is the
  // fallback's (before the strong-bit test it decoded diffuse differences
  // into codes: most pixels, with errors of degrees).
  EXPECT_EQ(diffuse, static_cast<long>(HasNormalCount(r.normals)));
  RecoverOptions plain;
  EXPECT_EQ(HasNormalCount(RecoverCapture(dir, plain).normals), 0);
  // The test can fail: without it (and without the diffuse removal, which
  // finds no highlight above the diffuse light and refuses them too).
  plain.codify.min_strong_share = 0;
  plain.diffuse_removal.enabled = false;
  EXPECT_GT(HasNormalCount(RecoverCapture(dir, plain).normals), 96 * 72 / 2);
}

// Mirror captures rendered with `setup` and `model` (perfect mirror,
// point-sampled footprints, 96x72): what another system showed, on the
// screens it has.
fs::path SimulateShown(const std::string& name, const Setup& setup,
                       const Model& model, const std::string& sample) {
  SimulateOptions options;
  options.render.perfect_mirror = true;
  options.render.footprint_samples = 1;
  options.render.noise_sigma = 0.002;
  const fs::path dir = FreshTempDir(name);
  WriteSimulatedCapture(dir, setup, model, *MakeBuiltInSample(sample), options);
  return dir;
}

Setup SmallTwoScreens() {
  TwoScreenOptions o;
  o.camera_width = 96;
  o.camera_height = 72;
  return MakeTwoScreenSetup(o);
}

// Periods in cycles per axis, a phase origin and direction of its own per
// axis, a value range of 40..240 (pre-compensated for the gamma 2.2 the
// renderer's display has).
Model ShownPhaseModel() {
  Model m = CreatePhaseShiftModel({4096, 256, 32}, 4);
  m.phase.periods = {0.9, 15, 120};       // 4267, 256 and 32 px of 3840
  m.phase.periods_y = {0.9, 4.2, 33.75};  // 1200, 257 and 32 px of 1080
  m.phase.cycles = true;
  m.phase.origin[0] = 0.3;
  m.phase.direction[0] = -1;
  m.phase.origin[1] = 1;
  m.phase.direction[1] = -1;
  m.phase.value_min = 40;
  m.phase.value_max = 240;
  m.Check();
  return m;
}

TEST(PhaseRecoveryTest, ModelsOfWhatWasShownDecodeAsTheDefaultDoes) {
  // The bound of MirrorNormalsAreNotQuantised: the model's origins,
  // directions, separate periods and narrower range change nothing but the
  // contrast, which counts against the range.
  for (const char* sample : {"flat", "bumps"}) {
    const fs::path dir =
        SimulateShown(std::string("shown_") + sample, SmallTwoScreens(),
                      ShownPhaseModel(), sample);
    const Recovery r = RecoverCapture(dir, RecoverOptions());
    double mean, coverage;
    Score(dir, r, &mean, &coverage);
    EXPECT_LT(mean, 0.03) << sample;
    EXPECT_GT(coverage, 0.85) << sample;
    EXPECT_FALSE(r.linearised);
    EXPECT_GT(r.positions.coarse_contrast_reference, 0.95) << sample;
  }
}

// The screen point each normal implies: its mirror ray from the pixel's
// base-plane point, traced to the screens.
ScreenPointMap ScreenPointsByTracing(const Setup& setup,
                                     const SurfacePoints& points,
                                     const NormalMap& normals) {
  ScreenPointMap out(normals.width(), normals.height());
  ParallelFor(0, normals.height(), [&](long y0, long y1) {
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      for (int x = 0; x < normals.width(); ++x) {
        const Eigen::Vector3f n = normals(x, y);
        const Eigen::Vector3f p = points(x, y);
        if (!HasNormal(n) || !p.allFinite()) continue;
        const Eigen::Vector3d pd = p.cast<double>(), nd = n.cast<double>();
        const Eigen::Vector3d v = -pd.normalized();  // toward the camera
        const Eigen::Vector3d r = 2 * nd.dot(v) * nd - v;
        const std::optional<ScreenHit> hit = setup.TraceToScreens(pd, r);
        if (!hit) continue;
        out.point(x, y) = setup.screens[hit->screen]
                              .PointInCamera(hit->sx, hit->sy)
                              .cast<float>();
        out.screen(x, y) = static_cast<uint8_t>(hit->screen + 1);
      }
    }
  });
  return out;
}

TEST(PhaseRecoveryTest, ScreenPointsAndSlopesAreWrittenForEveryMethod) {
  // Phase: the decoded screen point against the truth's mirror ray from the
  // pixel's base-plane point (flat mirror: the truth's own point); 0.03 deg
  // of normal at ~500 mm of path is ~0.5 mm, the bound.
  const fs::path dir = SimulateShown("points_phase", SmallTwoScreens(),
                                     ShownPhaseModel(), "flat");
  const Recovery r = RecoverCapture(dir, RecoverOptions());
  const NormalMap truth = ReadNormalsNpy(dir / "truth" / "normals.npy");
  const ScreenPointMap expected =
      ScreenPointsByTracing(r.setup, SurfacePoints(r.setup), truth);
  std::vector<double> distance;
  for (std::size_t i = 0; i < r.normals.size(); ++i) {
    if (!HasNormal(r.normals.data()[i])) continue;
    ASSERT_NE(r.screen_points.screen.data()[i], 0);
    ASSERT_EQ(r.screen_points.screen.data()[i], expected.screen.data()[i]);
    distance.push_back(
        (r.screen_points.point.data()[i] - expected.point.data()[i]).norm());
  }
  ASSERT_GT(distance.size(), 1000u);
  std::nth_element(distance.begin(), distance.begin() + distance.size() / 2,
                   distance.end());
  EXPECT_LT(distance[distance.size() / 2], 0.5);
  // The files: slopes follow the normals in the sample frame; screen points
  // are NaN exactly where there is no normal.
  WriteRecovery(dir / "result", r);
  const NpyArray slopes = ReadNpy(dir / "result" / "slopes.npy");
  const NpyArray points = ReadNpy(dir / "result" / "screen_points.npy");
  ASSERT_EQ(slopes.shape, (std::vector<std::size_t>{72, 96, 2}));
  ASSERT_EQ(points.shape, (std::vector<std::size_t>{72, 96, 3}));
  const Eigen::Matrix3f sample_from_camera =
      r.setup.SampleFromCamera().cast<float>();
  for (std::size_t i = 0; i < r.normals.size(); ++i) {
    const bool has = HasNormal(r.normals.data()[i]);
    EXPECT_EQ(std::isfinite(points.values[3 * i]), has);
    if (!has) continue;
    const Eigen::Vector3f n = sample_from_camera * r.normals.data()[i];
    EXPECT_NEAR(slopes.values[2 * i], -n.x() / n.z(), 1e-6);
    EXPECT_NEAR(slopes.values[2 * i + 1], -n.y() / n.z(), 1e-6);
  }
  // A light-grid capture: the screen point is its light's centre.
  const fs::path gray =
      SimulateSmall("points_gray", ModelType::kGrayComplements);
  const Recovery g = RecoverCapture(gray, RecoverOptions());
  const Model model = ReadModel(gray / "model.xml");
  const LightGrid grid(g.setup, model.horizontal_lights, model.vertical_lights);
  long checked = 0;
  for (std::size_t i = 0; i < g.normals.size(); ++i) {
    const int light = g.lights.light.data()[i];
    if (!HasNormal(g.normals.data()[i]) || light < 0) continue;
    bool refined = false;
    for (const auto& f : g.lights.refined) refined |= f.pixel == long(i);
    if (refined) continue;
    EXPECT_LT(
        (g.screen_points.point.data()[i].cast<double>() - grid.Position(light))
            .norm(),
        1e-2);
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

TEST(PhaseRecoveryTest, UncompensatedPatternsAreLinearisedByTheResponse) {
  // SOFAST's way: values 50..255 linear in the cosine (gamma 1), shown on a
  // display of gamma 2.2 whose response the setup holds. Linearised, the
  // sinusoids are sinusoids again (the mirror bound); read as light, three
  // steps see the second harmonic in their phase and means that no sinusoid
  // over the range has (the noise estimate then refuses the pixels).
  mesoscan::Setup setup = SmallTwoScreens();
  for (int v = 0; v <= 255; v += 15) {
    setup.response.values.push_back(v);
    setup.response.light.push_back(0.002 + std::pow(v / 255.0, 2.2));
  }
  Model model = CreatePhaseShiftModel({4096, 256, 32}, 3, 1.0);
  model.phase.value_min = 50;
  const fs::path dir = SimulateShown("linearised", setup, model, "bumps");
  const Recovery r = RecoverCapture(dir, RecoverOptions());
  EXPECT_TRUE(r.linearised);
  double mean, coverage;
  Score(dir, r, &mean, &coverage);
  EXPECT_LT(mean, 0.03);
  EXPECT_GT(coverage, 0.85);
  // The same photos with no response to linearise them.
  const CaptureManifest m = ReadCaptureManifest(dir);
  std::vector<Plane<uint16_t>> patterns;
  for (const fs::path& p : m.images) patterns.push_back(ReadIntensity(p));
  mesoscan::Setup without = setup;
  without.response = DisplayResponse();
  const Recovery raw =
      RecoverImages(without, model, std::move(patterns), ReadIntensity(m.black),
                    ReadIntensity(m.white), RecoverOptions());
  EXPECT_FALSE(raw.linearised);
  double raw_mean, raw_coverage;
  Score(dir, raw, &raw_mean, &raw_coverage);
  EXPECT_TRUE(raw_coverage < 0.5 * coverage || raw_mean > 3 * mean)
      << raw_coverage << " " << raw_mean;
  // Without black and white frames nothing can be linearised.
  std::vector<Plane<uint16_t>> again;
  for (const fs::path& p : m.images) again.push_back(ReadIntensity(p));
  EXPECT_THROW(RecoverImages(setup, model, std::move(again), Plane<uint16_t>(),
                             Plane<uint16_t>(), RecoverOptions()),
               InputError);
}

TEST(PhaseRecoveryTest, LinearisationRecoversTheShownValues) {
  // Photos of a response of gamma 2.2 plus a black level, each pixel with
  // its own gain: per pixel between black and white, each photo maps back to
  // the value shown, within the 16-bit scale and the table's linear pieces
  // (15 values apart: 0.3 % of full scale).
  DisplayResponse response;
  for (int v = 0; v <= 255; v += 15) {
    response.values.push_back(v);
    response.light.push_back(0.01 + std::pow(v / 255.0, 2.2));
  }
  const int w = 16, h = 8;
  Plane<uint16_t> black(w, h), white(w, h);
  std::vector<double> shown = {50, 90, 128, 200, 255, 0};
  std::vector<Plane<uint16_t>> photos;
  for (std::size_t k = 0; k < shown.size(); ++k) photos.emplace_back(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double gain = 20000 + 2500 * x + 1000 * y, offset = 300 + 10 * x;
      black(x, y) = static_cast<uint16_t>(offset);
      white(x, y) = static_cast<uint16_t>(offset + gain);
      for (std::size_t k = 0; k < shown.size(); ++k)
        photos[k](x, y) = static_cast<uint16_t>(
            std::lround(offset + gain * response.ShareOfValue(shown[k])));
    }
  LinearisePhotos(response, "test", &photos, &black, &white);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      EXPECT_EQ(black(x, y), 0);
      EXPECT_EQ(white(x, y), 65535);
      for (std::size_t k = 0; k < shown.size(); ++k)
        EXPECT_NEAR(photos[k](x, y) / 65535.0, shown[k] / 255, 3e-3)
            << x << "," << y << " shown " << shown[k];
    }
}

TEST(PhaseRecoveryTest, AMeasuredScreenShapeIsUsedByRendererAndDecoder) {
  // The left screen bows 10 mm toward the sample at its centre. Rendered and
  // recovered with the shape: the mirror bound. Recovered as if flat: the
  // light directions are off by up to ~10 mm at ~500 mm (~0.6 degree of
  // normal), far above it.
  mesoscan::Setup shaped = SmallTwoScreens();
  Screen& left = shaped.screens[0];
  left.shape.nx = left.shape.ny = 9;
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 9; ++i) {
      const double fx = i / 8.0, fy = j / 8.0;
      left.shape.points.emplace_back(
          fx * left.width_px * left.pixel_pitch_mm.x(),
          fy * left.height_px * left.pixel_pitch_mm.y(),
          -10 * std::sin(M_PI * fx) * std::sin(M_PI * fy));
    }
  const Model model = CreatePhaseShiftModel({4096, 256, 32}, 4);
  const fs::path dir = SimulateShown("shaped", shaped, model, "bumps");
  const Recovery r = RecoverCapture(dir, RecoverOptions());
  double mean, coverage;
  Score(dir, r, &mean, &coverage);
  EXPECT_LT(mean, 0.03);
  EXPECT_GT(coverage, 0.85);
  long on_left = 0;
  for (std::size_t i = 0; i < r.normals.size(); ++i)
    on_left += r.screen_points.screen.data()[i] == 1;
  EXPECT_GT(on_left, 500);
  const CaptureManifest m = ReadCaptureManifest(dir);
  std::vector<Plane<uint16_t>> patterns;
  for (const fs::path& p : m.images) patterns.push_back(ReadIntensity(p));
  mesoscan::Setup flat = shaped;
  flat.screens[0].shape = ScreenShape();
  const Recovery as_flat =
      RecoverImages(flat, model, std::move(patterns), ReadIntensity(m.black),
                    ReadIntensity(m.white), RecoverOptions());
  // Over the pixels that see the bent screen.
  NormalMap left_only = as_flat.normals.Clone(),
            left_shaped = r.normals.Clone();
  for (std::size_t i = 0; i < r.normals.size(); ++i)
    if (r.screen_points.screen.data()[i] != 1)
      left_only.data()[i] = left_shaped.data()[i] = NoNormal();
  const NormalMap truth = ReadNormalsNpy(dir / "truth" / "normals.npy");
  long count = 0;
  EXPECT_LT(MeanDegrees(left_shaped, truth, &count), 0.03);
  EXPECT_GT(MeanDegrees(left_only, truth, &count), 0.1);
}

TEST(CaptureRecoveryTest, AMaskImageLimitsTheNormals) {
  const fs::path dir = SimulateSmall("mask_image", ModelType::kGrayComplements);
  const Recovery all = RecoverCapture(dir, RecoverOptions());
  Plane<uint8_t> half(64, 48, 0);
  for (int y = 0; y < 48; ++y)
    for (int x = 32; x < 64; ++x) half(x, y) = 255;
  WriteGray8(dir / "half.png", half);
  RecoverOptions o;
  o.mask_image = dir / "half.png";
  const Recovery masked = RecoverCapture(dir, o);
  long kept = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      if (x < 32) {
        EXPECT_FALSE(HasNormal(masked.normals(x, y)));
      } else {
        EXPECT_EQ(HasNormal(masked.normals(x, y)),
                  HasNormal(all.normals(x, y)));
        kept += HasNormal(masked.normals(x, y));
      }
    }
  EXPECT_GT(kept, 200);
  // The same half as a polygon: pixel centres x >= 32 (31.5 .. 63.5).
  RecoverOptions polygon;
  polygon.mask_polygon = {
      {31.5, -0.5}, {63.5, -0.5}, {63.5, 47.5}, {31.5, 47.5}};
  const Recovery by_polygon = RecoverCapture(dir, polygon);
  for (std::size_t i = 0; i < masked.normals.size(); ++i)
    EXPECT_EQ(HasNormal(by_polygon.normals.data()[i]),
              HasNormal(masked.normals.data()[i]));
  polygon.mask_polygon.resize(2);
  EXPECT_THROW(RecoverCapture(dir, polygon), InputError);
  // A mask of another size is refused, naming it.
  WriteGray8(dir / "small.png", Plane<uint8_t>(32, 24, 255));
  o.mask_image = dir / "small.png";
  try {
    RecoverCapture(dir, o);
    ADD_FAILURE() << "accepted a 32x24 mask";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("small.png"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("32x24"), std::string::npos);
  }
}

TEST(SampleCoverageTest, CountsTheSamplesPixelsByTruthMaskOrImage) {
  Recovery r;
  const Eigen::Vector3f up(0, 0, -1), none = Eigen::Vector3f::Constant(NAN);
  r.normals = NormalMap(4, 1, none);
  r.normals(0, 0) = r.normals(1, 0) = r.normals(3, 0) = up;
  SampleCoverage c = CoverageOfSample(r);
  EXPECT_EQ(c.basis, "image");
  EXPECT_EQ(c.sample_pixels, 4);
  EXPECT_EQ(c.with_normal, 3);
  r.mask = Plane<uint8_t>(4, 1, 255);
  r.mask(3, 0) = 0;
  c = CoverageOfSample(r);
  EXPECT_EQ(c.basis, "mask");
  EXPECT_EQ(c.sample_pixels, 3);
  EXPECT_EQ(c.with_normal, 2);
  NormalMap truth(4, 1, up);
  truth(0, 0) = none;
  c = CoverageOfSample(r, &truth);
  EXPECT_EQ(c.basis, "truth");
  EXPECT_EQ(c.sample_pixels, 3);
  EXPECT_EQ(c.with_normal, 2);
  EXPECT_NEAR(c.percent(), 66.667, 1e-3);
}

}  // namespace
}  // namespace mesoscan

namespace mesoscan {
namespace {

struct RigCoverage {
  double share = 0;     // of the coin's pixels, with a normal
  double mean_deg = 0;  // over those
};

// The demo's scan (coin, Gray code + complements, `lights` per side, the
// renderer's defaults) at 160 x 120 in `setup`, recovered with the defaults.
RigCoverage CoinCoverage(const std::string& name, const Setup& setup,
                         int lights = 64) {
  const fs::path dir = FreshTempDir(name);
  WriteSimulatedCapture(
      dir, setup, CreateModel(ModelType::kGrayComplements, lights, lights),
      *MakeBuiltInSample("coin"), SimulateOptions());
  const Recovery r = RecoverCapture(dir, RecoverOptions());
  const NormalMap truth = ReadNormalsNpy(dir / "truth" / "normals.npy");
  RigCoverage c;
  c.share = CoverageOfSample(r, &truth).percent() / 100;
  long count = 0;
  c.mean_deg = MeanDegrees(r.normals, truth, &count);
  return c;
}

// The demo's rig, a webcam above a 27" monitor with the sample tilted to
// centre the base plane's reflection, gives 90 % of the coin a normal
// (94 %); without the tilt (90 %: the flat base's reflection falls near the
// camera, at the screen's top edge), with the laptop's smaller panel (76 %)
// or in the thesis's parallel two-screen setup (52 %) it does not. With the
// demo's 96 lights per side the mean error is 0.49 degrees (160 x 120 to
// 640 x 480), under the thesis rig's 0.61; 0.6 bounds it.
TEST(SampleCoverageTest, TheDeskMonitorRigCoversNinetyPercentOfTheCoin) {
  CameraAboveScreenOptions monitor = DeskMonitorOptions(160, 120);
  EXPECT_GT(monitor.sample_tilt_deg, 5);
  const RigCoverage tilted =
      CoinCoverage("coverage_monitor", MakeCameraAboveScreenSetup(monitor), 96);
  EXPECT_GE(tilted.share, 0.90);
  EXPECT_LE(tilted.mean_deg, 0.6);
  monitor.sample_tilt_deg = 0;
  EXPECT_LT(CoinCoverage("coverage_monitor_flat",
                         MakeCameraAboveScreenSetup(monitor), 96)
                .share,
            0.91);
  CameraAboveScreenOptions laptop;
  laptop.camera_width = 160;
  laptop.camera_height = 120;
  laptop.sample_tilt_deg = CentringSampleTilt(laptop);
  EXPECT_LT(
      CoinCoverage("coverage_laptop", MakeCameraAboveScreenSetup(laptop)).share,
      0.85);
  TwoScreenOptions thesis;
  thesis.camera_width = 160;
  thesis.camera_height = 120;
  EXPECT_LT(CoinCoverage("coverage_thesis", MakeTwoScreenSetup(thesis)).share,
            0.6);
}

}  // namespace
}  // namespace mesoscan
