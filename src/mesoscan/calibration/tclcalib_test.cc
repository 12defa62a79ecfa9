#include "mesoscan/calibration/tclcalib.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

// Thesis fig. 5.4, as printed (with its listing's line numbers).
constexpr const char* kFigure54 =
    R"(01 | 640.000000 # NDX - [pix] number of pixels in x direction
02 | 480.000000 # NDY
03 | 6.384000 # Sx - effective CCD chip size in horizontal direction
04 | 4.804800 # Sy -
05 | 0.963191 # Asp - aspect ratio
06 | 5.939386 # Effective focal length
07 | 353.051566 # Cx - [pix] principal point
08 | 245.274074 # Cy
09 | -0.006705 # Rad1 - lens distortion parameters
10 | 0.000157 # Rad2
11 | 0.000786 # Tan1
12 | -0.005542 # Tan2
13 | -0.032590 # Inverse lens distortion parameters
14 | 0.001763
15 | -0.000759
16 | 0.005345
17 | 0.001896
18 | -0.000100
19 | 0.000001
20 | -0.039093
21 | -505.7523 # Tx - [mm] Extrinsic parameters
22 | 109.213337 # Ty
23 | 995.917779 # Tz
24 | -170.885852 # Rx [rad]
25 | -2.951705 # Ry
26 | -6.014927 # Rz
)";

// Heikkila's forward model, written from the paper rather than through our
// Camera: sensor millimetres, distortion there, then pixels.
Eigen::Vector2d HeikkilaProject(const Eigen::Vector3d& x_in_camera) {
  const double ndx = 640, ndy = 480, sx = 6.384, sy = 4.8048, asp = 0.963191,
               f = 5.939386, cx = 353.051566, cy = 245.274074, k1 = -0.006705,
               k2 = 0.000157, p1 = 0.000786, p2 = -0.005542;
  const double u = f * x_in_camera.x() / x_in_camera.z(),
               v = f * x_in_camera.y() / x_in_camera.z();
  const double r2 = u * u + v * v;
  const double du =
      u * (k1 * r2 + k2 * r2 * r2) + 2 * p1 * u * v + p2 * (r2 + 2 * u * u);
  const double dv =
      v * (k1 * r2 + k2 * r2 * r2) + p1 * (r2 + 2 * v * v) + 2 * p2 * u * v;
  return {ndx / sx * asp * (u + du) + cx, ndy / sy * (v + dv) + cy};
}

TEST(TclcalibTest, ReadsTheThesisFigureWithCorrectedEquations) {
  const fs::path dir = FreshTempDir("tclcalib");
  WriteTextFile(dir / "fig54.txt", kFigure54);
  const TclcalibCalibration c = ReadTclcalib(dir / "fig54.txt");
  EXPECT_EQ(c.camera.width, 640);
  EXPECT_EQ(c.camera.height, 480);
  // Corrected eq. 5.1: f / (mm per pixel), the aspect on x.
  EXPECT_NEAR(c.camera.K(0, 0), 5.939386 * 640 / 6.384 * 0.963191, 1e-9);
  EXPECT_NEAR(c.camera.K(1, 1), 5.939386 * 480 / 4.8048, 1e-9);
  // The printed eq. 5.1 would give a focal length of 0.06 px.
  EXPECT_GT(c.camera.K(0, 0), 500);
  // The pose is a rotation, and puts the target about 1 m in front.
  const Eigen::Matrix3d& r = c.camera_from_target.linear();
  EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  // Points of the target (a 300 mm square around its origin): our camera
  // and pose project them where Heikkila's model does, to 1e-6 px, so the
  // distortion conversion (k1 f^2, k2 f^4, p1 f, p2 f) is exact.
  int in_view = 0;
  for (double x = 0; x <= 600; x += 50)
    for (double y = -300; y <= 300; y += 50) {
      const Eigen::Vector3d p = c.camera_from_target * Eigen::Vector3d(x, y, 0);
      ASSERT_GT(p.z(), 0);
      const Eigen::Vector2d ours = c.camera.Project(p);
      const Eigen::Vector2d theirs = HeikkilaProject(p);
      EXPECT_LT((ours - theirs).norm(), 1e-6) << x << " " << y;
      in_view +=
          ours.x() >= 0 && ours.x() < 640 && ours.y() >= 0 && ours.y() < 480;
    }
  EXPECT_GT(in_view, 50);  // degrees, not radians: the target is in view
}

