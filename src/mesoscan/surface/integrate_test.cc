#include "mesoscan/surface/integrate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/surface/mesh.h"
#include "mesoscan/surface/relight.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

// z(x, y) in mm over pixel coordinates, and its exact gradients.
struct Relief {
  double a = 0.3, b = 0.002;
  double Height(double x, double y) const {
    return a * std::sin(x / 9.0) * std::cos(y / 7.0) + b * x * y;
  }
  double Dx(double x, double y) const {
    return a / 9.0 * std::cos(x / 9.0) * std::cos(y / 7.0) + b * y;
  }
  double Dy(double x, double y) const {
    return -a / 7.0 * std::sin(x / 9.0) * std::sin(y / 7.0) + b * x;
  }
};

Gradients MakeGradients(const Relief& r, int w, int h,
                        const std::function<bool(int, int)>& inside) {
  Gradients g;
  g.dx = Plane<float>(w, h, NAN);
  g.dy = Plane<float>(w, h, NAN);
  g.mm_per_pixel = 0.1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (inside(x, y)) {
        g.dx(x, y) = static_cast<float>(r.Dx(x, y));
        g.dy(x, y) = static_cast<float>(r.Dy(x, y));
      }
  return g;
}

// RMS difference after removing the mean offset, over finite pixels.
double RmsError(const Plane<float>& z, const Relief& r) {
  double mean = 0;
  long n = 0;
  for (int y = 0; y < z.height(); ++y)
    for (int x = 0; x < z.width(); ++x)
      if (std::isfinite(z(x, y))) {
        mean += z(x, y) - r.Height(x, y);
        ++n;
      }
  mean /= n;
  double sum = 0;
  for (int y = 0; y < z.height(); ++y)
    for (int x = 0; x < z.width(); ++x)
      if (std::isfinite(z(x, y))) {
        const double d = z(x, y) - r.Height(x, y) - mean;
        sum += d * d;
      }
  return std::sqrt(sum / n);
}

TEST(IntegrateTest, EveryMethodRecoversAFullRectangle) {
  // Relief amplitude ~0.5 mm; the edge targets are trapezoid means, whose
  // error is ~ h^2 z''' / 12 per step: well under 1 um here.
  const Relief r;
  const Gradients g = MakeGradients(r, 80, 60, [](int, int) { return true; });
  for (auto m :
       {IntegrateOptions::Method::kDct, IntegrateOptions::Method::kPoisson,
        IntegrateOptions::Method::kRobust}) {
    IntegrateOptions o;
    o.method = m;
    EXPECT_LT(RmsError(IntegrateGradients(g, o), r), 0.002)
        << IntegrationMethodName(m);
  }
  // Frankot-Chellappa on the mirrored (periodic) gradients: its spectral
  // derivative is not the pixel difference, ~1 % of the 10 mm relief.
  IntegrateOptions o;
  o.method = IntegrateOptions::Method::kFrankotChellappa;
  EXPECT_LT(RmsError(IntegrateGradients(g, o), r), 0.1);
}

TEST(IntegrateTest, PoissonCopesWithHolesAndADisc) {
  const Relief r;
  const Gradients g = MakeGradients(r, 90, 70, [](int x, int y) {
    const double d = std::hypot(x - 45, y - 35);
    return d < 33 && std::hypot(x - 55, y - 30) > 6;  // a disc with a hole
  });
  IntegrateOptions o;
  const Plane<float> z = IntegrateGradients(g, o);
  EXPECT_LT(RmsError(z, r), 0.002);
  EXPECT_FALSE(std::isfinite(z(55, 30)));  // the hole stays empty
  EXPECT_FALSE(std::isfinite(z(0, 0)));
}

TEST(IntegrateTest, RobustWeightsKeepWrongNormalsFromSpreading) {
  // 100 scattered pixels with wrong normals (gradients off by 0.3-0.5 mm per
  // pixel): least squares spreads each into a dimple around it, the
  // reweighted solve cuts their edges out (measured: 0.12 vs 0.006 mm RMS).
  const Relief r;
  Gradients g = MakeGradients(r, 80, 60, [](int, int) { return true; });
  for (int i = 0; i < 100; ++i) {
    const int x = (i * 37) % 80, y = (i * 53) % 60;
    g.dx(x, y) += i % 2 ? 0.5f : -0.5f;
    g.dy(x, y) += 0.3f;
  }
  IntegrateOptions plain, robust;
  robust.method = IntegrateOptions::Method::kRobust;
  const double e_plain = RmsError(IntegrateGradients(g, plain), r);
  const double e_robust = RmsError(IntegrateGradients(g, robust), r);
  EXPECT_GT(e_plain, 0.05);
  EXPECT_LT(e_robust, 0.2 * e_plain);
  EXPECT_LT(e_robust, 0.02);
}

