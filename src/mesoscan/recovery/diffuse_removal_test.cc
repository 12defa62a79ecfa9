#include "mesoscan/recovery/diffuse_removal.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "mesoscan/illumination/patterns.h"
#include "mesoscan/illumination/phase_shift.h"
#include "mesoscan/illumination/screen_light.h"
#include "mesoscan/util/check.h"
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

// A plastic facet tilted 15 degrees in the reference rig, under `model`:
// each pixel's highlight (a `share` of its level) at the tilted normal's
// mirror point, plus the tilted normal's diffuse light from a finer
// screen-cell grid (16 px, a node every `node_px`, 2 by default) than the
// removal's (32 px, a node every 8); lit (in the mask) every `stride`-th
// pixel of every `stride`-th row.
struct Facet {
  mesoscan::Setup setup;
  Model model;
  std::array<float, 256> emitted;
  std::vector<Plane<uint16_t>> photos;
  Plane<uint16_t> black, white;
  Plane<uint8_t> mask;
  // Each pixel's highlight alone and diffuse light alone, as shares of its
  // level, by photo.
  std::vector<std::vector<double>> highlight, diffuse;
  static constexpr double kBlack = 1000, kGain = 40000;
  double share = 0;

  // Sets the photos to a `share` of the highlight plus the rest diffuse.
  void Compose(double new_share) {
    share = new_share;
    const int w = setup.camera.width;
    for (std::size_t j = 0; j < photos.size(); ++j)
      for (int y = 0; y < photos[j].height(); ++y)
        for (int x = 0; x < w; ++x) {
          if (!mask(x, y)) continue;
          const std::size_t i = static_cast<std::size_t>(y) * w + x;
          photos[j](x, y) = static_cast<uint16_t>(
              std::lround(kBlack + kGain * (share * highlight[i][j] +
                                            (1 - share) * diffuse[i][j])));
        }
  }

  // Removes the diffuse light from copies of the photos.
  DiffuseRemovalReport Remove(const DiffuseRemovalOptions& options,
                              std::vector<Plane<uint16_t>>* p) const {
    for (const auto& photo : photos) p->push_back(photo.Clone());
    Plane<uint16_t> wh = white.Clone();
    return RemoveDiffuse(model, setup, emitted, options, p, black.View(), &wh,
                         mask.View());
  }
};

