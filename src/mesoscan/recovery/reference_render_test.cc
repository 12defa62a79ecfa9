// Recovery of captures path-traced by Blender's Cycles
// (tools/blender_reference), committed under testdata/reference: light
// that mesoscan's own renderer did not make.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "mesoscan/geometry/tilt_range.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/simulation/samples.h"
#include "mesoscan/simulation/simulated_capture.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

const fs::path kReference = fs::path(MESOSCAN_TESTDATA) / "reference";

// A flat mirror in the desk-monitor rig, 160 x 120, phase shift 4096, 256,
// 32 px x 4 steps, 128 Cycles samples per pixel: each decoded screen
// position against where the pixel's mirror ray, reflected at the setup's
// sample plane, meets the screen. The renderer's and mesoscan's conventions
// (camera, screen frame and pixel origin, texture rows) agree when the
// decode is unbiased: measured median 0.020, p95 0.041 screen pixels, mean
// offset under 0.001 on both axes (the rest is Cycles's sampling of each
// pixel's 3-pixel footprint on the screen).
TEST(ReferenceRenderTest, FlatMirrorDecodesWhereTheGeometrySays) {
  const fs::path capture = kReference / "mirror_flat_phase_160x120";
  ASSERT_TRUE(fs::exists(capture / "manifest.json")) << capture;
  const Recovery r = RecoverCapture(capture, RecoverOptions());
  const mesoscan::Setup& setup = r.setup;
  ASSERT_EQ(setup.screens.size(), 1u);
  const Screen& screen = setup.screens[0];
  const Eigen::Isometry3d screen_from_camera =
      screen.camera_from_screen.inverse();
  const int w = setup.camera.width, h = setup.camera.height;
  std::vector<double> distance;
  double sum_dx = 0, sum_dy = 0;
  long sees = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3d ray = setup.camera.PixelRay(x, y);
      const double t = setup.sample.point.dot(setup.sample.normal) /
                       ray.dot(setup.sample.normal);
      const Eigen::Vector3d p = t * ray;
      const Eigen::Vector3d d =
          ray - 2 * ray.dot(setup.sample.normal) * setup.sample.normal;
      const auto hit = screen.Trace(p, d);
      if (!hit) continue;
      ++sees;
      const Eigen::Vector3f& q = r.screen_points.point(x, y);
      if (!q.allFinite()) continue;
      const Eigen::Vector3d local = screen_from_camera * q.cast<double>();
      const double dx = local.x() / screen.pixel_pitch_mm.x() - hit->x();
      const double dy = local.y() / screen.pixel_pitch_mm.y() - hit->y();
      distance.push_back(std::hypot(dx, dy));
      sum_dx += dx;
      sum_dy += dy;
    }
  ASSERT_EQ(sees, long{w} * h);  // the rig puts the whole view on the screen
  const long n = static_cast<long>(distance.size());
  EXPECT_GE(n, 0.99 * sees);
  std::sort(distance.begin(), distance.end());
  EXPECT_LE(distance[n / 2], 0.05);
  EXPECT_LE(distance[static_cast<long>(0.95 * (n - 1))], 0.1);
  EXPECT_LE(std::abs(sum_dx / n), 0.01);
  EXPECT_LE(std::abs(sum_dy / n), 0.01);
}

// Angles of a recovery's normals to its flat sample's plane.
struct FlatScore {
  long count = 0, over_5 = 0;
  double coverage = 0, mean_deg = 0;
};
FlatScore ScoreFlat(const Recovery& r) {
  const Eigen::Vector3f n = r.setup.sample.normal.cast<float>();
  FlatScore s;
  double sum = 0;
  for (std::size_t i = 0; i < r.normals.size(); ++i) {
    const Eigen::Vector3f& m = r.normals.data()[i];
    if (!HasNormal(m)) continue;
    const double deg = std::acos(std::clamp(m.dot(n), -1.f, 1.f)) * 180 / M_PI;
    sum += deg;
    s.over_5 += deg > 5;
    ++s.count;
  }
  s.coverage = double(s.count) / r.normals.size();
  s.mean_deg = s.count ? sum / s.count : 0;
  return s;
}

// The share of a recovery's normals more than 5 degrees from `truth`
// (where both have one); `count` gets how many were compared.
double Over5Share(const Recovery& r, const NormalMap& truth, long* count) {
  long wrong = 0;
  *count = 0;
  for (std::size_t i = 0; i < r.normals.size(); ++i) {
    const Eigen::Vector3f& m = r.normals.data()[i];
    const Eigen::Vector3f& t = truth.data()[i];
    if (!HasNormal(m) || !HasNormal(t)) continue;
    ++*count;
    wrong += std::acos(std::clamp(m.dot(t), -1.f, 1.f)) > 5 * M_PI / 180;
  }
  return *count ? double(wrong) / *count : 1.0;
}

