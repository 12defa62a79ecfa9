#include "mesoscan/calibration/ball_calibration.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "mesoscan/calibration/cv_helpers.h"
#include "mesoscan/calibration/reflection.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

double Bilinear(const cv::Mat& m, double x, double y) {
  const int ix = std::clamp(static_cast<int>(std::floor(x)), 0, m.cols - 2),
            iy = std::clamp(static_cast<int>(std::floor(y)), 0, m.rows - 2);
  const double fx = x - ix, fy = y - iy;
  return (1 - fy) *
             ((1 - fx) * m.at<float>(iy, ix) + fx * m.at<float>(iy, ix + 1)) +
         fy * ((1 - fx) * m.at<float>(iy + 1, ix) +
               fx * m.at<float>(iy + 1, ix + 1));
}

// Canny edges moved to the gradient maximum along the gradient (parabola
// through three samples).
std::vector<Eigen::Vector2d> SubPixelEdges(const cv::Mat& gray) {
  cv::Mat blurred, edges, gx, gy, mag;
  cv::GaussianBlur(gray, blurred, cv::Size(0, 0), 1.0);
  cv::Mat unused;
  const double otsu = cv::threshold(blurred, unused, 0, 255,
                                    cv::THRESH_BINARY | cv::THRESH_OTSU);
  cv::Canny(blurred, edges, 0.25 * otsu, 0.5 * otsu);
  cv::Sobel(blurred, gx, CV_32F, 1, 0);
  cv::Sobel(blurred, gy, CV_32F, 0, 1);
  cv::magnitude(gx, gy, mag);
  std::vector<Eigen::Vector2d> points;
  for (int y = 2; y < gray.rows - 2; ++y)
    for (int x = 2; x < gray.cols - 2; ++x) {
      if (!edges.at<uint8_t>(y, x)) continue;
      Eigen::Vector2d g(gx.at<float>(y, x), gy.at<float>(y, x));
      if (g.norm() < 1e-6) continue;
      g.normalize();
      const double a = Bilinear(mag, x - g.x(), y - g.y()),
                   b = mag.at<float>(y, x),
                   c = Bilinear(mag, x + g.x(), y + g.y());
      const double denom = a - 2 * b + c;
      const double t = std::abs(denom) > 1e-9
                           ? std::clamp(0.5 * (a - c) / denom, -0.5, 0.5)
                           : 0.0;
      points.emplace_back(x + t * g.x(), y + t * g.y());
    }
  return points;
}

// p in units of the ellipse (centre, semi-axes, angle): 1 on the outline.
double NormalizedRadius(const Eigen::Vector2d& centre,
                        const Eigen::Vector2d& semi_axes, double angle_deg,
                        const Eigen::Vector2d& p) {
  const double angle = angle_deg * M_PI / 180;
  const Eigen::Vector2d d = p - centre;
  const double u = std::cos(angle) * d.x() + std::sin(angle) * d.y(),
               v = -std::sin(angle) * d.x() + std::cos(angle) * d.y();
  return std::sqrt((u * u) / (semi_axes.x() * semi_axes.x()) +
                   (v * v) / (semi_axes.y() * semi_axes.y()));
}

// Distance of p from an ellipse, in pixels (approximately).
double EllipseDistance(const cv::RotatedRect& e, const Eigen::Vector2d& p) {
  const Eigen::Vector2d semi_axes(e.size.width / 2, e.size.height / 2);
  return std::abs(NormalizedRadius(Eigen::Vector2d(e.center.x, e.center.y),
                                   semi_axes, e.angle, p) -
                  1) *
         std::sqrt(semi_axes.x() * semi_axes.y());
}

// The cone axis and cos(half-angle) of unit rays on a circle.
void FitCone(const std::vector<Eigen::Vector3d>& rays, Eigen::Vector3d* axis,
             double* cosine) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& r : rays) mean += r / rays.size();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& r : rays) cov += (r - mean) * (r - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  *axis = es.eigenvectors().col(0);
  if (axis->z() < 0) *axis = -*axis;
  *cosine = axis->dot(mean);
}

struct Ray {
  Eigen::Vector3d origin;       // on the ball, camera frame
  Eigen::Vector3d direction;    // reflected, unit
  Eigen::Vector3d x_in_screen;  // decoded screen point, mm
};

// Distance of the screen point from its ray, mm.
double RayDistance(const Eigen::Isometry3d& camera_from_screen, const Ray& r) {
  const Eigen::Vector3d x = camera_from_screen * r.x_in_screen;
  return (x - r.origin).cross(r.direction).norm();
}

