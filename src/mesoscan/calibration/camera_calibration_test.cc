#include "mesoscan/calibration/camera_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "mesoscan/calibration/synthetic_photos.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

Camera TrueCamera() {
  Camera c;
  c.width = 480;
  c.height = 360;
  c.K << 520, 0, 243.5, 0, 522, 176.0, 0, 0, 1;
  c.distortion = {-0.12, 0.03, 0.0005, -0.0008, 0};
  return c;
}

// Seeded target poses around the camera axis, tilted up to ~30 degrees.
std::vector<fs::path> RenderViews(const fs::path& dir,
                                  const TargetOptions& target, int views,
                                  double noise) {
  std::vector<fs::path> paths;
  const Camera camera = TrueCamera();
  const std::vector<Eigen::Vector3d> pts = TargetPoints(target);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : pts) centre += p / pts.size();
  for (int v = 0; v < views; ++v) {
    const double a = 0.5 * std::sin(1.7 * v + 0.3),
                 b = 0.5 * std::cos(2.3 * v + 0.1);
    Eigen::Isometry3d camera_from_target = Eigen::Isometry3d::Identity();
    camera_from_target.linear() =
        (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(0.2 * v, Eigen::Vector3d::UnitZ()))
            .toRotationMatrix();
    camera_from_target.translation() =
        Eigen::Vector3d(10 * std::sin(v), 8 * std::cos(v), 190) -
        camera_from_target.linear() * centre;
    PhotoRenderOptions o;
    o.noise_sigma = noise;
    o.seed = v + 1;
    const fs::path path = dir / ("view" + std::to_string(v) + ".png");
    WriteGray8(path, RenderTarget(camera, camera_from_target, target, o));
    paths.push_back(path);
  }
  return paths;
}

// Ground truth from our own renderer: with 8 views and 2 levels of noise the
// focal lengths come back within 0.5 % and the principal point within 2 px
// (OpenCV's detectors reach ~0.05 px on sharp synthetic targets).
TEST(CameraCalibrationTest, RecoversKnownIntrinsics) {
  for (TargetType type :
       {TargetType::kChessboard, TargetType::kAsymmetricCircles,
        TargetType::kCharuco}) {
    const fs::path dir =
        FreshTempDir("calib_" + std::to_string(static_cast<int>(type)));
    CameraCalibrationOptions options;
    options.target.type = type;
    if (type == TargetType::kChessboard) {
      options.target.columns = 9;
      options.target.rows = 6;
      options.target.spacing_mm = 10;
    } else if (type == TargetType::kCharuco) {
      options.target.columns = 10;
      options.target.rows = 7;
      options.target.spacing_mm = 11;
    } else {
      options.target.spacing_mm = 6;
    }
    std::vector<fs::path> photos = RenderViews(dir, options.target, 8, 2.0);
    // A photo without the target is listed and skipped.
    WriteGray8(dir / "blank.png", Plane<uint8_t>(480, 360, 200));
    photos.push_back(dir / "blank.png");
    const CameraCalibration c = CalibrateCamera(photos, options);
    const Camera truth = TrueCamera();
    EXPECT_FALSE(c.images.back().found);
    int found = 0;
    for (const auto& image : c.images) found += image.found;
    EXPECT_EQ(found, 8) << "target type " << static_cast<int>(type);
    EXPECT_LT(c.rms_px, 0.3);
    EXPECT_NEAR(c.camera.K(0, 0), truth.K(0, 0), 0.005 * truth.K(0, 0));
    EXPECT_NEAR(c.camera.K(1, 1), truth.K(1, 1), 0.005 * truth.K(1, 1));
    EXPECT_NEAR(c.camera.K(0, 2), truth.K(0, 2), 2.0);
    EXPECT_NEAR(c.camera.K(1, 2), truth.K(1, 2), 2.0);
    // k1 and k2 trade off against each other; what matters is where points
    // land: project rays with both models over the part of the image the
    // targets covered (the centre 60 %; beyond it the model extrapolates).
    double worst = 0;
    for (double u = 100; u < 380; u += 20)
      for (double v = 75; v < 285; v += 20) {
        const Eigen::Vector3d ray = truth.PixelRay(u, v);
        worst = std::max(
            worst, (c.camera.Project(ray) - Eigen::Vector2d(u, v)).norm());
      }
    EXPECT_LT(worst, 1.0) << "worst reprojection difference over the image, px";
  }
}