// The angle (degrees) between two unit normals.
double DegreesBetween(const Eigen::Vector3f& m, const Eigen::Vector3f& t) {
  return std::atan2(m.cross(t).norm(), m.dot(t)) * 180 / M_PI;
}

// The mean angle (degrees) of a recovery's normals to `truth`, where both
// have one.
double MeanDegrees(const Recovery& r, const NormalMap& truth) {
  double sum = 0;
  long count = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Eigen::Vector3f& m = r.normals.data()[i];
    const Eigen::Vector3f& t = truth.data()[i];
    if (!HasNormal(m) || !HasNormal(t)) continue;
    sum += DegreesBetween(m, t);
    ++count;
  }
  return count ? sum / count : 0;
}

// A reference with ray-cast truth recovered three ways: with the defaults,
// with the base plane's diffuse prediction only, and without the removal;
// the normals each gives, their share > 5 deg off, and the defaults' mean.
struct ThreeWays {
  long with = 0, unfitted = 0, without = 0;
  double over5 = 1, over5_unfitted = 1, over5_without = 1, mean_deg = 0;
};
ThreeWays RecoverThreeWays(const std::string& name) {
  const fs::path capture = kReference / name;
  const NormalMap truth = ReadNormalsNpy(capture / "truth" / "normals.npy");
  ThreeWays r;
  const Recovery fitted = RecoverCapture(capture, RecoverOptions());
  r.over5 = Over5Share(fitted, truth, &r.with);
  r.mean_deg = MeanDegrees(fitted, truth);
  RecoverOptions no_fit;
  no_fit.diffuse_removal.fit_normal = false;
  r.over5_unfitted =
      Over5Share(RecoverCapture(capture, no_fit), truth, &r.unfitted);
  RecoverOptions off;
  off.diffuse_removal.enabled = false;
  r.over5_without = Over5Share(RecoverCapture(capture, off), truth, &r.without);
  return r;
}

// A flat capture recovered with the defaults and without the diffuse
// removal.
struct WithAndWithout {
  Recovery removed;
  FlatScore with, without;
};
WithAndWithout RecoverWithAndWithoutRemoval(const fs::path& capture) {
  WithAndWithout w;
  w.removed = RecoverCapture(capture, RecoverOptions());
  w.with = ScoreFlat(w.removed);
  RecoverOptions off;
  off.diffuse_removal.enabled = false;
  w.without = ScoreFlat(RecoverCapture(capture, off));
  return w;
}

// Recovers `capture` (a flat sample) with the defaults: every pixel gets a
// normal, their mean and largest angles to the plane's within the bounds.
void ExpectFlatRecovered(const std::string& capture, double max_mean_deg,
                         double max_deg) {
  const Recovery r = RecoverCapture(kReference / capture, RecoverOptions());
  const Eigen::Vector3f n = r.setup.sample.normal.cast<float>();
  double sum = 0, worst = 0;
  long count = 0;
  for (std::size_t i = 0; i < r.normals.size(); ++i) {
    const Eigen::Vector3f& m = r.normals.data()[i];
    if (!HasNormal(m)) continue;
    const double deg = std::acos(std::clamp(m.dot(n), -1.f, 1.f)) * 180 / M_PI;
    sum += deg;
    worst = std::max(worst, deg);
    ++count;
  }
  EXPECT_EQ(count, static_cast<long>(r.normals.size())) << capture;
  EXPECT_LE(sum / std::max(1L, count), max_mean_deg) << capture;
  EXPECT_LE(worst, max_deg) << capture;
}

// The same mirror under Gray code + complements, 64 x 64 lights: each
// normal is a light block's centre, so the error is the block's: a light
// spans about 2.8 degrees of reflection here (597 mm / 64 at about 190 mm),
// 1.4 of normal, and the mean distance to a block's centre is about 0.38
// of its width, about 0.53 degrees. Measured: mean 0.550, max 1.10.
TEST(ReferenceRenderTest, FlatMirrorUnderGrayCodeIsWithinItsLightBlocks) {
  ExpectFlatRecovered("mirror_flat_gray_160x120", 0.65, 1.5);
}