TEST(IntegrateTest, GradientsOfATiltedPlaneAndBadInput) {
  TwoScreenOptions so;
  so.camera_width = 40;
  so.camera_height = 30;
  const mesoscan::Setup setup = MakeTwoScreenSetup(so);
  // Sample-frame normal of z = 0.1 u (a 5.7 degree slope), in the camera.
  const Eigen::Vector3f n_sample = Eigen::Vector3f(-0.1f, 0, 1).normalized();
  const Eigen::Vector3f n_camera =
      setup.SampleFromCamera().cast<float>().transpose() * n_sample;
  const NormalMap normals(40, 30, n_camera);
  const Gradients g = GradientsFromNormals(normals, setup);
  EXPECT_NEAR(g.mm_per_pixel, 48.0 / 40, 0.01);
  EXPECT_NEAR(g.dx(10, 10), 0.1 * g.mm_per_pixel, 1e-5);
  EXPECT_NEAR(g.dy(10, 10), 0.0, 1e-5);
  EXPECT_THROW(GradientsFromNormals(NormalMap(41, 30, n_camera), setup),
               InputError);
  IntegrateOptions o;
  o.tolerance = 0;
  EXPECT_THROW(o.Check(), InputError);
  EXPECT_THROW(ParseIntegrationMethod("multigrid"), InputError);
  // Every method's name parses back to it.
  for (auto m :
       {IntegrateOptions::Method::kFrankotChellappa,
        IntegrateOptions::Method::kDct, IntegrateOptions::Method::kPoisson,
        IntegrateOptions::Method::kRobust})
    EXPECT_EQ(ParseIntegrationMethod(IntegrationMethodName(m)), m);
}

TEST(MeshTest, FilesHoldTheHeightsAndTriangles) {
  const fs::path dir = FreshTempDir("mesh");
  Plane<float> z(4, 3, 0.f);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) z(x, y) = 0.25f * x - 0.5f * y;
  z(3, 2) = NAN;  // one corner missing: 6 blocks - 1 = 5 quads
  const Mesh mesh = MeshFromHeight(z, 0.5, NormalMap());
  EXPECT_EQ(mesh.vertices.size(), 11u);
  EXPECT_EQ(mesh.triangles.size(), 10u);
  // Triangles face +z (counter-clockwise seen from the camera).
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f n =
        (mesh.vertices[t[1]] - mesh.vertices[t[0]])
            .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    EXPECT_GT(n.z(), 0);
  }
  WriteMeshObj(dir / "m.obj", mesh);
  const std::string obj = ReadTextFile(dir / "m.obj");
  EXPECT_EQ(std::count(obj.begin(), obj.end(), 'v'), 11);
  EXPECT_NE(obj.find("f "), std::string::npos);
  WriteMeshPly(dir / "m.ply", mesh);
  const std::string ply = ReadTextFile(dir / "m.ply");
  EXPECT_NE(ply.find("element vertex 11"), std::string::npos);
  EXPECT_NE(ply.find("element face 10"), std::string::npos);
  const std::size_t header = ply.find("end_header\n") + 11;
  EXPECT_EQ(ply.size() - header, 11u * 12 + 10u * 13);

  WriteHeightPng16(dir / "h.png", z);
  const auto j = nlohmann::json::parse(ReadTextFile(dir / "h.png.json"));
  const Plane<uint16_t> png = ReadIntensity(dir / "h.png");
  EXPECT_EQ(png(3, 2), 0);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x)
      if (std::isfinite(z(x, y))) {
        EXPECT_NEAR(j["offset_mm"].get<double>() +
                        (png(x, y) - 1) * j["mm_per_unit"].get<double>(),
                    z(x, y), j["mm_per_unit"].get<double>());
      }
  WriteHeightExr(dir / "h.exr", z);
  EXPECT_GT(fs::file_size(dir / "h.exr"), 0u);
}

TEST(RelightTest, BrightestWhereTheNormalFacesTheLight) {
  RelightOptions o;
  o.light = Eigen::Vector3d(0, 0, 1);
  NormalMap n(3, 1, Eigen::Vector3f::UnitZ());
  n(1, 0) = Eigen::Vector3f(0.6f, 0, 0.8f);
  n(2, 0) = NoNormal();
  const Plane<uint8_t> image = Relight(n, o);
  EXPECT_GT(image(0, 0), image(1, 0));
  EXPECT_EQ(image(2, 0), 0);
  o.light = Eigen::Vector3d::Zero();
  EXPECT_THROW(Relight(n, o), InputError);
}

// Thesis eq. 5.8-5.10 by hand: the light 60 degrees off the flat normal's
// axis; Phong's V.R = cos 60 deg, Blinn-Phong's N.H = cos 30 deg.
TEST(RelightTest, PhongLobeIsThesisEquation58) {
  RelightOptions o;
  o.light = Eigen::Vector3d(std::sin(M_PI / 3), 0, std::cos(M_PI / 3));
  o.ambient = 0.1;
  o.diffuse = 0.2;
  o.specular = 0.6;
  o.shininess = 2;
  const NormalMap n(1, 1, Eigen::Vector3f::UnitZ());
  const double lambert = 0.1 + 0.2 * 0.5;
  o.lobe = RelightOptions::Lobe::kPhong;
  EXPECT_EQ(Relight(n, o)(0, 0), std::lround(255 * (lambert + 0.6 * 0.25)));
  o.lobe = RelightOptions::Lobe::kBlinnPhong;
  EXPECT_EQ(Relight(n, o)(0, 0), std::lround(255 * (lambert + 0.6 * 0.75)));
  // A normal tilted halfway toward the light reflects it into the view.
  const NormalMap half(
      1, 1, Eigen::Vector3f(std::sin(M_PI / 6), 0, std::cos(M_PI / 6)));
  o.lobe = RelightOptions::Lobe::kPhong;
  EXPECT_EQ(Relight(half, o)(0, 0),
            std::lround(255 * (0.1 + 0.2 * std::cos(M_PI / 6) + 0.6)));
  for (auto lobe :
       {RelightOptions::Lobe::kBlinnPhong, RelightOptions::Lobe::kPhong})
    EXPECT_EQ(ParseRelightLobe(RelightLobeName(lobe), "lobe"), lobe);
  EXPECT_THROW(ParseRelightLobe("lambert", "lobe"), InputError);
}

}  // namespace
}  // namespace mesoscan