// Each screen point X = sx a1 + sy a2 + t lies on its ray: the components
// perpendicular to the ray vanish, linear in (a1, a2, t).
Eigen::Isometry3d LinearScreenPose(const std::vector<Ray>& rays) {
  Eigen::MatrixXd a(3 * rays.size(), 9);
  Eigen::VectorXd b(3 * rays.size());
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() -
                              rays[k].direction * rays[k].direction.transpose();
    a.block<3, 3>(3 * k, 0) = rays[k].x_in_screen.x() * p;
    a.block<3, 3>(3 * k, 3) = rays[k].x_in_screen.y() * p;
    a.block<3, 3>(3 * k, 6) = p;
    b.segment<3>(3 * k) = p * rays[k].origin;
  }
  const Eigen::VectorXd s = a.colPivHouseholderQr().solve(b);
  Eigen::Matrix3d r;
  r.col(0) = s.segment<3>(0).normalized();
  r.col(1) = s.segment<3>(3).normalized();
  r.col(2) = r.col(0).cross(r.col(1));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = NearestRotation(r);
  pose.translation() = s.segment<3>(6);
  return pose;
}

}  // namespace

void BallFitOptions::Check() const {
  Require(ransac_iterations >= 10 && inlier_px > 0 && min_radius_px > 0,
          "ball fit",
          "iterations, inlier distance and radius must be positive");
}

void BallCalibrationOptions::Check() const {
  Require(radius_mm > 0 && std::isfinite(radius_mm), "--radius-mm",
          "the ball's radius must be positive");
  Require(max_rays_per_ball >= 10 && outline_margin_px >= 0, "ball calibration",
          "max rays must be >= 10, the margin >= 0");
  fit.Check();
  code.Check();
  solver.Check();
}

BallFit FindBall(const Camera& camera, const Plane<uint8_t>& photo,
                 double radius_mm, const BallFitOptions& o,
                 const std::string& where) {
  o.Check();
  const std::vector<Eigen::Vector2d> edges = SubPixelEdges(CvView(photo));
  Require(edges.size() >= 20, where,
          "no ball outline found (no edges): put the ball on a dark cloth, in "
          "focus, fully in view");
  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<std::size_t> pick(0, edges.size() - 1);
  cv::RotatedRect best;
  int best_inliers = 0;
  std::vector<cv::Point2f> sample(5);
  for (int it = 0; it < o.ransac_iterations; ++it) {
    for (auto& s : sample) {
      const Eigen::Vector2d& p = edges[pick(rng)];
      s = cv::Point2f(static_cast<float>(p.x()), static_cast<float>(p.y()));
    }
    cv::RotatedRect e;
    try {
      e = cv::fitEllipse(sample);
    } catch (const cv::Exception&) {
      continue;
    }
    const double a = e.size.width / 2, b = e.size.height / 2;
    if (!(a >= o.min_radius_px && b >= o.min_radius_px) ||
        std::max(a, b) > 2 * std::min(a, b) ||
        std::max(a, b) > std::max(camera.width, camera.height))
      continue;
    int inliers = 0;
    for (const auto& p : edges) inliers += EllipseDistance(e, p) < o.inlier_px;
    if (inliers > best_inliers) {
      best_inliers = inliers;
      best = e;
    }
  }
  // An outline is mostly present: a third of its perimeter at least.
  const double perimeter = M_PI * (best.size.width + best.size.height) / 2;
  Require(best_inliers >= 20 && best_inliers > perimeter / 3, where,
          "no ball outline found: put the ball on a dark cloth, in focus, "
          "fully in view, at least " +
              std::to_string(static_cast<int>(2 * o.min_radius_px)) +
              " pixels across");
  std::vector<cv::Point2f> in;
  std::vector<Eigen::Vector3d> rays;
  for (const auto& p : edges)
    if (EllipseDistance(best, p) < o.inlier_px) {
      in.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
      rays.push_back(camera.PixelRay(p.x(), p.y()));
    }
  const cv::RotatedRect e = cv::fitEllipse(in);
  BallFit fit;
  fit.centre_px = {e.center.x, e.center.y};
  fit.axes_px = {e.size.width / 2, e.size.height / 2};
  fit.angle_deg = e.angle;
  fit.edge_points = static_cast<int>(edges.size());
  fit.inliers = static_cast<int>(in.size());
  Eigen::Vector3d axis;
  double cosine = 0;
  FitCone(rays, &axis, &cosine);
  const double sine = std::sqrt(std::max(1e-12, 1 - cosine * cosine));
  fit.centre_in_camera = axis * (radius_mm / sine);
  return fit;
}