// Rough metal (GGX roughness 0.1, base colour 0.9) under the phase model:
// the lobe is symmetric about the mirror direction on a flat sample, so
// the decode stays on it. Measured: mean 0.020 degrees, max 0.12.
TEST(ReferenceRenderTest, FlatRoughMetalUnderPhaseShifting) {
  ExpectFlatRecovered("metal_flat_phase_160x120", 0.05, 0.3);
}

// Plastic (albedo 0.25, 4 % Fresnel, GGX roughness 0.1), flat, under Gray
// code + complements: about three quarters of the white level is the
// diffuse reflection of the lit screen, and it decided the coarse bits
// (recorded: 30.4 % of the normals more than 5 degrees off). With the lit
// screen's predicted diffuse light removed (and each pixel's albedo x
// normal fitted to its coarse bits) the pixels decode within their light
// blocks, as on the mirror. Measured: 99.0 % with a normal, mean 0.599,
// none > 5 deg; without the removal 93.9 %, mean 4.08, 30.4 % > 5.
TEST(ReferenceRenderTest, FlatPlasticUnderGrayCodeDecodesOnceDiffuseIsRemoved) {
  const WithAndWithout w =
      RecoverWithAndWithoutRemoval(kReference / "plastic_flat_gray_160x120");
  EXPECT_TRUE(w.removed.diffuse_removal.applied);
  EXPECT_GT(w.removed.diffuse_removal.diffuse_share, 0.6);
  EXPECT_GE(w.with.coverage, 0.98);
  EXPECT_LE(w.with.mean_deg, 0.7);
  EXPECT_EQ(w.with.over_5, 0);
  EXPECT_GT(w.without.over_5, 0.2 * w.without.count);
}

// The same plastic under phase shifting 4096, 256, 32 px x 4: the
// screen-wide period's phase is the diffuse light's (without the removal
// 20.7 % with a normal, 83.8 % of them > 5 deg off). With the diffuse light
// removed the pixels that decode are right; the rest are refused where the
// diffuse level's uncertainty (the path tracer's diffuse noise, 128
// samples) could move the 4096-px period by a quarter of the 256-px one,
// 16 times finer, or the white test fails. Measured: 44.0 %, mean 0.394
// deg, none > 5. The dielectric model (periods 4 apart) decodes all of it:
// the next test.
TEST(ReferenceRenderTest, FlatPlasticUnderPhaseShiftingOnceDiffuseIsRemoved) {
  const WithAndWithout w =
      RecoverWithAndWithoutRemoval(kReference / "plastic_flat_phase_160x120");
  EXPECT_TRUE(w.removed.diffuse_removal.applied);
  EXPECT_GE(w.with.coverage, 0.4);
  EXPECT_LE(w.with.mean_deg, 0.5);
  EXPECT_EQ(w.with.over_5, 0);
  // The user is told that this model suits plastic poorly, and what does.
  EXPECT_NE(DielectricWarning(w.removed).find("--material dielectric"),
            std::string::npos);
  EXPECT_GT(w.without.over_5, 0.5 * w.without.count);
}

// The model `model create --material dielectric` writes, phase shift
// 4096, 1024, 256, 64 px x 4 (steps of 4 between periods, so that each
// period places the next even after the diffuse light is removed), on the
// same flat plastic rendered with 1024 samples per pixel (the 128-sample
// renders' diffuse noise moves the 256-px period by 5 px, past the 64-px
// period's tolerance). Measured: 19199 of 19200 pixels, mean 0.066 deg,
// none > 5; without the removal none.
TEST(ReferenceRenderTest, FlatPlasticUnderTheDielectricPhaseModel) {
  const WithAndWithout w = RecoverWithAndWithoutRemoval(
      kReference / "plastic_flat_dielectric_phase_160x120");
  EXPECT_TRUE(w.removed.diffuse_removal.applied);
  EXPECT_GE(w.with.coverage, 0.99);
  EXPECT_LE(w.with.mean_deg, 0.1);
  EXPECT_EQ(w.with.over_5, 0);
  EXPECT_EQ(DielectricWarning(w.removed), "");
  EXPECT_LE(w.without.coverage, 0.05);
}

