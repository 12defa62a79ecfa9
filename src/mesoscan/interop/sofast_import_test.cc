#include "mesoscan/interop/sofast_import.h"

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "mesoscan/interop/hdf5_file.h"
#include "mesoscan/interop/sofast_compare.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

fs::path DataDir() {
  return fs::path(MESOSCAN_SHARED_DATA) / "opencsp-sofast-facet";
}

SofastFiles Files(const fs::path& d, const std::string& display) {
  SofastFiles f;
  f.measurement = d / "measurement_facet.h5";
  f.camera = d / "camera_sofast_downsampled.h5";
  f.display = d / display;
  f.orientation = d / "spatial_orientation.h5";
  f.calibration = d / "image_calibration.h5";
  f.facet = d / "Facet_NSTTF.json";
  return f;
}

// Real photos of a real mirror, processed by OpenCSP with each of its three
// display models: mesoscan's defaults must reproduce its results. Bounds:
// OpenCSP processed 7105 pixels; decoding agrees to a fraction of a
// millimetre on a screen 10 m away (0.2 mm median, 0.5 mm p95: OpenCSP's
// four-step phases and ours differ only by the linearisation); with the same
// plane, normals agree to 0.05 mrad; with mesoscan's own corner fit (a PnP
// on four corners 85 px apart, whose tilt the corners pin down to tens of
// mrad) to 0.3 mrad.
TEST(SofastImportTest, DefaultsReproduceOpenCspOnARealFacet) {
  const fs::path d = DataDir();
  if (!fs::exists(d)) GTEST_SKIP() << "no shared data";
  struct Case {
    const char* display;
    const char* expected;
  };
  for (const Case& c :
       {Case{"display_rectangular.h5", "data_rectangular.h5"},
        Case{"display_distorted_2d.h5", "data.h5"},
        Case{"display_distorted_3d.h5", "data_distorted_3d.h5"}}) {
    const fs::path dir = FreshTempDir(std::string("sofast_") + c.display);
    const SofastImport import =
        ImportSofast(Files(d, c.display), SofastImportOptions());
    EXPECT_TRUE(import.facet_fitted);
    EXPECT_EQ(import.patterns.size(), 32u);
    EXPECT_DOUBLE_EQ(import.model.phase.value_min, 50);
    WriteSofastCapture(dir / "cap", import);
    const SofastComparison r = CompareWithSofast(
        dir / "cap", d / "expected" / c.expected, RecoverOptions());
    SCOPED_TRACE(FormatSofastRow(r));
    EXPECT_EQ(r.reference_pixels, 7105);
    EXPECT_GE(r.covered, 0.995 * r.reference_pixels);
    EXPECT_LE(r.extra, 0.01 * r.reference_pixels);
    EXPECT_LE(r.screen_median_mm, 0.2);
    EXPECT_LE(r.screen_p95_mm, 0.5);
    EXPECT_LE(r.normal_mean_mrad, 0.05);
    EXPECT_LE(r.own_mean_mrad, 0.3);
    fs::remove_all(dir);
  }
}

TEST(SofastImportTest, AnUndefinedMirrorFacesTheBisectorAndStillDecodes) {
  const fs::path d = DataDir();
  if (!fs::exists(d)) GTEST_SKIP() << "no shared data";
  SofastFiles files = Files(d, "display_rectangular.h5");
  files.facet.clear();
  const SofastImport import = ImportSofast(files, SofastImportOptions());
  EXPECT_FALSE(import.facet_fitted);
  EXPECT_FALSE(import.facet_mask.empty());
  // The plane lies dist_optic_screen (10.232 m) from the screen's origin.
  const Eigen::Vector3d origin =
      import.setup.screens[0].camera_from_screen *
      Eigen::Vector3d(import.setup.screens[0].width_px *
                          import.setup.screens[0].pixel_pitch_mm.x() / 2,
                      import.setup.screens[0].height_px *
                          import.setup.screens[0].pixel_pitch_mm.y() / 2,
                      0);
  EXPECT_NEAR((import.setup.sample.point - origin).norm(), 10232, 1e-6);
  const fs::path dir = FreshTempDir("sofast_undefined");
  WriteSofastCapture(dir / "cap", import);
  EXPECT_FALSE(ReadCaptureManifest(dir / "cap").mask.empty());
  const SofastComparison r = CompareWithSofast(
      dir / "cap", d / "expected" / "data_rectangular.h5", RecoverOptions());
  // Decoding does not depend on the plane; SOFAST's active pixels keep the
  // stray-lit wall around the facet and the pixels its edge cuts out.
  EXPECT_GE(r.covered, 0.995 * r.reference_pixels);
  EXPECT_LE(r.extra, 0.01 * r.reference_pixels);
  EXPECT_LE(r.screen_median_mm, 0.2);
  // The bisector plane is within a few degrees of the facet's.
  EXPECT_LT(r.plane_angle_mrad, 100);
  fs::remove_all(dir);
}

TEST(SofastImportTest, MinDisplayValueFollowsTheCalibrationsFoot) {
  // A response flat up to 60 and steep above: the range starts where the
  // last flat step ends.
  const std::vector<double> values = {0, 20, 40, 60, 80, 100, 255};
  const std::vector<double> camera = {1, 1.1, 1.3, 1.6, 20, 40, 200};
  EXPECT_DOUBLE_EQ(SofastMinDisplayValue(values, camera, 0.4), 60);
  // A linear response has no foot.
  EXPECT_DOUBLE_EQ(SofastMinDisplayValue({0, 128, 255}, {0, 128, 255}, 0.4), 0);
}