Facet RenderFacet(const Model& model, double share, int node_px = 2,
                  int stride = 1) {
  Facet f;
  f.setup = ReadSetup(std::filesystem::path(MESOSCAN_TESTDATA) / "reference" /
                      "plastic_wall_dielectric_phase_160x120" / "setup.json");
  f.model = model;
  f.share = share;
  const mesoscan::Setup& setup = f.setup;
  const int m = model.num_patterns(), w = setup.camera.width,
            h = setup.camera.height;
  f.emitted = ShownLight(model);
  std::vector<std::array<int, 5>> extents;
  const Emitters cells = ScreenCells(setup, 16, &extents);
  const DiffuseBasis basis(
      setup, cells, PatternCellEmission(model, setup, extents, f.emitted),
      m + 1, node_px, 0.0);
  const Eigen::Vector3d tilted =
      Eigen::AngleAxisd(15 * M_PI / 180, Eigen::Vector3d::UnitX()) *
      setup.sample.normal;
  const PhaseAxisOnDesktop axes[2] = {PhaseAxisOf(model, setup, 0),
                                      PhaseAxisOf(model, setup, 1)};
  for (int j = 0; j < m; ++j) f.photos.emplace_back(w, h, uint16_t{0});
  f.black = Plane<uint16_t>(w, h, uint16_t{0});
  f.white = Plane<uint16_t>(w, h, uint16_t{0});
  f.mask = Plane<uint8_t>(w, h, uint8_t{0});
  f.highlight.assign(static_cast<std::size_t>(w) * h,
                     std::vector<double>(m, 0));
  f.diffuse = f.highlight;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3d ray = setup.camera.PixelRay(x, y);
      const std::optional<double> t = setup.RayToSample(ray);
      MESO_CHECK(t);
      const Eigen::Vector3d mirrored = ray - 2 * ray.dot(tilted) * tilted;
      const std::optional<ScreenHit> hit =
          setup.TraceToScreens(*t * ray, mirrored);
      f.black(x, y) = static_cast<uint16_t>(Facet::kBlack);
      if (!hit || x % stride || y % stride) continue;
      f.mask(x, y) = 255;
      const double u[2] = {setup.DesktopOffset(hit->screen) + hit->sx, hit->sy};
      const double diffuse_white = tilted.dot(basis.At(x, y, m).cast<double>());
      MESO_CHECK(diffuse_white > 0);
      for (int j = 0; j < m; ++j) {
        const int a = PhasePatternOf(model, j).axis;
        const double spec =
            model.phase.Light(PhaseWeight(axes[a], model, j, u[a]));
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        f.highlight[i][j] = spec;
        f.diffuse[i][j] = std::max(
            0.0, tilted.dot(basis.At(x, y, j).cast<double>()) / diffuse_white);
      }
      f.white(x, y) = static_cast<uint16_t>(Facet::kBlack + Facet::kGain);
    }
  f.Compose(share);
  return f;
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
  const Facet f =
      RenderFacet(CreatePhaseShiftModel({4096, 1024, 256, 64}, 4), 0.25);
  const int m = f.model.num_patterns(), w = f.setup.camera.width,
            h = f.setup.camera.height;
  // The share of the lit pixels whose photos, once removed, are within
  // `tolerance` of the highlight's level of the highlight alone.
  auto within = [&](bool fit, double tolerance) {
    std::vector<Plane<uint16_t>> p;
    DiffuseRemovalOptions options;
    options.fit_normal = fit;
    const DiffuseRemovalReport report = f.Remove(options, &p);
    EXPECT_TRUE(report.applied);
    EXPECT_EQ(report.refused, 0);
    long lit = 0, good = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (!f.mask(x, y)) continue;
        ++lit;
        double worst = 0;
        for (int j = 0; j < m; ++j)
          worst = std::max(
              worst,
              std::abs((p[j](x, y) - Facet::kBlack) / (f.share * Facet::kGain) -
                       f.highlight[static_cast<std::size_t>(y) * w + x][j]));
        good += worst <= tolerance;
      }
    EXPECT_GT(lit, w * h / 2);
    return double(good) / std::max(1L, lit);
  };
  EXPECT_GE(within(true, 0.005), 0.99);
  EXPECT_LE(within(false, 0.05), 0.01);
}

// A weak highlight is kept where the diffuse level's uncertainty cannot
// misplace a period, and refused where it could: an 8 % highlight under
// periods 4 apart (the uncertainty may move the 4096-px period a quarter of
// the 1024-px one) but not 16 apart (a quarter of 256 px); a 1 % one, below
// the 2 % the estimates agree to, under neither.
TEST(DiffuseRemovalTest, AWeakHighlightIsRefusedWhereItCouldMisplaceAPeriod) {
  // A node every 4 px (still finer than the removal's) and a quarter of the
  // pixels, each model rendered once: this test removes four times.
  auto refused_share = [](Facet* f, double share) {
    f->Compose(share);
    std::vector<Plane<uint16_t>> p;
    const DiffuseRemovalReport r = f->Remove(DiffuseRemovalOptions(), &p);
    EXPECT_TRUE(r.applied);
    return double(r.refused) / std::max(1L, r.lit);
  };
  Facet apart4 =
      RenderFacet(CreatePhaseShiftModel({4096, 1024, 256, 64}, 4), 0.08, 4, 2);
  Facet apart16 =
      RenderFacet(CreatePhaseShiftModel({4096, 256, 32}, 4), 0.08, 4, 2);
  EXPECT_LE(refused_share(&apart4, 0.08), 0.01);
  EXPECT_GE(refused_share(&apart16, 0.08), 0.9);
  EXPECT_GE(refused_share(&apart4, 0.01), 0.99);
  EXPECT_GE(refused_share(&apart16, 0.01), 0.99);
}

}  // namespace
}  // namespace mesoscan