// The brick wall in plastic under Gray code + complements: the bricks'
// bevels tilt up to 40 degrees off the base plane, whose prediction the
// fit to each pixel's coarse bits corrects. Measured: 13596 normals, 2.3 %
// of them > 5 deg off (without the fit 14938 and 4.8 %; without the removal
// 11729 and 24.0 %). At 160 x 120 a pixel's footprint spans much of a
// brick's curvature, and the mixed bits of such footprints are what remain.
TEST(ReferenceRenderTest, PlasticWallUnderGrayCodeHasFewerWrongNormals) {
  const fs::path capture = kReference / "plastic_wall_gray_160x120";
  const NormalMap truth = ReadNormalsNpy(capture / "truth" / "normals.npy");
  long count = 0;
  auto over_5_share = [&](const Recovery& r) {
    return Over5Share(r, truth, &count);
  };
  const double removed =
      over_5_share(RecoverCapture(capture, RecoverOptions()));
  RecoverOptions off;
  off.diffuse_removal.enabled = false;
  const double kept = over_5_share(RecoverCapture(capture, off));
  RecoverOptions no_fit;
  no_fit.diffuse_removal.fit_normal = false;
  const double unfitted = over_5_share(RecoverCapture(capture, no_fit));
  EXPECT_LE(removed, 0.05);
  EXPECT_GT(unfitted, 1.3 * removed);
  EXPECT_GE(kept, 0.2);
}

// mesoscan's screen-image renderer against Cycles on the same flat metal
// (base colour 0.9, roughness 0.1): each photo as a share of its pixel's
// white - black level, so that exposure drops out. The GGX lobe (alpha =
// 0.01) fades the 32-px period as Cycles does; a Phong lobe of the nominally
// equivalent exponent (2 / alpha^2 - 2 = 20000) is much narrower, for want
// of GGX's tail. Measured RMS differences: GGX 0.0076, Phong 0.090
// (tools/blender_reference/compare_captures.py gives the same).
TEST(ReferenceRenderTest, TheRenderersGgxLobeMatchesCyclesOnMetal) {
  const fs::path capture = kReference / "metal_flat_phase_160x120";
  const CaptureManifest manifest = ReadCaptureManifest(capture);
  const mesoscan::Setup setup = ReadSetup(manifest.setup);
  const Model model = ReadModel(manifest.model);
  const Plane<uint16_t> black = ReadIntensity(manifest.black);
  const Plane<uint16_t> white = ReadIntensity(manifest.white);
  std::vector<Plane<uint16_t>> photos;
  for (const fs::path& p : manifest.images) photos.push_back(ReadIntensity(p));
  auto rms = [&](const RenderOptions& render) {
    SimulateOptions o;
    o.render = render;
    o.render.specular = 0.9;
    o.render.footprint_samples = 2;
    o.render.lobe_samples = 12;
    const SimulatedCapture sim =
        SimulateCapture(setup, model, *MakeBuiltInSample("flat"), o);
    double sum = 0;
    long n = 0;
    for (std::size_t j = 0; j < photos.size(); ++j)
      for (std::size_t i = 0; i < black.size(); ++i) {
        const double ref_level = double(white.data()[i]) - black.data()[i];
        const double sim_level =
            double(sim.white.data()[i]) - sim.black.data()[i];
        if (!(ref_level > 0 && sim_level > 0)) continue;
        const double d =
            (double(photos[j].data()[i]) - black.data()[i]) / ref_level -
            (double(sim.images[j].data()[i]) - sim.black.data()[i]) / sim_level;
        sum += d * d;
        ++n;
      }
    return std::sqrt(sum / std::max(1L, n));
  };
  RenderOptions ggx;
  ggx.ggx_alpha = 0.01;
  RenderOptions phong;
  phong.phong_exponent = 20000;
  EXPECT_LE(rms(ggx), 0.015);
  EXPECT_GE(rms(phong), 0.05);
}

// The brick wall in plastic under the dielectric phase model (512 samples
// per pixel): the bevels tilt up to 40 degrees off the base plane, whose
// diffuse prediction shifts their coarse periods' phases. Each pixel's
// albedo x normal is fitted to its periods' phasors (and its position
// searched where the base plane's prediction unwraps to none), and the
// footprints that span a curved facet decode as mixtures of lobes. Measured:
// 11511 normals (13407 pixels fitted), two > 5 deg off, mean 0.39 deg; with
// the base plane's prediction 3552 and 0.14 %; without the removal 3662 and
// 62 %.
TEST(ReferenceRenderTest, PlasticWallUnderTheDielectricPhaseModel) {
  const fs::path capture = kReference / "plastic_wall_dielectric_phase_160x120";
  const NormalMap truth = ReadNormalsNpy(capture / "truth" / "normals.npy");
  long with = 0, unfitted = 0, without = 0;
  const Recovery fitted = RecoverCapture(capture, RecoverOptions());
  EXPECT_LE(Over5Share(fitted, truth, &with), 0.005);
  EXPECT_GT(with, 10500);
  EXPECT_GT(fitted.diffuse_removal.fitted, 10000);
  RecoverOptions no_fit;
  no_fit.diffuse_removal.fit_normal = false;
  const Recovery plane = RecoverCapture(capture, no_fit);
  EXPECT_EQ(plane.diffuse_removal.fitted, 0);
  EXPECT_LE(Over5Share(plane, truth, &unfitted), 0.01);
  EXPECT_GT(with, 2.5 * unfitted);
  RecoverOptions off;
  off.diffuse_removal.enabled = false;
  EXPECT_GE(Over5Share(RecoverCapture(capture, off), truth, &without), 0.4);
}

