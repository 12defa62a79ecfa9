#include "mesoscan/simulation/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/geometry/tilt_range.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/simulation/samples.h"
#include "mesoscan/simulation/simulated_capture.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

mesoscan::Setup SmallSetup() {
  TwoScreenOptions o;
  o.camera_width = 48;
  o.camera_height = 36;
  return MakeTwoScreenSetup(o);
}

TEST(RendererTest, PatternsAreTheSuperpositionOfSingleLights) {
  const mesoscan::Setup setup = SmallSetup();
  const LightGrid grid(setup, 4, 4);
  const auto sample = MakeBuiltInSample("bumps");
  RenderOptions options;
  options.phong_exponent = 20;
  const Renderer renderer(setup, grid, *sample, options);
  const Model model = CreateModel(ModelType::kGray, 4, 4);
  const auto patterns = renderer.RenderPatterns(model.multiplex);
  std::vector<Plane<float>> singles;
  for (int l = 0; l < 16; ++l) singles.push_back(renderer.RenderSingle(l));
  for (int j = 0; j < model.num_patterns(); ++j)
    for (std::size_t i = 0; i < patterns[j].size(); ++i) {
      double sum = 0;
      for (int l = 0; l < 16; ++l)
        sum += model.multiplex(j, l) * singles[l].data()[i];
      ASSERT_NEAR(patterns[j].data()[i], sum, 1e-4 * (1 + sum));  // float sums
    }
}

TEST(RendererTest, BrightestSingleLightIsTheMirrorReflection) {
  // (V.R)^n peaks where the light is nearest the mirror direction: where the
  // reflection lands on a screen, that light's block is the brightest of all
  // single-source images (no cutoff, so every light contributes).
  const mesoscan::Setup setup = SmallSetup();
  const LightGrid grid(setup, 8, 8);
  const auto sample = MakeBuiltInSample("wall");
  RenderOptions options;
  options.phong_exponent = 500;
  options.cutoff = 1e-300;
  const Renderer renderer(setup, grid, *sample, options);
  std::vector<Plane<float>> singles;
  for (int l = 0; l < 64; ++l) singles.push_back(renderer.RenderSingle(l));
  const Plane<Eigen::Vector3f> rays = ComputeRayMap(setup.camera);
  int checked = 0;
  for (int y = 0; y < 36; ++y)
    for (int x = 0; x < 48; ++x) {
      const Eigen::Vector3f& n = renderer.truth_normals()(x, y);
      if (!HasNormal(n) || !renderer.sees_screen()(x, y)) continue;
      const Eigen::Vector3d ray = rays(x, y).cast<double>();
      const Eigen::Vector3d p = *setup.RayToSample(ray) * ray;
      const Eigen::Vector3d nd = n.cast<double>();
      const auto hit = setup.TraceToScreens(p, 2 * nd.dot(-ray) * nd + ray);
      ASSERT_TRUE(hit.has_value());
      const int expected =
          grid.LightAtPixel(hit->screen, int(hit->sx), int(hit->sy));
      int best = 0;
      for (int l = 1; l < 64; ++l)
        if (singles[l](x, y) > singles[best](x, y)) best = l;
      // Nearest in angle and block containing the hit agree but near block
      // borders; allow the adjacent block there.
      const bool same = best == expected;
      const bool adjacent = std::max(std::abs(best % 8 - expected % 8),
                                     std::abs(best / 8 - expected / 8)) == 1;
      EXPECT_TRUE(same || adjacent)
          << x << "," << y << " best " << best << " expected " << expected
          << " hit " << hit->screen << " " << hit->sx << " " << hit->sy;
      checked += same;
    }
  EXPECT_GT(checked, 200);
}

TEST(RendererTest, BlackLevelAndAmbient) {
  const mesoscan::Setup setup = SmallSetup();
  const LightGrid grid(setup, 4, 4);
  const auto sample = MakeBuiltInSample("bumps");
  RenderOptions options;
  options.phong_exponent = 20;
  options.black_level = 0.1;
  options.ambient = 0.05;
  const Renderer renderer(setup, grid, *sample, options);
  const Plane<float> on = renderer.RenderUniform(1.0),
                     off = renderer.RenderUniform(0.0);
  for (std::size_t i = 0; i < on.size(); ++i)
    ASSERT_NEAR(off.data()[i] - 0.05, 0.1 * (on.data()[i] - 0.05), 1e-5);
}

