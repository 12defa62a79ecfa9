#include "mesoscan/geometry/setup.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

bool Finite(double v) { return std::isfinite(v); }

double Number(const json& j, const std::string& where,
              const std::string& what) {
  Require(j.is_number(), where, what + " must be a number");
  const double v = j.get<double>();
  Require(Finite(v), where, what + " is not finite");
  return v;
}

template <int R, int C>
Eigen::Matrix<double, R, C> Matrix(const json& j, const std::string& where,
                                   const std::string& what) {
  Require(j.is_array() && j.size() == R, where,
          what + " must be a " + std::to_string(R) + "x" + std::to_string(C) +
              " array");
  Eigen::Matrix<double, R, C> m;
  for (int r = 0; r < R; ++r) {
    Require(j[r].is_array() && j[r].size() == C, where,
            what + " row " + std::to_string(r) + " must have " +
                std::to_string(C) + " numbers");
    for (int c = 0; c < C; ++c) m(r, c) = Number(j[r][c], where, what);
  }
  return m;
}

Eigen::Vector3d Vector3(const json& j, const std::string& where,
                        const std::string& what) {
  Require(j.is_array() && j.size() == 3, where, what + " must be [x, y, z]");
  return {Number(j[0], where, what), Number(j[1], where, what),
          Number(j[2], where, what)};
}