// The real photos in shared/data (nobody here made them): 25 hand-held views
// of a 4 x 11 asymmetric circle grid, 20 mm. No ground truth; a working
// calibration finds the grid in most photos and reprojects within a pixel.
TEST(CameraCalibrationTest, RealCircleGridPhotos) {
  const fs::path dir = fs::path(MESOSCAN_SHARED_DATA) / "circle-grid-640x512";
  if (!fs::exists(dir)) GTEST_SKIP() << "no shared data at " << dir;
  std::vector<fs::path> photos;
  for (int i = 1; i <= 25; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "left%02d.jpg", i);
    photos.push_back(dir / name);
  }
  CameraCalibrationOptions options;  // 4 x 11 asymmetric, 20 mm
  const CameraCalibration c = CalibrateCamera(photos, options);
  int found = 0;
  for (const auto& image : c.images) found += image.found;
  EXPECT_GE(found, 20);
  EXPECT_LT(c.rms_px, 1.0);
  EXPECT_EQ(c.camera.width, 640);
  EXPECT_EQ(c.camera.height, 512);
  EXPECT_GT(c.camera.K(0, 0), 100);
  EXPECT_NEAR(c.camera.K(0, 2), 320, 80);
  std::printf(
      "real photos: %d/25 found, rms %.3f px, fx %.2f fy %.2f cx %.2f cy %.2f "
      "k1 %.4f k2 %.4f p1 %.5f p2 %.5f\n",
      found, c.rms_px, c.camera.K(0, 0), c.camera.K(1, 1), c.camera.K(0, 2),
      c.camera.K(1, 2), c.camera.distortion[0], c.camera.distortion[1],
      c.camera.distortion[2], c.camera.distortion[3]);
}

TEST(SamplePlaneTest, RecoversAKnownBasePlane) {
  const fs::path dir = FreshTempDir("calib_sample");
  const Camera camera = TrueCamera();
  TargetOptions target;
  target.type = TargetType::kChessboard;
  target.columns = 9;
  target.rows = 6;
  target.spacing_mm = 12;
  Eigen::Isometry3d camera_from_target = Eigen::Isometry3d::Identity();
  camera_from_target.linear() =
      Eigen::AngleAxisd(M_PI + 0.2, Eigen::Vector3d::UnitX())
          .toRotationMatrix() *
      Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
  camera_from_target.translation() = Eigen::Vector3d(-50, 30, 250);
  PhotoRenderOptions o;
  o.noise_sigma = 2;
  WriteGray8(dir / "t.png",
             RenderTarget(camera, camera_from_target, target, o));
  const double thickness = 3.0;
  const SamplePoseResult r =
      EstimateSamplePlane(camera, dir / "t.png", target, thickness);
  Eigen::Vector3d normal = camera_from_target.linear().col(2);
  if (normal.dot(camera_from_target.translation()) > 0) normal = -normal;
  const Eigen::Vector3d point =
      camera_from_target.translation() - thickness * normal;
  // Board corners at 2 grey levels of noise: ~0.05 px, so a tenth of a degree
  // and a fraction of a mm at 250 mm.
  EXPECT_LT(std::acos(std::min(1.0, r.normal.dot(normal))) * 180 / M_PI, 0.2);
  EXPECT_LT(std::abs(normal.dot(r.point - point)),
            0.5);  // distance between the planes
  EXPECT_LT(r.rms_px, 0.3);
  WriteGray8(dir / "blank.png", Plane<uint8_t>(480, 360, 200));
  EXPECT_THROW(EstimateSamplePlane(camera, dir / "blank.png", target, 0),
               InputError);
  WriteGray8(dir / "small.png", Plane<uint8_t>(48, 36, 200));
  EXPECT_THROW(EstimateSamplePlane(camera, dir / "small.png", target, 0),
               InputError);
}