TEST(RendererTest, ExposeQuantisesSaturatesAndSeedsNoise) {
  const mesoscan::Setup setup = SmallSetup();
  const LightGrid grid(setup, 2, 2);
  const auto sample = MakeBuiltInSample("flat");
  RenderOptions options;
  options.bit_depth = 8;
  Plane<float> radiance(100, 100, 0.5f);
  radiance(0, 0) = 3.0f;
  {
    const Renderer r(setup, grid, *sample, options);
    const Plane<uint16_t> image = r.Expose(radiance, 1.0, 0);
    EXPECT_EQ(image(0, 0), 65535);  // saturated
    EXPECT_EQ(image(5, 5), 128 * 257);
  }
  options.bit_depth = 16;
  options.noise_sigma = 0.01;
  const Renderer r(setup, grid, *sample, options);
  const Plane<uint16_t> a = r.Expose(radiance, 1.0, 3),
                        b = r.Expose(radiance, 1.0, 3),
                        c = r.Expose(radiance, 1.0, 4);
  double sum = 0, sum2 = 0, differ = 0;
  for (std::size_t i = 1; i < a.size(); ++i) {
    ASSERT_EQ(a.data()[i], b.data()[i]);
    differ += a.data()[i] != c.data()[i];
    const double v = a.data()[i] / 65535.0 - 0.5;
    sum += v;
    sum2 += v * v;
  }
  const double n = a.size() - 1.0;
  EXPECT_GT(differ, 0.9 * n);
  EXPECT_NEAR(sum / n, 0.0, 0.001);                // 4 sigma of the mean
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.0005);  // ~3.5 sigma of the std
}

TEST(RendererTest, RejectsBadOptions) {
  const mesoscan::Setup setup = SmallSetup();
  const LightGrid grid(setup, 2, 2);
  const auto sample = MakeBuiltInSample("flat");
  RenderOptions options;
  options.bit_depth = 12;
  EXPECT_THROW(Renderer(setup, grid, *sample, options), InputError);
  options = {};
  options.black_level = 1.5;
  EXPECT_THROW(Renderer(setup, grid, *sample, options), InputError);
}

}  // namespace
}  // namespace mesoscan

