#include "mesoscan/geometry/setup.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "mesoscan/geometry/tilt_range.h"
#include "mesoscan/io/json_file.h"
#include "mesoscan/util/check.h"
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

// A whole number in [1, 2^30] (sizes, counts): casting a larger double to
// int is undefined.
int Size(const json& j, const std::string& where, const std::string& what) {
  const double v = Number(j, where, what);
  Require(v == std::floor(v) && v >= 1 && v <= (1 << 30), where,
          what + " must be a positive whole number, at most 2^30");
  return static_cast<int>(v);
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

void DisplayResponse::Check(const std::string& where) const {
  if (values.empty() && light.empty()) return;
  Require(values.size() == light.size(), where,
          "display response: 'values' and 'light' differ in length");
  Require(values.size() >= 2, where,
          "display response needs at least two entries");
  for (std::size_t i = 0; i < values.size(); ++i) {
    Require(Finite(values[i]) && Finite(light[i]), where,
            "display response has a non-finite entry");
    Require(values[i] >= 0 && values[i] <= 255, where,
            "display response values must lie in [0, 255]");
    if (i > 0) {
      Require(values[i] > values[i - 1], where,
              "display response values must increase");
      Require(light[i] > light[i - 1], where,
              "display response is not monotonic: light falls or stays at "
              "value " +
                  std::to_string(values[i]));
    }
  }
}

namespace {

// y at x of the polyline through (xs, ys), xs increasing; clamped to its
// ends.
double Interpolate(const std::vector<double>& xs, const std::vector<double>& ys,
                   double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const std::size_t k = std::upper_bound(xs.begin(), xs.end(), x) - xs.begin();
  const double a = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
  return ys[k - 1] + a * (ys[k] - ys[k - 1]);
}

}  // namespace

double DisplayResponse::ValueOfShare(double t) const {
  MESO_CHECK(values.size() >= 2);
  return Interpolate(light, values,
                     light.front() + t * (light.back() - light.front()));
}

double DisplayResponse::ShareOfValue(double v) const {
  MESO_CHECK(values.size() >= 2);
  return (Interpolate(values, light, v) - light.front()) /
         (light.back() - light.front());
}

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
    if (s.HasShape()) {
      Require(s.shape.nx >= 2 && s.shape.ny >= 2 &&
                  s.shape.points.size() ==
                      static_cast<std::size_t>(s.shape.nx) * s.shape.ny,
              w, "shape needs nx x ny >= 2 x 2 points");
      for (const Eigen::Vector3d& p : s.shape.points)
        Require(p.allFinite(), w, "shape has a non-finite point");
    }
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
  response.Check(where);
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

Eigen::Vector3d ScreenShape::At(double fx, double fy, Eigen::Vector3d* d_fx,
                                Eigen::Vector3d* d_fy) const {
  MESO_CHECK(nx >= 2 && ny >= 2 &&
             points.size() == static_cast<std::size_t>(nx) * ny);
  const double gx = fx * (nx - 1), gy = fy * (ny - 1);
  const int i = std::clamp(static_cast<int>(std::floor(gx)), 0, nx - 2);
  const int j = std::clamp(static_cast<int>(std::floor(gy)), 0, ny - 2);
  const double u = gx - i, v = gy - j;
  const Eigen::Vector3d& p00 = points[j * nx + i];
  const Eigen::Vector3d& p10 = points[j * nx + i + 1];
  const Eigen::Vector3d& p01 = points[(j + 1) * nx + i];
  const Eigen::Vector3d& p11 = points[(j + 1) * nx + i + 1];
  if (d_fx) *d_fx = ((1 - v) * (p10 - p00) + v * (p11 - p01)) * (nx - 1);
  if (d_fy) *d_fy = ((1 - u) * (p01 - p00) + u * (p11 - p10)) * (ny - 1);
  return (1 - u) * (1 - v) * p00 + u * (1 - v) * p10 + (1 - u) * v * p01 +
         u * v * p11;
}

std::optional<Eigen::Vector2d> Screen::Trace(const Eigen::Vector3d& origin,
                                             const Eigen::Vector3d& dir,
                                             double* t) const {
  const Eigen::Isometry3d screen_from_camera = camera_from_screen.inverse();
  const Eigen::Vector3d o = screen_from_camera * origin;
  const Eigen::Vector3d d = screen_from_camera.linear() * dir;
  double sx = 0, sy = 0, distance = 0;
  if (!HasShape()) {
    if (!HitScreenFrame<double>(o, d, pixel_pitch_mm.x(), pixel_pitch_mm.y(),
                                width_px, height_px, &sx, &sy, &distance))
      return std::nullopt;
    if (t) *t = distance;
    return Eigen::Vector2d(sx, sy);
  }
  // Start where the ray meets the plane z = 0 (nodes of a shaped screen lie
  // near it), then Gauss-Newton on the part of P(f) - o across the ray.
  if (std::abs(d.z()) < 1e-12) return std::nullopt;
  const Eigen::Vector3d u = d.normalized();
  const Eigen::Vector3d start = o - o.z() / d.z() * d;
  Eigen::Vector2d f(start.x() / (width_px * pixel_pitch_mm.x()),
                    start.y() / (height_px * pixel_pitch_mm.y()));
  Eigen::Vector3d p, d_fx, d_fy;
  bool converged = false;
  for (int iteration = 0; iteration < 20; ++iteration) {
    p = shape.At(f.x(), f.y(), &d_fx, &d_fy);
    const Eigen::Vector3d q = p - o;
    const Eigen::Vector3d r = q - q.dot(u) * u;
    Eigen::Matrix<double, 3, 2> j;
    j.col(0) = d_fx - d_fx.dot(u) * u;
    j.col(1) = d_fy - d_fy.dot(u) * u;
    const Eigen::Vector2d step =
        (j.transpose() * j).ldlt().solve(-j.transpose() * r);
    if (!step.allFinite()) return std::nullopt;
    f += step;
    if (step.norm() < 1e-12) {
      converged = true;
      break;
    }
  }
  p = shape.At(f.x(), f.y(), &d_fx, &d_fy);
  const double along = (p - o).dot(u);
  if (!converged && ((p - o) - along * u).norm() > 1e-6) return std::nullopt;
  // The lit side: light leaves toward -(d_fx x d_fy), so the ray moves along
  // it; and the hit lies ahead of the origin, inside the screen.
  if (along <= 0 || u.dot(d_fx.cross(d_fy)) <= 0) return std::nullopt;
  sx = f.x() * width_px;
  sy = f.y() * height_px;
  if (!(sx >= 0 && sy >= 0 && sx < width_px && sy < height_px))
    return std::nullopt;
  if (t) *t = along / d.norm();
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
  const json j = ReadJsonFile(path);
  Setup setup;
  try {
    Require(j.is_object(), where, "top level must be an object");
    Require(j.value("units", "mm") == "mm", where, "units must be \"mm\"");
    Require(j.contains("camera"), where, "missing 'camera'");
    const json& c = j["camera"];
    setup.camera.width = Size(c.at("width"), where, "camera width");
    setup.camera.height = Size(c.at("height"), where, "camera height");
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
      screen.width_px = Size(s.at("width_px"), where, w + " width_px");
      screen.height_px = Size(s.at("height_px"), where, w + " height_px");
      const json& p = s.at("pixel_pitch_mm");
      Require(p.is_array() && p.size() == 2, where,
              w + " pixel_pitch_mm must be [px, py]");
      screen.pixel_pitch_mm = {Number(p[0], where, w + " pitch"),
                               Number(p[1], where, w + " pitch")};
      screen.camera_from_screen.matrix() = Matrix<4, 4>(
          s.at("camera_from_screen"), where, w + " camera_from_screen");
      if (s.contains("shape")) {
        const json& sh = s["shape"];
        screen.shape.nx = Size(sh.at("nx"), where, w + " shape nx");
        screen.shape.ny = Size(sh.at("ny"), where, w + " shape ny");
        const json& pts = sh.at("points_mm");
        Require(pts.is_array() && screen.shape.nx >= 2 &&
                    screen.shape.ny >= 2 &&
                    pts.size() == static_cast<std::size_t>(screen.shape.nx) *
                                      screen.shape.ny,
                where,
                w + " shape: points_mm must hold nx x ny points (nx, ny >= 2)");
        for (const json& p : pts)
          screen.shape.points.push_back(Vector3(p, where, w + " shape point"));
      }
      setup.screens.push_back(screen);
    }
    if (j.contains("display_response")) {
      const json& r = j["display_response"];
      for (const char* key : {"values", "light"}) {
        const json& column = r.at(key);
        Require(column.is_array(), where,
                std::string("display_response ") + key + " must be a list");
        for (const json& v : column)
          (key[0] == 'v' ? setup.response.values : setup.response.light)
              .push_back(
                  Number(v, where, std::string("display_response ") + key));
      }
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

void WriteSetup(const fs::path& path, const Setup& setup,
                const TiltReport* report) {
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
    if (s.HasShape()) {
      js["shape"]["nx"] = s.shape.nx;
      js["shape"]["ny"] = s.shape.ny;
      json pts = json::array();
      for (const Eigen::Vector3d& p : s.shape.points)
        pts.push_back({p.x(), p.y(), p.z()});
      js["shape"]["points_mm"] = pts;
    }
    j["screens"].push_back(js);
  }
  if (!setup.response.empty()) {
    j["display_response"]["values"] = setup.response.values;
    j["display_response"]["light"] = setup.response.light;
  }
  j["sample"]["point"] = {setup.sample.point.x(), setup.sample.point.y(),
                          setup.sample.point.z()};
  j["sample"]["normal"] = {setup.sample.normal.x(), setup.sample.normal.y(),
                           setup.sample.normal.z()};
  if (report) {
    json points = json::array();
    for (const TiltAtPoint& at : report->points) {
      json jp;
      jp["where"] = at.where;
      jp["point_mm"] = {at.point_in_camera.x(), at.point_in_camera.y(),
                        at.point_in_camera.z()};
      jp["base_plane_margin_deg"] = at.base_margin_deg;
      for (const TiltRegion& r : at.screens)
        jp["screens"].push_back({{"screen", r.screen},
                                 {"tilt_x_deg", {r.min.x(), r.max.x()}},
                                 {"tilt_y_deg", {r.min.y(), r.max.y()}},
                                 {"base_plane_margin_deg", r.base_margin_deg}});
      points.push_back(jp);
    }
    j["report"]["measurable_tilts"] = points;
    j["report"]["warnings"] = report->warnings;
  }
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