// The bumps in plastic under the dielectric phase model (512 samples per
// pixel, the desk-monitor rig; tilts up to 20 degrees): a render the
// defaults were not tuned on. Measured: 17307 normals (92.1 % of the 18780
// pixels whose mirror ray meets the screen, tools/blender_reference/
// score_by_tilt.py), mean 0.186 deg, none > 5 deg off; with the base
// plane's prediction 8402 normals; without the removal 2881, 64 % > 5 deg.
// Asserted: 90 % of those pixels.
TEST(ReferenceRenderTest, PlasticBumpsUnderTheDielectricPhaseModel) {
  const ThreeWays r =
      RecoverThreeWays("plastic_bumps_dielectric_phase_160x120");
  EXPECT_LE(r.over5, 0.005);
  EXPECT_GT(r.with, 0.9 * 18780);
  EXPECT_LT(r.mean_deg, 0.25);
  EXPECT_LE(r.over5_unfitted, 0.005);
  EXPECT_GT(r.with, 1.8 * r.unfitted);
  EXPECT_GE(r.over5_without, 0.4);
}

// The plastic wall in two more rigs under the dielectric phase model, 512
// samples: a laptop's (`mesoscan setup camera-above-screen --camera-px
// 160x120`: a 1920 x 1080 screen leaning back 14.3 degrees over the sample,
// 250 mm away) and the two-screen rig (`mesoscan setup two-screen
// --camera-px 160x120`, the sample tilted 25.3 degrees). Measured: 6840 and
// 6941 normals (72.6 % and 78.4 % of the pixels whose mirror ray meets a
// screen), mean 0.294 and 0.249 deg, none > 5 deg off; with the base
// plane's prediction 6329 and 4750 normals; without the removal 239 and 0.
// In the two-screen rig without the unwrap test (DiffuseRemovalOptions::
// unwrap_test, fitting only where the level test fails): 6180.
TEST(ReferenceRenderTest, PlasticWallInTheLaptopAndTwoScreenRigs) {
  const struct {
    const char* capture;
    long normals, gain;  // at least; over the base plane's prediction
  } rigs[] = {{"laptop_plastic_wall_dielectric_phase_160x120", 6500, 300},
              {"two_screen_plastic_wall_dielectric_phase_160x120", 6700, 1800}};
  for (const auto& rig : rigs) {
    const ThreeWays r = RecoverThreeWays(rig.capture);
    EXPECT_LE(r.over5, 0.005) << rig.capture;
    EXPECT_GT(r.with, rig.normals) << rig.capture;
    EXPECT_LT(r.mean_deg, 0.35) << rig.capture;
    EXPECT_GT(r.with, r.unfitted + rig.gain) << rig.capture;
    EXPECT_LT(r.without, r.with / 10) << rig.capture;
  }
}

// Which pixels' mirror rays meet a screen: each pixel's view ray reflected
// at its true normal, from the ray's point on the base plane (the relief's
// height is left out: well under a screen pixel at these distances), as
// tools/blender_reference/score_by_tilt.py counts them.
std::vector<bool> MirrorRayMeetsAScreen(const mesoscan::Setup& setup,
                                        const NormalMap& truth) {
  const int w = setup.camera.width, h = setup.camera.height;
  const Eigen::Matrix3d sample_from_camera = setup.SampleFromCamera();
  std::vector<bool> meets(static_cast<std::size_t>(w) * h, false);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3f& t = truth(x, y);
      if (!HasNormal(t)) continue;
      const Eigen::Vector3d ray = setup.camera.PixelRay(x, y);
      const std::optional<double> along = setup.RayToSample(ray);
      if (!along) continue;
      meets[static_cast<std::size_t>(y) * w + x] = ReflectsAScreen(
          setup, *along * ray, sample_from_camera * t.cast<double>());
    }
  return meets;
}