json ToJson(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (int r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

void Setup::Check(const std::string& where) const {
  Require(camera.width > 0 && camera.height > 0, where,
          "camera width and height must be positive");
  Require(camera.K.allFinite(), where, "camera K has a non-finite value");
  Require(camera.K(0, 0) > 0 && camera.K(1, 1) > 0, where,
          "camera focal lengths K[0][0], K[1][1] must be positive");
  Require(camera.K(1, 0) == 0 && camera.K(2, 0) == 0 && camera.K(2, 1) == 0 &&
              camera.K(2, 2) == 1,
          where, "camera K must be [[fx,s,cx],[0,fy,cy],[0,0,1]]");
  for (double d : camera.distortion)
    Require(Finite(d), where, "camera distortion has a non-finite value");
  Require(!screens.empty(), where, "at least one screen is needed");
  for (const Screen& s : screens) {
    const std::string w = where + ": screen '" + s.name + "'";
    Require(s.width_px > 0 && s.height_px > 0, w,
            "width_px and height_px must be positive");
    Require(s.pixel_pitch_mm.allFinite() && s.pixel_pitch_mm.minCoeff() > 0, w,
            "pixel_pitch_mm must be positive");
    const Eigen::Matrix4d& m = s.camera_from_screen.matrix();
    Require(m.allFinite(), w, "camera_from_screen has a non-finite value");
    Require(m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-12), w,
            "camera_from_screen last row must be [0,0,0,1]");
    const Eigen::Matrix3d r = s.camera_from_screen.linear();
    Require((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
                r.determinant() > 0,
            w,
            "camera_from_screen rotation is not a rotation (R^T R != I or det "
            "!= 1)");
  }
  Require(sample.point.allFinite() && sample.normal.allFinite(), where,
          "sample point/normal has a non-finite value");
  Require(std::abs(sample.normal.norm() - 1.0) < 1e-6, where,
          "sample normal must be a unit vector");
  Require(
      sample.normal.dot(sample.point) < 0, where,
      "sample plane must lie in front of the camera with its normal toward it");
}

std::optional<double> Setup::RayToSample(const Eigen::Vector3d& ray) const {
  const double denom = sample.normal.dot(ray);
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const double t = sample.normal.dot(sample.point) / denom;
  if (t <= 0) return std::nullopt;
  return t;
}

std::optional<Eigen::Vector2d> Screen::Trace(const Eigen::Vector3d& origin,
                                             const Eigen::Vector3d& dir,
                                             double* t) const {
  const Eigen::Isometry3d screen_from_camera = camera_from_screen.inverse();
  double sx = 0, sy = 0, distance = 0;
  if (!HitScreenFrame<double>(screen_from_camera * origin,
                              screen_from_camera.linear() * dir,
                              pixel_pitch_mm.x(), pixel_pitch_mm.y(), width_px,
                              height_px, &sx, &sy, &distance))
    return std::nullopt;
  if (t) *t = distance;
  return Eigen::Vector2d(sx, sy);
}

std::optional<ScreenHit> Setup::TraceToScreens(
    const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const {
  std::optional<ScreenHit> best;
  double best_t = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(screens.size()); ++i) {
    double t = 0;
    const std::optional<Eigen::Vector2d> p = screens[i].Trace(origin, dir, &t);
    if (p && t < best_t) {
      best_t = t;
      best = ScreenHit{i, p->x(), p->y()};
    }
  }
  return best;
}

Eigen::Matrix3d Setup::SampleFromCamera() const {
  const Eigen::Vector3d z = sample.normal;
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z * z.x();
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - z * z.y();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d m;
  m.row(0) = x;
  m.row(1) = y;
  m.row(2) = z;
  return m;
}

Setup ReadSetup(const fs::path& path) {
  const std::string where = path.string();
  json j;
  try {
    j = json::parse(ReadTextFile(path));
  } catch (const json::exception& e) {
    throw InputError(where + ": not valid JSON (" + e.what() + ")");
  }
  Setup setup;
  try {
    Require(j.is_object(), where, "top level must be an object");
    Require(j.value("units", "mm") == "mm", where, "units must be \"mm\"");
    Require(j.contains("camera"), where, "missing 'camera'");
    const json& c = j["camera"];
    setup.camera.width =
        static_cast<int>(Number(c.at("width"), where, "camera width"));
    setup.camera.height =
        static_cast<int>(Number(c.at("height"), where, "camera height"));
    setup.camera.K = Matrix<3, 3>(c.at("K"), where, "camera K");
    if (c.contains("distortion")) {
      const json& d = c["distortion"];
      Require(d.is_array() && d.size() <= 5, where,
              "camera distortion must be [k1,k2,p1,p2,k3]");
      for (std::size_t i = 0; i < d.size(); ++i)
        setup.camera.distortion[i] = Number(d[i], where, "camera distortion");
    }
    Require(j.contains("screens") && j["screens"].is_array(), where,
            "missing 'screens' list");
    for (const json& s : j["screens"]) {
      Screen screen;
      screen.name =
          s.value("name", "screen" + std::to_string(setup.screens.size()));
      const std::string w = "screen '" + screen.name + "'";
      screen.width_px =
          static_cast<int>(Number(s.at("width_px"), where, w + " width_px"));
      screen.height_px =
          static_cast<int>(Number(s.at("height_px"), where, w + " height_px"));
      const json& p = s.at("pixel_pitch_mm");
      Require(p.is_array() && p.size() == 2, where,
              w + " pixel_pitch_mm must be [px, py]");
      screen.pixel_pitch_mm = {Number(p[0], where, w + " pitch"),
                               Number(p[1], where, w + " pitch")};
      screen.camera_from_screen.matrix() = Matrix<4, 4>(
          s.at("camera_from_screen"), where, w + " camera_from_screen");
      setup.screens.push_back(screen);
    }
    Require(j.contains("sample"), where, "missing 'sample'");
    setup.sample.point =
        Vector3(j["sample"].at("point"), where, "sample point");
    setup.sample.normal =
        Vector3(j["sample"].at("normal"), where, "sample normal");
  } catch (const json::exception& e) {
    throw InputError(where + ": missing or wrong field (" + e.what() + ")");
  }
  setup.Check(where);
  return setup;
}

void WriteSetup(const fs::path& path, const Setup& setup) {
  setup.Check(path.string());
  json j;
  j["units"] = "mm";
  j["camera"]["width"] = setup.camera.width;
  j["camera"]["height"] = setup.camera.height;
  j["camera"]["K"] = ToJson(setup.camera.K);
  j["camera"]["distortion"] = setup.camera.distortion;
  j["screens"] = json::array();
  for (const Screen& s : setup.screens) {
    json js;
    js["name"] = s.name;
    js["width_px"] = s.width_px;
    js["height_px"] = s.height_px;
    js["pixel_pitch_mm"] = {s.pixel_pitch_mm.x(), s.pixel_pitch_mm.y()};
    js["camera_from_screen"] = ToJson(s.camera_from_screen.matrix());
    j["screens"].push_back(js);
  }
  j["sample"]["point"] = {setup.sample.point.x(), setup.sample.point.y(),
                          setup.sample.point.z()};
  j["sample"]["normal"] = {setup.sample.normal.x(), setup.sample.normal.y(),
                           setup.sample.normal.z()};
  WriteTextFile(path, j.dump(2) + "\n");
}

int Setup::DesktopOffset(int screen) const {
  int offset = 0;
  for (int s = 0; s < screen; ++s) offset += screens[s].width_px;
  return offset;
}

int Setup::DesktopHeight() const {
  int height = 0;
  for (const Screen& s : screens) height = std::max(height, s.height_px);
  return height;
}

}  // namespace mesoscan