// Eq. 5.2 as printed is not a rotation for general angles, which is why it
// is replaced by Rz Ry Rx.
TEST(TclcalibTest, PrintedEquation52IsNotARotation) {
  const double x = 0.3, y = -0.2, z = 0.5;
  const double cx = std::cos(x), cy = std::cos(y), cz = std::cos(z),
               sx = std::sin(x), sy = std::sin(y), sz = std::sin(z);
  Eigen::Matrix3d printed;
  printed << cz * cy, sz * cy, sy, cz * sy * sx + sz * cx,
      cz * cx - sz * sy * sx, -cy * sy, sz * sx - cz * sy * cx,
      sz * sy * cx + sx * cz, cy * cx;
  EXPECT_GT(
      (printed * printed.transpose() - Eigen::Matrix3d::Identity()).norm(),
      0.05);
  const Eigen::Matrix3d r = HeikkilaRotation(x, y, z);
  EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(TclcalibTest, RoundTripsSeededCalibrations) {
  const fs::path dir = FreshTempDir("tclcalib_rt");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 5; ++i) {
    TclcalibCalibration c;
    c.camera.width = 1280;
    c.camera.height = 960;
    c.camera.K << 1500 + 100 * u(rng), 0, 640 + 20 * u(rng), 0,
        1510 + 100 * u(rng), 480 + 20 * u(rng), 0, 0, 1;
    c.camera.distortion = {0.2 * u(rng), 0.1 * u(rng), 0.002 * u(rng),
                           0.002 * u(rng), 0};
    c.camera_from_target.linear() =
        HeikkilaRotation(M_PI + 0.4 * u(rng), 0.4 * u(rng), 3 * u(rng));
    c.camera_from_target.translation() =
        Eigen::Vector3d(100 * u(rng), 100 * u(rng), 500 + 100 * u(rng));
    WriteTclcalib(dir / "c.txt", c, 0.0048);
    const TclcalibCalibration back = ReadTclcalib(dir / "c.txt");
    EXPECT_LT((back.camera.K - c.camera.K).norm(), 1e-5);
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(back.camera.distortion[k], c.camera.distortion[k], 1e-7);
    EXPECT_LT((back.camera_from_target.matrix() - c.camera_from_target.matrix())
                  .norm(),
              1e-5);
  }
}

TEST(TclcalibTest, BadFiles) {
  const fs::path dir = FreshTempDir("tclcalib_bad");
  EXPECT_THROW(ReadTclcalib(dir / "none.txt"), InputError);
  WriteTextFile(dir / "short.txt", "640\n480\n");
  try {
    ReadTclcalib(dir / "short.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("26 values"), std::string::npos);
  }
  std::string text = kFigure54;
  WriteTextFile(dir / "word.txt", "NDX # pixels\n" + text);
  EXPECT_THROW(ReadTclcalib(dir / "word.txt"), InputError);
  std::string negative = text;
  negative.replace(negative.find("5.939386"), 8, "-5.93938");
  WriteTextFile(dir / "negative.txt", negative);
  EXPECT_THROW(ReadTclcalib(dir / "negative.txt"), InputError);
  // A pixel count no int holds (casting it would be undefined).
  std::string huge = text;
  huge.replace(huge.find("640.000000"), 10, "1e300     ");
  WriteTextFile(dir / "huge.txt", huge);
  EXPECT_THROW(ReadTclcalib(dir / "huge.txt"), InputError);
}

}  // namespace
}  // namespace mesoscan