// A recovery against a relief's truth, over the pixels whose mirror ray
// meets a screen: the share with a normal, and the share of those normals
// more than 5 degrees off and their mean angle (degrees).
struct SeenScore {
  long seen = 0, normals = 0;
  double coverage = 0, over5 = 1, mean_deg = 0;
};
SeenScore ScoreSeen(const Recovery& r, const NormalMap& truth,
                    const std::vector<bool>& meets) {
  SeenScore s;
  long over5 = 0;
  double sum = 0;
  for (std::size_t i = 0; i < meets.size(); ++i) {
    if (!meets[i]) continue;
    ++s.seen;
    const Eigen::Vector3f& m = r.normals.data()[i];
    if (!HasNormal(m)) continue;
    const Eigen::Vector3f& t = truth.data()[i];
    const double deg = DegreesBetween(m, t);
    ++s.normals;
    sum += deg;
    over5 += deg > 5;
  }
  s.coverage = s.seen ? double(s.normals) / s.seen : 0;
  if (s.normals)
    s.over5 = double(over5) / s.normals, s.mean_deg = sum / s.normals;
  return s;
}

// The plastic wall and bumps at the pixel density of an 800 x 600 camera in
// the laptop and two-screen rigs (200 x 150 windows of that camera, its
// centre and two corners: tools/blender_reference/crop_setup.py; GGX
// roughness 0.05, albedo 0.25,
// 512 samples), under the dielectric phase model with the defaults: at most
// 0.5 % of the normals more than 5 degrees off, a mean of at most 0.5
// degree, at least 80 % of the pixels whose mirror ray meets a screen with
// a normal. Without the diffuse removal none; with the base plane's
// diffuse prediction only, fewer in the two-screen rig (in the laptop's
// the fit changes little). Measured (coverage, mean, share > 5 deg; without
// the fit; without the removal): in the comments below.
TEST(ReferenceRenderTest, PlasticAt800x600PixelDensityMeetsTheBars) {
  const struct {
    const char* capture;
    double coverage;     // at least (the bar is 0.8)
    double fit_gain;     // coverage gained over the base plane's prediction
                         // (negative: at most this much lost)
    double unwrap_gain;  // ... over fitting only where the level test fails
  } captures[] = {
      // Measured: 95.8 %, 0.081 deg, none > 5; 96.0 % without the fit;
      // without the removal none.
      {"laptop_plastic_wall_dielectric_phase_800x600_centre", 0.94, -0.005,
       -0.005},
      // Measured: 97.4 %, 0.069 deg, none > 5; 67.6 % without the fit, and
      // 83.1 % without the unwrap test (fitting only where the level test
      // fails); without the removal none.
      {"two_screen_plastic_wall_dielectric_phase_800x600_centre", 0.95, 0.25,
       0.1},
      // Measured: 99.3 %, 0.034 deg, none > 5; 85.4 % without the fit, 91.7 %
      // without the unwrap test; without the removal none.
      {"two_screen_plastic_bumps_dielectric_phase_800x600_centre", 0.97, 0.1,
       0.05},
      // Measured: 99.2 %, 0.031 deg, none > 5; the same without the fit;
      // without the removal none.
      {"laptop_plastic_bumps_dielectric_phase_800x600_centre", 0.97, -0.005,
       -0.005},
      // The frame's corners (crop_setup.py ... 0 0 and ... 600 450).
      // Measured: 96.4 %, 0.072 deg, none > 5; 80.1 % without the fit,
      // 91.3 % without the unwrap test.
      {"two_screen_plastic_wall_dielectric_phase_800x600_top_left", 0.94, 0.1,
       0.03},
      // Measured: 96.8 %, 0.075 deg, none > 5; 96.7 % without the fit.
      {"laptop_plastic_wall_dielectric_phase_800x600_bottom_right", 0.94,
       -0.005, -0.005},
  };
  for (const auto& c : captures) {
    const fs::path capture = kReference / c.capture;
    const NormalMap truth = ReadNormalsNpy(capture / "truth" / "normals.npy");
    const Recovery r = RecoverCapture(capture, RecoverOptions());
    const std::vector<bool> meets = MirrorRayMeetsAScreen(r.setup, truth);
    const SeenScore with = ScoreSeen(r, truth, meets);
    EXPECT_GT(with.seen, 0.3 * meets.size()) << c.capture;
    EXPECT_GE(with.coverage, c.coverage) << c.capture;
    EXPECT_LE(with.over5, 0.005) << c.capture;
    EXPECT_LE(with.mean_deg, 0.5) << c.capture;
    RecoverOptions no_fit;
    no_fit.diffuse_removal.fit_normal = false;
    const SeenScore unfitted =
        ScoreSeen(RecoverCapture(capture, no_fit), truth, meets);
    EXPECT_GE(with.coverage, unfitted.coverage + c.fit_gain) << c.capture;
    RecoverOptions level_only;
    level_only.diffuse_removal.unwrap_test = false;
    const SeenScore by_level =
        ScoreSeen(RecoverCapture(capture, level_only), truth, meets);
    EXPECT_GE(with.coverage, by_level.coverage + c.unwrap_gain) << c.capture;
    RecoverOptions off;
    off.diffuse_removal.enabled = false;
    const SeenScore without =
        ScoreSeen(RecoverCapture(capture, off), truth, meets);
    EXPECT_LT(without.coverage * (1 - without.over5), 0.1) << c.capture;
  }
}