namespace mesoscan {
namespace {

// [image][screen] planes of one value each.
std::vector<std::vector<Plane<uint8_t>>> Uniform(const mesoscan::Setup& setup,
                                                 std::vector<uint8_t> values) {
  std::vector<std::vector<Plane<uint8_t>>> images;
  for (uint8_t v : values) {
    images.emplace_back();
    for (const Screen& s : setup.screens)
      images.back().emplace_back(s.width_px, s.height_px, v);
  }
  return images;
}

TEST(ScreenImageRendererTest, AMirrorShowsWhatTheScreenShowsWhereItSeesOne) {
  // Perfect mirror, flat: radiance = k_s * emission of the pixel its ray
  // meets (black level 0.1 + 0.9 (v/255)^2.2), 0 where it meets no screen.
  const mesoscan::Setup setup = SmallSetup();
  const auto sample = MakeBuiltInSample("flat");
  RenderOptions o;
  o.perfect_mirror = true;
  o.specular = 0.8;
  o.black_level = 0.1;
  o.footprint_samples = 1;
  const Renderer renderer(setup, *sample, o);
  const auto radiance =
      renderer.RenderScreenImages(Uniform(setup, {0, 128, 255}));
  const double mid = 0.1 + 0.9 * std::pow(128 / 255.0, 2.2);
  long seen = 0;
  for (std::size_t i = 0; i < radiance[0].size(); ++i) {
    if (!renderer.sees_screen().data()[i]) {
      EXPECT_EQ(radiance[2].data()[i], 0.f);
      continue;
    }
    ++seen;
    EXPECT_NEAR(radiance[0].data()[i], 0.8 * 0.1, 1e-5);
    EXPECT_NEAR(radiance[1].data()[i], 0.8 * mid, 1e-5);
    EXPECT_NEAR(radiance[2].data()[i], 0.8, 1e-5);
  }
  EXPECT_GT(seen, 100);
}

TEST(ScreenImageRendererTest, AGlossyLobeInsideTheScreenAveragesToKs) {
  // A normalised lobe that falls wholly on a white screen gives k_s: checked
  // on bump pixels whose mirror ray lands far (> 4 lobe sigmas) from every
  // edge.
  // 256 importance samples per ray: the missing tails are < 1e-3.
  const mesoscan::Setup setup = SmallSetup();
  const auto sample = MakeBuiltInSample("bumps");
  RenderOptions o;
  o.phong_exponent = 20000;  // sigma ~ 0.4 degrees: ~13 screen pixels
  o.footprint_samples = 1;
  const Renderer renderer(setup, *sample, o);
  const auto radiance = renderer.RenderScreenImages(Uniform(setup, {255}));
  const Plane<Eigen::Vector3f> rays = ComputeRayMap(setup.camera);
  long checked = 0;
  for (int y = 0; y < setup.camera.height; ++y)
    for (int x = 0; x < setup.camera.width; ++x) {
      const Eigen::Vector3d ray = rays(x, y).cast<double>();
      const auto t = setup.RayToSample(ray);
      if (!t) continue;
      const Eigen::Vector3f nf = renderer.truth_normals()(x, y);
      if (!HasNormal(nf)) continue;
      const Eigen::Vector3d p = *t * ray, n = nf.cast<double>();
      const Eigen::Vector3d r = ray - 2 * ray.dot(n) * n;
      const auto hit = setup.TraceToScreens(p, r);
      if (!hit) continue;
      const Screen& s = setup.screens[hit->screen];
      const double margin = 4 * 0.0071 * 500 / s.pixel_pitch_mm.x();
      if (hit->sx < margin || hit->sy < margin ||
          hit->sx > s.width_px - margin || hit->sy > s.height_px - margin)
        continue;
      ++checked;
      EXPECT_NEAR(radiance[0](x, y), 1.0, 2e-3);
    }
  EXPECT_GT(checked, 50);
}

// The cached samples render what a fresh trace renders, bit for bit, for
// random screen images: a glossy lobe with and without LCD falloff (the
// per-sample weight), diffuse light and a black level; too small a budget
// gives no cache.
TEST(ScreenImageRendererTest, CachedSamplesRenderTheTracedRadianceExactly) {
  const mesoscan::Setup setup = SmallSetup();
  const auto sample = MakeBuiltInSample("bumps");
  std::mt19937 rng(5);
  std::vector<std::vector<Plane<uint8_t>>> images(2);
  for (auto& per_screen : images)
    for (const Screen& s : setup.screens) {
      Plane<uint8_t> p(s.width_px, s.height_px);
      for (std::size_t i = 0; i < p.size(); ++i) p.data()[i] = rng() & 255;
      per_screen.push_back(std::move(p));
    }
  for (double falloff : {0.0, 2.0}) {
    RenderOptions o;
    o.phong_exponent = 300;
    o.lobe_samples = 6;
    o.footprint_samples = 2;
    o.lcd_falloff = falloff;
    o.diffuse_albedo = 0.1;
    o.black_level = 0.02;
    const Renderer renderer(setup, *sample, o);
    const std::optional<ScreenSampleCache> cache =
        renderer.CacheScreenSamples(std::size_t{1} << 30);
    ASSERT_TRUE(cache.has_value());
    // 4 bytes a sample (8 with a falloff) plus the row offsets.
    EXPECT_LE(cache->bytes,
              (falloff > 0 ? 8u : 4u) * 4 * 36 * 48 * 36 + 4u * 49 * 36);
    EXPECT_GT(cache->bytes, 4u * 48 * 36);
    const std::vector<Plane<float>> traced =
        renderer.RenderScreenImages(images);
    for (std::size_t j = 0; j < images.size(); ++j) {
      const Plane<float> cached =
          renderer.RenderCachedScreenImage(*cache, images[j]);
      long lit = 0;
      for (std::size_t i = 0; i < cached.size(); ++i) {
        ASSERT_EQ(cached.data()[i], traced[j].data()[i]) << i;
        lit += cached.data()[i] > 0.05f;
      }
      EXPECT_GT(lit, 100);  // the images show something
    }
    EXPECT_FALSE(renderer.CacheScreenSamples(1000).has_value());
  }
}

// A flat mirror of constant normal (sample frame).
class TiltedMirror : public Sample {
 public:
  explicit TiltedMirror(const Eigen::Vector3d& n) : n_(n) {}
  Eigen::Vector3d NormalAt(double, double) const override { return n_; }

