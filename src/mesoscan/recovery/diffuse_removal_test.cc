#include "mesoscan/recovery/diffuse_removal.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "mesoscan/illumination/patterns.h"
#include "mesoscan/illumination/phase_shift.h"
#include "mesoscan/illumination/screen_light.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

TEST(DiffuseRemovalTest, BadOptionsAreRefusedByName) {
  auto refused = [](void (*change)(DiffuseRemovalOptions*)) {
    DiffuseRemovalOptions o;
    change(&o);
    try {
      o.Check();
    } catch (const InputError& e) {
      return std::string(e.what()).find("diffuse removal") != std::string::npos;
    }
    return false;
  };
  EXPECT_NO_THROW(DiffuseRemovalOptions().Check());
  EXPECT_TRUE(refused([](DiffuseRemovalOptions* o) { o->cell_px = 0; }));
  EXPECT_TRUE(refused([](DiffuseRemovalOptions* o) { o->grid = 1; }));
  EXPECT_TRUE(refused([](DiffuseRemovalOptions* o) { o->quiet = 1; }));
  EXPECT_TRUE(refused([](DiffuseRemovalOptions* o) { o->accuracy = -0.1; }));
  EXPECT_TRUE(
      refused([](DiffuseRemovalOptions* o) { o->dielectric_share = 1.5; }));
  EXPECT_TRUE(refused([](DiffuseRemovalOptions* o) { o->lcd_falloff = -1; }));
  EXPECT_TRUE(refused([](DiffuseRemovalOptions* o) { o->consistent = 1; }));
}

TEST(DiffuseRemovalTest, HandlesComplementCodesAndPhaseModelsOnly) {
  EXPECT_TRUE(RemovesDiffuse(CreateModel(ModelType::kGrayComplements, 8, 8)));
  EXPECT_TRUE(RemovesDiffuse(CreateModel(ModelType::kXorComplements, 8, 8)));
  EXPECT_TRUE(RemovesDiffuse(CreatePhaseShiftModel({1024, 128}, 4)));
  EXPECT_FALSE(RemovesDiffuse(CreateModel(ModelType::kGray, 8, 8)));
  EXPECT_FALSE(RemovesDiffuse(CreateModel(ModelType::kSingle, 4, 4)));
}

// A plastic facet tilted 15 degrees off the base plane, in the desk-monitor
// rig of the path-traced references (160 x 120), under the dielectric phase
// model: each pixel's highlight (a quarter of its white level) lies where
// the tilted normal's mirror ray meets the screen, and its diffuse light
// (three quarters) is the tilted normal's, from a finer screen-cell grid
// than the removal's (16 px cells, a node every 2 pixels). The base plane's
// prediction leaves the coarse periods' diffuse light in the photos; the
// per-pixel fit takes it out. Measured: with the fit every pixel's photos
// are within 0.5 % of the highlight's level of the highlight alone, with
// the base plane's prediction none are within 5 % (two thirds within 10 %).
TEST(DiffuseRemovalTest, PhaseFitTakesOutATiltedFacetsDiffuseLight) {
  const mesoscan::Setup setup =
      ReadSetup(std::filesystem::path(MESOSCAN_TESTDATA) / "reference" /
                "plastic_wall_dielectric_phase_160x120" / "setup.json");
  const Model model = CreatePhaseShiftModel({4096, 1024, 256, 64}, 4);
  const int m = model.num_patterns(), w = setup.camera.width,
            h = setup.camera.height;
  const std::array<float, 256> emitted = ShownLight(model);
  std::vector<std::array<int, 5>> extents;
  const Emitters cells = ScreenCells(setup, 16, &extents);
  const DiffuseBasis basis(setup, cells,
                           PatternCellEmission(model, setup, extents, emitted),
                           m + 1, 2, 0.0);
  const Eigen::Vector3d tilted =
      Eigen::AngleAxisd(15 * M_PI / 180, Eigen::Vector3d::UnitX()) *
      setup.sample.normal;
  const PhaseAxisOnDesktop axes[2] = {PhaseAxisOf(model, setup, 0),
                                      PhaseAxisOf(model, setup, 1)};
  const double black_level = 1000, gain = 40000, share = 0.25;
  std::vector<Plane<uint16_t>> photos;
  for (int j = 0; j < m; ++j) photos.emplace_back(w, h, uint16_t{0});
  Plane<uint16_t> black(w, h, uint16_t{0}), white(w, h, uint16_t{0});
  Plane<uint8_t> mask(w, h, uint8_t{0});
  // Each pixel's highlight alone, as a share of its level, by photo.
  std::vector<std::vector<double>> highlight(static_cast<std::size_t>(w) * h,
                                             std::vector<double>(m, 0));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3d ray = setup.camera.PixelRay(x, y);
      const std::optional<double> t = setup.RayToSample(ray);
      ASSERT_TRUE(t);
      const Eigen::Vector3d mirrored = ray - 2 * ray.dot(tilted) * tilted;
      const std::optional<ScreenHit> hit =
          setup.TraceToScreens(*t * ray, mirrored);
      black(x, y) = static_cast<uint16_t>(black_level);
      if (!hit) continue;
      mask(x, y) = 255;
      const double u[2] = {setup.DesktopOffset(hit->screen) + hit->sx, hit->sy};
      const double diffuse_white = tilted.dot(basis.At(x, y, m).cast<double>());
      ASSERT_GT(diffuse_white, 0);
      for (int j = 0; j < m; ++j) {
        const int a = PhasePatternOf(model, j).axis;
        const double spec =
            model.phase.Light(PhaseWeight(axes[a], model, j, u[a]));
        const double diffuse = std::max(
            0.0, tilted.dot(basis.At(x, y, j).cast<double>()) / diffuse_white);
        highlight[static_cast<std::size_t>(y) * w + x][j] = spec;
        photos[j](x, y) = static_cast<uint16_t>(std::lround(
            black_level + gain * (share * spec + (1 - share) * diffuse)));
      }
      white(x, y) = static_cast<uint16_t>(black_level + gain);
    }
  // The share of the lit pixels whose photos, once removed, are within
  // `tolerance` of the highlight's level of the highlight alone.
  auto within = [&](bool fit, double tolerance) {
    std::vector<Plane<uint16_t>> p;
    for (const auto& photo : photos) p.push_back(photo.Clone());
    Plane<uint16_t> wh = white.Clone();
    DiffuseRemovalOptions options;
    options.fit_normal = fit;
    const DiffuseRemovalReport report = RemoveDiffuse(
        model, setup, emitted, options, &p, black.View(), &wh, mask.View());
    EXPECT_TRUE(report.applied);
    EXPECT_EQ(report.refused, 0);
    long lit = 0, good = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (!mask(x, y)) continue;
        ++lit;
        double worst = 0;
        for (int j = 0; j < m; ++j)
          worst = std::max(
              worst,
              std::abs((p[j](x, y) - black_level) / (share * gain) -
                       highlight[static_cast<std::size_t>(y) * w + x][j]));
        good += worst <= tolerance;
      }
    EXPECT_GT(lit, w * h / 2);
    return double(good) / std::max(1L, lit);
  };
  EXPECT_GE(within(true, 0.005), 0.99);
  EXPECT_LE(within(false, 0.05), 0.01);
}

}  // namespace
}  // namespace mesoscan