// A copy of `capture` as a camera whose well holds `full_well` electrons
// would record it: the whites' 99th percentile at 80 % of the well, each
// value with its shot noise and `read_noise` electrons (seeded).
fs::path WithCameraNoise(const fs::path& capture, const std::string& name,
                         double full_well, double read_noise, uint32_t seed) {
  const fs::path dir = FreshTempDir(name);
  fs::copy(capture, dir, fs::copy_options::recursive);
  const CaptureManifest m = ReadCaptureManifest(dir);
  const Plane<uint16_t> white = ReadIntensity(m.white);
  std::vector<uint16_t> sorted(white.data(), white.data() + white.size());
  std::sort(sorted.begin(), sorted.end());
  const double electrons_per_value =
      0.8 * full_well / sorted[static_cast<std::size_t>(0.99 * sorted.size())];
  std::mt19937 rng(seed);
  std::normal_distribution<double> read(0, read_noise);
  std::vector<fs::path> photos = m.images;
  photos.push_back(m.black);
  photos.push_back(m.white);
  for (const fs::path& photo : photos) {
    Plane<uint16_t> image = ReadIntensity(photo);
    for (std::size_t i = 0; i < image.size(); ++i) {
      std::poisson_distribution<int> shot(
          std::max(1e-9, image.data()[i] * electrons_per_value));
      const double e = shot(rng) + read(rng);
      image.data()[i] = static_cast<uint16_t>(
          std::clamp(std::lround(e / electrons_per_value), 0L, 65535L));
    }
    WriteGray16(photo, image);
  }
  return dir;
}

// The same plastic windows through a camera of 6000 electrons (a webcam's
// small pixels: 3000-4000 electrons of white, 1.6-1.8 % noise). After the
// diffuse removal the highlight's white level carries the diffuse
// estimate's noise (5 % typical, a tail past 18 %), which lifts each
// block's brightest white by about 20 %: the white-share test stands on
// its upper quartile instead. Measured (coverage, mean, normals > 5 deg): in
// the comments below; against the brightest, the wall keeps 40.8 % and the
// bumps 52.5 %.
TEST(ReferenceRenderTest, PlasticThroughANoisyCameraMeetsTheBars) {
  const char* captures[] = {
      // Measured: 90.8 %, 0.078 deg, none > 5 (97.4 % noise-free).
      "two_screen_plastic_wall_dielectric_phase_800x600_centre",
      // Measured: 90.4 %, 0.039 deg, none > 5 (99.3 % noise-free).
      "two_screen_plastic_bumps_dielectric_phase_800x600_centre",
  };
  for (const char* c : captures) {
    const fs::path capture =
        WithCameraNoise(kReference / c, std::string("noisy_") + c, 6000, 3, 1);
    const NormalMap truth = ReadNormalsNpy(capture / "truth" / "normals.npy");
    const Recovery r = RecoverCapture(capture, RecoverOptions());
    const std::vector<bool> meets = MirrorRayMeetsAScreen(r.setup, truth);
    const SeenScore with = ScoreSeen(r, truth, meets);
    EXPECT_GE(with.coverage, 0.8) << c;
    EXPECT_LE(with.over5, 0.005) << c;
    EXPECT_LE(with.mean_deg, 0.5) << c;
    RecoverOptions brightest;
    brightest.phase.white_reference_quantile = 1;
    const SeenScore against =
        ScoreSeen(RecoverCapture(capture, brightest), truth, meets);
    EXPECT_LT(against.coverage, 0.65) << c;
    fs::remove_all(capture);
  }
}