TEST(CameraCalibrationTest, BadPhotoSets) {
  const fs::path dir = FreshTempDir("calib_bad");
  CameraCalibrationOptions options;
  WriteGray8(dir / "a.png", Plane<uint8_t>(64, 48, 200));
  WriteGray8(dir / "b.png", Plane<uint8_t>(64, 48, 200));
  WriteGray8(dir / "c.png", Plane<uint8_t>(32, 48, 200));
  try {
    CalibrateCamera({dir / "a.png", dir / "b.png"}, options);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("found in 0 of 2"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(CalibrateCamera({dir / "a.png", dir / "c.png"}, options),
               InputError);
  EXPECT_THROW(CalibrateCamera({dir / "missing.png"}, options), InputError);
  EXPECT_THROW(CalibrateCamera({}, options), InputError);
  EXPECT_THROW(ParseTargetType("dots"), InputError);
  // Blurred beyond detection: listed as not found, then too few to calibrate.
  options.target.spacing_mm = 6;
  std::vector<fs::path> blurred;
  for (int v = 0; v < 3; ++v) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(-20, -35, 190 + 5 * v);
    PhotoRenderOptions o;
    o.blur_sigma = 12;
    blurred.push_back(dir / ("blur" + std::to_string(v) + ".png"));
    WriteGray8(blurred.back(),
               RenderTarget(TrueCamera(), pose, options.target, o));
  }
  try {
    CalibrateCamera(blurred, options);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("found in 0 of 3"), std::string::npos)
        << e.what();
  }
  // Found by fuzz_opencv_calibration: NUL bytes inside an XML attribute
  // made OpenCV's parser read address 0 (it is no longer used).
  WriteTextFile(dir / "nul.xml",
                std::string("<?xml version=\"1.0\"?>\n<opencv_storage>\n"
                            "<distortion_coefficients type_id=") +
                    std::string(16, '\0') + "\"opencv-matrix\">\n");
  try {
    ReadOpenCvCalibration(dir / "nul.xml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("binary bytes"), std::string::npos)
        << e.what();
  }
}

TEST(CameraCalibrationTest, ReadsOpenCvCalibrationFiles) {
  const fs::path dir = FreshTempDir("calib_opencv");
  for (const char* name : {"c.yml", "c.xml"}) {
    cv::FileStorage fs((dir / name).string(), cv::FileStorage::WRITE);
    const cv::Mat k =
        (cv::Mat_<double>(3, 3) << 800, 0, 320, 0, 805, 240, 0, 0, 1);
    const cv::Mat d = (cv::Mat_<double>(5, 1) << -0.1, 0.01, 0.001, 0.002, 0.0);
    fs << "image_width" << 640 << "image_height" << 480 << "camera_matrix" << k
       << "distortion_coefficients" << d;
    fs.release();
    const Camera c = ReadOpenCvCalibration(dir / name);
    EXPECT_EQ(c.width, 640);
    EXPECT_DOUBLE_EQ(c.K(1, 1), 805);
    EXPECT_DOUBLE_EQ(c.distortion[3], 0.002);
  }
  WriteTextFile(dir / "bad.yml", "%YAML:1.0\nfoo: 1\n");
  EXPECT_THROW(ReadOpenCvCalibration(dir / "bad.yml"), InputError);
  EXPECT_THROW(ReadOpenCvCalibration(dir / "none.yml"), InputError);
  // Found by fuzz_opencv_calibration: a matrix header that declares
  // 4 x 1000000000 values made OpenCV allocate 32 GB before reading them.
  WriteTextFile(dir / "huge.yml",
                "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                "camera_matrix: !!opencv-matrix\n   rows: 4\n"
                "   cols: 1000000000\n   dt: d\n   data: [ 500., 0. ]\n");
  try {
    ReadOpenCvCalibration(dir / "huge.yml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera_matrix: rows and cols"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mesoscan