// Copies of the real files, edited with HDF5's API, for bad-input tests.
class SofastBadInputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(DataDir())) GTEST_SKIP() << "no shared data";
    dir_ = FreshTempDir(
        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    for (const auto& e : fs::directory_iterator(DataDir()))
      if (e.is_regular_file()) {
        fs::copy_file(e.path(), dir_ / e.path().filename());
        fs::permissions(dir_ / e.path().filename(), fs::perms::owner_write,
                        fs::perm_options::add);
      }
    files_ = Files(dir_, "display_rectangular.h5");
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  // Replaces `dataset` of `file` with doubles of shape `dims`.
  void Replace(const fs::path& file, const std::string& dataset,
               const std::vector<hsize_t>& dims,
               const std::vector<double>& values) {
    H5::H5File f(file.string(), H5F_ACC_RDWR);
    f.unlink(dataset);
    H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
    H5::DataSet set =
        f.createDataSet(dataset, H5::PredType::NATIVE_DOUBLE, space);
    set.write(values.data(), H5::PredType::NATIVE_DOUBLE);
  }
  // Expects the import to fail naming every piece of `parts`, and that
  // nothing is written.
  void ExpectFails(const std::vector<std::string>& parts) {
    const fs::path out = dir_ / "out";
    try {
      WriteSofastCapture(out, ImportSofast(files_, SofastImportOptions()));
      FAIL() << "no error";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      for (const std::string& p : parts)
        EXPECT_NE(message.find(p), std::string::npos) << message;
    }
    EXPECT_FALSE(fs::exists(out));
  }
  fs::path dir_;
  SofastFiles files_;
};

TEST_F(SofastBadInputTest, NotAnHdf5File) {
  std::ofstream(files_.camera) << "not hdf5\n";
  ExpectFails({files_.camera.string(), "not an HDF5 file"});
}

TEST_F(SofastBadInputTest, TruncatedFile) {
  fs::resize_file(files_.measurement, 4096);
  ExpectFails({files_.measurement.string()});
}

TEST_F(SofastBadInputTest, MissingDataset) {
  H5::H5File(files_.measurement.string(), H5F_ACC_RDWR)
      .unlink("MeasurementSofastFringe/fringe_periods_x");
  ExpectFails({files_.measurement.string(), "fringe_periods_x", "missing"});
}

TEST_F(SofastBadInputTest, FrameCountDoesNotMatchThePeriods) {
  Replace(files_.measurement, "MeasurementSofastFringe/fringe_periods_x", {3},
          {0.9, 3.9, 15.9});
  ExpectFails(
      {files_.measurement.string(), "fringe_images", "32 frames", "need 28"});
}

TEST_F(SofastBadInputTest, MaskImagesDoNotMatchTheFringes) {
  Replace(files_.measurement, "MeasurementSofastFringe/mask_images",
          {154, 203, 1}, std::vector<double>(154 * 203, 0));
  ExpectFails({files_.measurement.string(), "mask_images", "x 2"});
}

TEST_F(SofastBadInputTest, ImagesDoNotMatchTheCamera) {
  Replace(files_.camera, "Camera/image_shape_xy", {2}, {200, 154});
  ExpectFails(
      {files_.measurement.string(), "fringe_images", "203x154", "200x154"});
}

// Sizes no int holds (a cast would be undefined) and a screen of no size.
TEST_F(SofastBadInputTest, SizesThatAreNotNumbersOfPixels) {
  Replace(files_.camera, "Camera/image_shape_xy", {2}, {1e300, 154});
  ExpectFails({files_.camera.string(), "image_shape_xy", "whole pixels"});
  Replace(files_.camera, "Camera/image_shape_xy", {2}, {203, 154});
  Replace(files_.display, "DisplayShape/screen_x", {},
          {std::numeric_limits<double>::quiet_NaN()});
  ExpectFails({files_.display.string(), "must be positive"});
  Replace(files_.display, "DisplayShape/screen_x", {}, {1e9});
  ExpectFails({files_.display.string(), "larger than 100 m"});
}

TEST_F(SofastBadInputTest, DisplayShapeDoesNotMatchItsFractions) {
  files_.display = dir_ / "display_distorted_2d.h5";
  Replace(files_.display, "DisplayShape/xy_screen_coords", {2, 100},
          std::vector<double>(200, 0.5));
  ExpectFails(
      {files_.display.string(), "xy_screen_coords", "100 points", "121"});
}

TEST_F(SofastBadInputTest, ResponseThatIsNotMonotonic) {
  std::vector<double> camera =
      Hdf5File(files_.calibration)
          .ReadDoubles("ImageCalibration/camera_values");
  camera[5] = camera[4] - 1;
  Replace(files_.calibration, "ImageCalibration/camera_values", {camera.size()},
          camera);
  ExpectFails({files_.calibration.string(), "camera_values", "not monotonic"});
}

TEST_F(SofastBadInputTest, AFacetThatIsNotJson) {
  std::ofstream(files_.facet) << "{ not json";
  ExpectFails({files_.facet.string(), "not valid JSON"});
}

TEST_F(SofastBadInputTest, ANonEmptyOutputFolderIsLeftAlone) {
  const SofastImport import = ImportSofast(files_, SofastImportOptions());
  fs::create_directories(dir_ / "out");
  std::ofstream(dir_ / "out" / "keep.txt") << "mine\n";
  EXPECT_THROW(WriteSofastCapture(dir_ / "out", import), InputError);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "keep.txt"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "manifest.json"));
}

}  // namespace
}  // namespace mesoscan