// Among the normals stated at least `at_least` within 1 degree, the mean
// stated share and the share found within 1 degree of the truth (the ray-cast
// truth of a relief, else the flat sample's plane).
struct StatedAndFound {
  long pixels = 0;
  double stated = 0, found = 0;
};
// One recovery of `capture`, scored at each of `at_least`.
std::vector<StatedAndFound> StatedAgainstFound(
    const fs::path& capture, const std::vector<double>& at_least) {
  const Recovery r = RecoverCapture(capture, RecoverOptions());
  const fs::path truth_file = capture / "truth" / "normals.npy";
  const NormalMap truth = fs::exists(truth_file)
                              ? ReadNormalsNpy(truth_file)
                              : NormalMap(r.normals.width(), r.normals.height(),
                                          r.setup.sample.normal.cast<float>());
  std::vector<StatedAndFound> out(at_least.size());
  for (std::size_t i = 0; i < r.normals.size(); ++i) {
    const Eigen::Vector3f& m = r.normals.data()[i];
    const Eigen::Vector3f& t = truth.data()[i];
    if (!HasNormal(m) || !HasNormal(t)) continue;
    const float p = r.errors.within.data()[i];
    const bool within = DegreesBetween(m, t) <= 1;
    for (std::size_t k = 0; k < at_least.size(); ++k)
      if (p >= at_least[k]) {
        ++out[k].pixels;
        out[k].stated += p;
        out[k].found += within;
      }
  }
  for (StatedAndFound& s : out)
    if (s.pixels) s.stated /= s.pixels, s.found /= s.pixels;
  return out;
}

// The error estimate on light it was not tuned on. Flat samples (mirror and
// plastic under Gray code, plastic under phase shifting): the share stated
// within 1 degree is the share found there, over all normals and over those
// stated at least 0.9 (measured within 0.022; asserted 0.03). The plastic
// brick wall: over all normals the estimate is cautious (dielectric phase
// model: 84 %, 80 % and 85 % stated where 96 %, 95 % and 98 % are found in
// the desk, laptop and two-screen rigs; Gray code 33 % against 45 %: relief
// the neighbours' quadratic does not follow), and among the confident ones
// (stated at least 0.9; Gray code 0.75) it states what is found within
// 0.023 (asserted 0.03).
TEST(ReferenceRenderTest, StatedShareWithin1DegreeIsFoundOnPathTracedLight) {
  for (const char* flat :
       {"mirror_flat_gray_160x120", "plastic_flat_gray_160x120",
        "plastic_flat_phase_160x120"})
    for (const StatedAndFound& s :
         StatedAgainstFound(kReference / flat, {0.0, 0.9})) {
      EXPECT_GT(s.pixels, 8000) << flat;
      EXPECT_NEAR(s.stated, s.found, 0.03) << flat;
    }
  // The plastic bumps: measured 0.974 stated against 1.000 found over all
  // normals, 0.999 against 1.000 over those stated at least 0.9.
  const std::vector<StatedAndFound> bumps = StatedAgainstFound(
      kReference / "plastic_bumps_dielectric_phase_160x120", {0.0, 0.9});
  EXPECT_LT(bumps[0].stated, bumps[0].found);
  EXPECT_GT(bumps[0].stated, bumps[0].found - 0.05);
  EXPECT_GT(bumps[1].pixels, 13000);
  EXPECT_NEAR(bumps[1].stated, bumps[1].found, 0.03);
  const struct {
    const char* capture;
    double at_least;
  } walls[] = {{"plastic_wall_dielectric_phase_160x120", 0.9},
               {"laptop_plastic_wall_dielectric_phase_160x120", 0.9},
               {"two_screen_plastic_wall_dielectric_phase_160x120", 0.9},
               {"plastic_wall_gray_160x120", 0.75}};
  for (const auto& wall : walls) {
    const std::vector<StatedAndFound> s =
        StatedAgainstFound(kReference / wall.capture, {0.0, wall.at_least});
    const StatedAndFound &all = s[0], &confident = s[1];
    EXPECT_LT(all.stated, all.found) << wall.capture;
    EXPECT_GT(confident.pixels, 300) << wall.capture;
    EXPECT_NEAR(confident.stated, confident.found, 0.03) << wall.capture;
    // The confident ones are the better ones.
    EXPECT_GT(confident.found, all.found) << wall.capture;
  }
}

}  // namespace
}  // namespace mesoscan
