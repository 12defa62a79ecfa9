#include "mesoscan/evaluation/result_folder.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mesoscan/evaluation/visualize.h"
#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/io/npy.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/simulation/samples.h"
#include "mesoscan/simulation/simulated_capture.h"
#include "mesoscan/surface/integrate.h"
#include "mesoscan/surface/mesh.h"
#include "mesoscan/surface/relight.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

// A small simulated coin, recovered by phase shifting (gloss, screen points)
// into <dir>/capture and <dir>/result, made once; the recovery returned.
const Recovery& MakeResult(const fs::path& dir) {
  static const Recovery made = [&] {
    const fs::path d = FreshTempDir("result_folder");
    TwoScreenOptions o;
    o.camera_width = 96;
    o.camera_height = 72;
    const Model model = CreatePhaseShiftModel({4096, 256, 32}, 4, 1.0, "ph");
    WriteSimulatedCapture(d / "capture", MakeTwoScreenSetup(o), model,
                          *MakeBuiltInSample("coin"), SimulateOptions());
    Recovery r = RecoverCapture(d / "capture", RecoverOptions());
    WriteRecovery(d / "result", r);
    return r;
  }();
  // Each test gets its own copy of the folders (some break them).
  fs::copy(made.capture_dir.parent_path(), dir,
           fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  return made;
}

TEST(ResultFolderTest, ReadsWhatRecoveryWroteAndFindsItsCapture) {
  const fs::path dir = FreshTempDir("result_folder_read");
  const Recovery& r = MakeResult(dir);
  // Either the result folder or the folder holding it.
  for (const fs::path& open : {dir / "result", dir}) {
    const ResultFolder f = ReadResultFolder(open);
    EXPECT_EQ(f.dir, dir / "result");
    // recovery.json names the folder the recovery read.
    EXPECT_EQ(f.capture_dir, r.capture_dir);
    ASSERT_TRUE(f.setup.has_value());
    ASSERT_EQ(f.width(), r.normals.width());
    ASSERT_FALSE(f.truth.empty());
    ASSERT_FALSE(f.gloss.empty());
    ASSERT_FALSE(f.screen_points.empty());
    long with = 0;
    for (std::size_t i = 0; i < f.normals.size(); ++i) {
      const Eigen::Vector3f a = f.normals.data()[i], b = r.normals.data()[i];
      ASSERT_EQ(HasNormal(a), HasNormal(b));
      if (!HasNormal(a)) continue;
      ++with;
      EXPECT_EQ(a, b);
      EXPECT_EQ(f.screen_points.data()[i], r.screen_points.point.data()[i]);
    }
    EXPECT_GT(with, f.normals.size() / 10);
    // recover integrates no height (demo and integrate do).
    for (ResultLayer layer : AllResultLayers())
      EXPECT_EQ(HasResultLayer(f, layer), layer != ResultLayer::kHeight)
          << ResultLayerName(layer);
  }
  // Without recovery.json: the capture/ beside the result.
  fs::remove(dir / "result" / "recovery.json");
  EXPECT_EQ(ReadResultFolder(dir).capture_dir, dir / "capture");
}

TEST(ResultFolderTest, InspectPixelReportsTheFilesValues) {
  const fs::path dir = FreshTempDir("result_folder_inspect");
  const Recovery& r = MakeResult(dir);
  const ResultFolder f = ReadResultFolder(dir);
  const Eigen::Matrix3f sample_from_camera =
      r.setup.SampleFromCamera().cast<float>();
  int checked = 0;
  for (int y = 0; y < f.height_px(); y += 7)
    for (int x = 0; x < f.width(); x += 5) {
      const PixelReport p = InspectPixel(f, x, y);
      const Eigen::Vector3f n = r.normals(x, y);
      ASSERT_EQ(p.has_normal, HasNormal(n));
      if (!p.has_normal) {
        EXPECT_TRUE(std::isnan(p.tilt_deg));
        continue;
      }
      ++checked;
      EXPECT_EQ(p.normal_in_camera, n);
      const Eigen::Vector3f s = sample_from_camera * n;
      EXPECT_NEAR((p.normal_in_sample - s).norm(), 0, 1e-6);
      EXPECT_NEAR(p.tilt_deg, std::acos(std::min(1.f, s.z())) * 180 / M_PI,
                  1e-3);
      // Slopes of a normal: dz/dx = -nx / nz.
      EXPECT_NEAR(p.slope.x(), -s.x() / s.z(), 1e-4);
      EXPECT_NEAR(p.slope.y(), -s.y() / s.z(), 1e-4);
      EXPECT_NEAR(p.confidence, std::clamp(r.confidence(x, y), 0.f, 1.f),
                  0.5 / 255);
      EXPECT_NEAR(p.within_1deg, r.errors.within(x, y), 0.5 / 255);
      EXPECT_EQ(p.expected_error_deg, r.errors.rms_deg(x, y));
      EXPECT_EQ(ResultLayerImage(f, ResultLayer::kExpectedError)(x, y),
                ErrorColour(r.errors.rms_deg(x, y), 2.0));
      EXPECT_EQ(p.screen_point, r.screen_points.point(x, y));
      EXPECT_EQ(p.screen, r.screen_points.screen(x, y) - 1);
      EXPECT_LT(p.error_deg, 5);
      // The normals layer is the pixel's colour by eq. 5.7.
      EXPECT_EQ(ResultLayerImage(f, ResultLayer::kNormals)(x, y),
                NormalColour(s));
    }
  EXPECT_GT(checked, 20);
}

TEST(ResultFolderTest, ViewMeshIsTheIntegratedHeightSubsampled) {
  const fs::path dir = FreshTempDir("result_folder_mesh");
  MakeResult(dir);
  ResultFolder f = ReadResultFolder(dir);
  EXPECT_TRUE(ViewMesh(f, 1).vertices.empty());  // no height yet
  const SurfaceResult s = ReconstructSurface(
      f.normals, *f.setup, IntegrateOptions(), RelightOptions());
  f.height = s.height.Clone();
  const Mesh full = ViewMesh(f, 1);
  const Mesh direct =
      MeshFromHeight(s.height, s.mm_per_pixel, NormalsInSampleFrame(f));
  ASSERT_EQ(full.vertices.size(), direct.vertices.size());
  EXPECT_EQ(full.triangles.size(), direct.triangles.size());
  for (std::size_t i = 0; i < full.vertices.size(); ++i)
    EXPECT_EQ(full.vertices[i], direct.vertices[i]);
  // Every third pixel: about a ninth of the vertices, the same extent.
  const Mesh coarse = ViewMesh(f, 3);
  EXPECT_NEAR(double(coarse.vertices.size()), full.vertices.size() / 9.0,
              0.2 * full.vertices.size() / 9.0);
  auto extent = [](const Mesh& m) {
    float lo = INFINITY, hi = -INFINITY;
    for (const auto& v : m.vertices) {
      lo = std::min(lo, v.x());
      hi = std::max(hi, v.x());
    }
    return hi - lo;
  };
  EXPECT_NEAR(extent(coarse), extent(full), 3 * s.mm_per_pixel);
}

TEST(ResultFolderTest, PhotoValuesFollowTheManifest) {
  const fs::path dir = FreshTempDir("result_folder_photos");
  MakeResult(dir);
  const std::vector<PhotoValue> v = PhotoValuesAt(dir / "capture", 40, 30);
  ASSERT_EQ(v.size(), 2u + 24u);  // black, white, 3 periods x 2 axes x 4
  EXPECT_EQ(v[0].name, "black.png");
  EXPECT_EQ(v[1].name, "white.png");
  EXPECT_EQ(v[0].value,
            ReadIntensity(dir / "capture" / "black.png")(40, 30) / 65535.0);
  EXPECT_EQ(v[5].value,
            ReadIntensity(dir / "capture" / v[5].name)(40, 30) / 65535.0);
  EXPECT_THROW(PhotoValuesAt(dir / "capture", 96, 0), InputError);
}

TEST(ResultFolderTest, BadFoldersAndFilesNameTheProblem) {
  const fs::path dir = FreshTempDir("result_folder_bad");
  MakeResult(dir);
  auto message = [](const fs::path& d) {
    try {
      ReadResultFolder(d);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(dir / "capture").find("no normals.npy"), std::string::npos);
  EXPECT_NE(message(dir / "nothing").find("not a folder"), std::string::npos);
  // A mask of another size.
  WriteGray8(dir / "result" / "mask.png", Plane<uint8_t>(10, 10, 255));
  EXPECT_NE(message(dir / "result").find("mask.png"), std::string::npos);
  fs::remove(dir / "result" / "mask.png");
  // Slopes of another shape.
  const std::vector<float> two(2 * 3 * 2, 0.f);
  WriteNpy(dir / "result" / "slopes.npy", {2, 3, 2}, two.data());
  EXPECT_NE(message(dir / "result").find("slopes.npy"), std::string::npos);
}

}  // namespace
}  // namespace mesoscan