 private:
  Eigen::Vector3d n_;
};

// The tilt report's outlines against the renderer's own sees-screen truth:
// flat mirrors tilted over a grid, at the image centre and corners (odd
// camera sizes put a pixel centre on the report's points), for the thesis's
// parallel setup and a wedge.
TEST(ScreenImageRendererTest, TiltReportAgreesWithRenderedMirrors) {
  TwoScreenOptions o;
  o.camera_width = 49;
  o.camera_height = 37;
  for (double wedge : {0.0, 20.0}) {
    o.sample_tilt_deg = wedge;
    const mesoscan::Setup setup = MakeTwoScreenSetup(o);
    const TiltReport report = MeasurableTilts(setup, TiltRangeOptions());
    const int pixels[5][2] = {{24, 18}, {0, 0}, {48, 0}, {0, 36}, {48, 36}};
    int agree = 0, inside = 0, near = 0;
    for (double tx = -40; tx <= 40; tx += 4)
      for (double ty = -40; ty <= 40; ty += 4) {
        const Eigen::Vector2d t(tx, ty);
        const TiltedMirror mirror(NormalOfTilt(t));
        RenderOptions ro;
        ro.perfect_mirror = true;
        const Renderer renderer(setup, mirror, ro);
        for (int k = 0; k < 5; ++k) {
          const TiltAtPoint& at = report.points[k];
          double nearest = 1e9;
          bool in = false;
          for (const TiltRegion& r : at.screens) {
            for (const Eigen::Vector2d& q : r.outline)
              nearest = std::min(nearest, (q - t).norm());
            in |= InsideTiltRegion(r, t);
          }
          if (nearest < 1.0) {  // on the outline: either answer
            ++near;
            continue;
          }
          const bool sees =
              renderer.sees_screen()(pixels[k][0], pixels[k][1]) != 0;
          EXPECT_EQ(sees, in) << "wedge " << wedge << " " << at.where
                              << " tilt " << t.transpose();
          agree += sees == in;
          inside += sees;
        }
      }
    EXPECT_GT(agree, 1500);
    EXPECT_GT(inside, 200);
    EXPECT_LT(near, 500);
  }
}

}  // namespace
}  // namespace mesoscan

namespace mesoscan {
namespace {

// A flat sample's photos are what rendering its own (flat) normals predicts,
// pattern by pattern, to a count; a relief's true normals predict its photos
// far better than a flat base does (a pixel's one normal cannot show how its
// footprint spreads over screen edges, so not to a count).
TEST(RenderFromNormalsTest, PredictsTheSimulatedPhotosFromTheTrueNormals) {
  TwoScreenOptions o;
  o.camera_width = 80;
  o.camera_height = 60;
  o.sample_tilt_deg = CentringSampleTilt(o);
  const mesoscan::Setup setup = MakeTwoScreenSetup(o);
  const Model model = CreateModel(ModelType::kGrayComplements, 16, 16);
  SimulateOptions so;
  so.screen_images = true;
  const NormalMap flat_normals = [&] {
    const SimulatedCapture flat =
        SimulateCapture(setup, model, *MakeBuiltInSample("flat"), so);
    for (int j :
         {0, 5, model.num_patterns() - 1, kWhitePattern, kBlackPattern}) {
      const Plane<uint16_t> predicted = RenderFromNormals(
          setup, flat.truth.normals, model, j, RenderOptions());
      const Plane<uint16_t>& photo =
          j >= 0 ? flat.images[j]
                 : (j == kWhitePattern ? flat.white : flat.black);
      for (std::size_t i = 0; i < photo.size(); ++i)
        EXPECT_LE(std::abs(int(predicted.data()[i]) - int(photo.data()[i])), 1)
            << "pattern " << j;
    }
    return flat.truth.normals.Clone();
  }();
  const SimulatedCapture bumps =
      SimulateCapture(setup, model, *MakeBuiltInSample("bumps"), so);
  for (int j : {5, model.num_patterns() - 1, kWhitePattern}) {
    const Plane<uint16_t>& photo = j >= 0 ? bumps.images[j] : bumps.white;
    double error[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      const Plane<uint16_t> predicted =
          RenderFromNormals(setup, k == 0 ? bumps.truth.normals : flat_normals,
                            model, j, RenderOptions());
      for (std::size_t i = 0; i < photo.size(); ++i)
        error[k] += std::abs(int(predicted.data()[i]) - int(photo.data()[i]));
    }
    EXPECT_LT(error[0], 0.4 * error[1]) << "pattern " << j;
  }
  EXPECT_THROW(RenderFromNormals(setup, flat_normals, model,
                                 model.num_patterns(), RenderOptions()),
               InputError);
}

}  // namespace
}  // namespace mesoscan