BallCalibration CalibrateScreenWithBall(const Camera& camera,
                                        const Screen& screen,
                                        const std::vector<BallCapture>& places,
                                        const BallCalibrationOptions& o) {
  o.Check();
  Require(!places.empty(), "ball calibration", "no ball photos given");
  const std::size_t expected =
      2 * (ScreenCodeBits(screen.width_px) + ScreenCodeBits(screen.height_px));
  BallCalibration result;
  std::vector<Ray> rays;
  std::vector<std::size_t> place_of;
  for (std::size_t p = 0; p < places.size(); ++p) {
    const BallCapture& place = places[p];
    Require(place.photos.size() == expected, place.name,
            "expected " + std::to_string(expected) +
                " photos of the screen code (mesoscan calibrate "
                "screen-pattern --code), got " +
                std::to_string(place.photos.size()));
    for (const Plane<uint8_t>& photo : place.photos)
      RequireCameraSize(camera, photo.width(), photo.height(), place.name);
    // The ball lit by the whole screen: the brighter of the first pattern
    // and its complement.
    Plane<uint8_t> lit(camera.width, camera.height);
    for (std::size_t i = 0; i < lit.size(); ++i)
      lit.data()[i] =
          std::max(place.photos[0].data()[i], place.photos[1].data()[i]);
    BallPlaceResult r;
    r.name = place.name;
    r.fit = FindBall(camera, lit, o.radius_mm, o.fit, place.name);
    const ScreenPositionMap map =
        DecodeScreenCode(place.photos, screen, o.code);
    // Pixels well inside the outline that decode.
    std::vector<Ray> here;
    // The outline shrunk by the margin, in units of the ellipse.
    const double inside = 1 - o.outline_margin_px / std::min(r.fit.axes_px.x(),
                                                             r.fit.axes_px.y());
    for (int y = 0; y < camera.height; ++y)
      for (int x = 0; x < camera.width; ++x) {
        const float sx = map.sx(x, y), sy = map.sy(x, y);
        if (!std::isfinite(sx) ||
            NormalizedRadius(r.fit.centre_px, r.fit.axes_px, r.fit.angle_deg,
                             Eigen::Vector2d(x, y)) > inside)
          continue;
        const Eigen::Vector3d d = camera.PixelRay(x, y);
        const std::optional<double> t = RaySphere(
            Eigen::Vector3d::Zero(), d, r.fit.centre_in_camera, o.radius_mm);
        if (!t) continue;
        const Eigen::Vector3d point = *t * d;
        const Eigen::Vector3d n =
            (point - r.fit.centre_in_camera) / o.radius_mm;
        here.push_back({point, Reflect(d, n).normalized(),
                        Eigen::Vector3d(sx * screen.pixel_pitch_mm.x(),
                                        sy * screen.pixel_pitch_mm.y(), 0)});
      }
    Require(here.size() >= 50, place.name,
            "only " + std::to_string(here.size()) +
                " ball pixels see the screen code: turn the screen's "
                "brightness up, avoid saturation, and place the ball where it "
                "reflects the screen");
    const std::size_t stride =
        (here.size() + o.max_rays_per_ball - 1) / o.max_rays_per_ball;
    for (std::size_t k = 0; k < here.size(); k += stride) {
      rays.push_back(here[k]);
      place_of.push_back(p);
    }
    result.places.push_back(r);
  }
  Eigen::Isometry3d start = LinearScreenPose(rays);
  auto refine = [&](const Eigen::Isometry3d& from,
                    const std::vector<char>& use) {
    Eigen::VectorXd params = Eigen::VectorXd::Zero(6);
    SolveLeastSquares(
        [&](const Eigen::VectorXd& q, Eigen::VectorXd* out) {
          const Eigen::Isometry3d pose = PerturbPose(from, q.data());
          out->resize(static_cast<long>(rays.size()));
          for (std::size_t k = 0; k < rays.size(); ++k)
            (*out)[k] = use[k] ? RayDistance(pose, rays[k]) : 0.0;
        },
        &params, o.solver);
    return PerturbPose(from, params.data());
  };
  std::vector<char> use(rays.size(), 1);
  Eigen::Isometry3d pose = refine(start, use);
  // One pass of outlier rejection (wrongly decoded bits, outline pixels).
  double sum = 0;
  for (const Ray& r : rays) sum += std::pow(RayDistance(pose, r), 2);
  const double rms = std::sqrt(sum / rays.size());
  for (std::size_t k = 0; k < rays.size(); ++k)
    use[k] = RayDistance(pose, rays[k]) < 3 * rms;
  pose = refine(pose, use);
  result.camera_from_screen = pose;
  std::vector<double> place_sum(places.size(), 0);
  std::vector<int> place_n(places.size(), 0);
  double all = 0, angles = 0;
  int used = 0;
  for (std::size_t k = 0; k < rays.size(); ++k) {
    if (!use[k]) continue;
    const double dist = RayDistance(pose, rays[k]);
    const double range = (pose * rays[k].x_in_screen - rays[k].origin).norm();
    all += dist * dist;
    angles += std::pow(std::asin(std::min(1.0, dist / range)) * 180 / M_PI, 2);
    place_sum[place_of[k]] += dist * dist;
    ++place_n[place_of[k]];
    ++used;
  }
  result.rms_mm = std::sqrt(all / std::max(1, used));
  result.rms_deg = std::sqrt(angles / std::max(1, used));
  for (std::size_t p = 0; p < places.size(); ++p) {
    result.places[p].rays = place_n[p];
    result.places[p].rms_mm = std::sqrt(place_sum[p] / std::max(1, place_n[p]));
  }
  return result;
}

}  // namespace mesoscan
