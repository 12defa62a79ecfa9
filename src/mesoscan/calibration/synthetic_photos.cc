#include "mesoscan/calibration/synthetic_photos.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "mesoscan/calibration/reflection.h"
#include "mesoscan/geometry/camera_cv.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace {

// Levels of the scene's materials, 8-bit.
constexpr double kPaperBlack = 30, kPaperWhite = 230;  // lit target
constexpr double kRoom = 40;        // what mirrors reflect off the screen
constexpr double kCloth = 8;        // dark background under the ball
constexpr double kBackground = 90;  // wall behind the mirror
constexpr double kMirror = 0.9;     // reflectance of silver / chrome

// Where a ray meets the plane z = 0 of a frame, in that frame.
std::optional<Eigen::Vector3d> HitFramePlane(
    const Eigen::Isometry3d& frame_from_camera, const Eigen::Vector3d& origin,
    const Eigen::Vector3d& dir, double z = 0) {
  const Eigen::Vector3d o = frame_from_camera * origin;
  const Eigen::Vector3d d = frame_from_camera.linear() * dir;
  if (std::abs(d.z()) < 1e-12) return std::nullopt;
  const double t = (z - o.z()) / d.z();
  if (t <= 0) return std::nullopt;
  return o + t * d;
}

}  // namespace

void PhotoRenderOptions::Check() const {
  Require(supersample >= 1 && supersample <= 8, "photo render",
          "supersample must be in [1, 8]");
  Require(noise_sigma >= 0 && blur_sigma >= 0, "photo render",
          "noise and blur must be >= 0");
}

std::optional<double> ScreenImage::Trace(const Eigen::Vector3d& origin,
                                         const Eigen::Vector3d& dir) const {
  const std::optional<Eigen::Vector2d> p = screen.Trace(origin, dir);
  if (!p) return std::nullopt;
  return (*pixels)(static_cast<int>(p->x()), static_cast<int>(p->y()));
}

namespace {

// Unit camera rays of the n x n sub-samples of pixels [x0, x1) of row y, in
// pixel order.
void SubsampleRays(const cv::Mat& k, const cv::Mat& dist, long y, int x0,
                   int x1, int n, std::vector<Eigen::Vector3d>* rays) {
  std::vector<cv::Point2d> in, out;
  for (int x = x0; x < x1; ++x)
    for (int sy = 0; sy < n; ++sy)
      for (int sx = 0; sx < n; ++sx)
        in.emplace_back(x - 0.5 + (sx + 0.5) / n, y - 0.5 + (sy + 0.5) / n);
  rays->clear();
  if (in.empty()) return;
  cv::undistortPoints(in, out, k, dist);
  for (const cv::Point2d& u : out)
    rays->push_back(Eigen::Vector3d(u.x, u.y, 1).normalized());
}

// A photo from its shade (8-bit levels, CV_64F): defocused, seeded noise,
// rounded and clamped.
Plane<uint8_t> ToPhoto(cv::Mat shade, const PhotoRenderOptions& o,
                       uint64_t seed) {
  if (o.blur_sigma > 0)
    cv::GaussianBlur(shade, shade, cv::Size(0, 0), o.blur_sigma);
  Plane<uint8_t> image(shade.cols, shade.rows);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, o.noise_sigma);
  for (int y = 0; y < shade.rows; ++y)
    for (int x = 0; x < shade.cols; ++x) {
      const double v =
          shade.at<double>(y, x) + (o.noise_sigma > 0 ? noise(rng) : 0);
      image(x, y) = static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  return image;
}

}  // namespace

Plane<uint8_t> RenderPhoto(
    const Camera& camera,
    const std::function<double(const Eigen::Vector3d&)>& radiance,
    const PhotoRenderOptions& o) {
  o.Check();
  const int n = o.supersample;
  const cv::Mat k = CvCameraMatrix(camera), dist = CvDistortion(camera);
  cv::Mat shade(camera.height, camera.width, CV_64F);
  ParallelFor(0, camera.height, [&](long y0, long y1) {
    std::vector<Eigen::Vector3d> rays;
    for (long y = y0; y < y1; ++y) {
      SubsampleRays(k, dist, y, 0, camera.width, n, &rays);
      for (int x = 0; x < camera.width; ++x) {
        double sum = 0;
        for (int s = 0; s < n * n; ++s) sum += radiance(rays[x * n * n + s]);
        shade.at<double>(static_cast<int>(y), x) = sum / (n * n);
      }
    }
  });
  return ToPhoto(shade, o, o.seed);
}

Plane<uint8_t> RenderTarget(const Camera& camera,
                            const Eigen::Isometry3d& camera_from_target,
                            const TargetOptions& target,
                            const PhotoRenderOptions& o) {
  const auto reflectance = TargetReflectance(target);
  const Eigen::Isometry3d target_from_camera = camera_from_target.inverse();
  return RenderPhoto(
      camera,
      [&](const Eigen::Vector3d& ray) {
        const auto p =
            HitFramePlane(target_from_camera, Eigen::Vector3d::Zero(), ray);
        const double r = p ? reflectance(p->x(), p->y()) : 1.0;
        return kPaperBlack + (kPaperWhite - kPaperBlack) * r;
      },
      o);
}

std::optional<Eigen::Vector2d> MirrorScene::MirrorPoint(
    const Eigen::Vector3d& ray) const {
  const auto p =
      HitFramePlane(camera_from_mirror.inverse(), Eigen::Vector3d::Zero(), ray);
  if (!p || p->x() < 0 || p->y() < 0 || p->x() > mirror_size_mm.x() ||
      p->y() > mirror_size_mm.y())
    return std::nullopt;
  return p->head<2>();
}

Eigen::AlignedBox2d MirrorScene::Sheet() const {
  if (!target) return Eigen::AlignedBox2d();  // empty
  const Eigen::AlignedBox2d sheet = TargetSheet(*target);
  return {sheet.min() + target_origin_mm, sheet.max() + target_origin_mm};
}

Plane<uint8_t> RenderMirrorPhoto(const Camera& camera, const MirrorScene& scene,
                                 const PhotoRenderOptions& o) {
  MESO_CHECK(scene.screen.pixels != nullptr);
  const std::function<double(double, double)> reflectance =
      scene.target ? TargetReflectance(*scene.target) : nullptr;
  const Eigen::AlignedBox2d sheet = scene.Sheet();
  const Eigen::Isometry3d mirror_from_camera =
      scene.camera_from_mirror.inverse();
  const Eigen::Vector3d normal = scene.camera_from_mirror.linear().col(2);
  return RenderPhoto(
      camera,
      [&](const Eigen::Vector3d& ray) {
        const std::optional<Eigen::Vector2d> p = scene.MirrorPoint(ray);
        if (!p) return kBackground;
        if (sheet.contains(*p)) {
          const double r = reflectance(p->x() - scene.target_origin_mm.x(),
                                       p->y() - scene.target_origin_mm.y());
          return kPaperBlack + (kPaperWhite - kPaperBlack) * r;
        }
        const auto q =
            HitFramePlane(mirror_from_camera, Eigen::Vector3d::Zero(), ray,
                          scene.mirror_offset_mm);
        if (!q) return kBackground;
        const Eigen::Vector3d hit = scene.camera_from_mirror * *q;
        const std::optional<double> level =
            scene.screen.Trace(hit, Reflect(ray, normal));
        return kMirror * (level ? *level : kRoom);
      },
      o);
}

namespace {

// A mirror centred at `centre` whose normal bisects the directions to the
// camera and to `aim`, then tilted by (tilt_x, tilt_y) radians.
Eigen::Isometry3d AimMirror(const Eigen::Vector3d& centre,
                            const Eigen::Vector3d& aim,
                            const Eigen::Vector2d& size, double tilt_x,
                            double tilt_y) {
  const Eigen::Vector3d toward =
      ((-centre).normalized() + (aim - centre).normalized()).normalized();
  const Eigen::Vector3d z =
      Eigen::AngleAxisd(tilt_x, Eigen::Vector3d::UnitX()) *
      (Eigen::AngleAxisd(tilt_y, Eigen::Vector3d::UnitY()) * -toward);
  const Eigen::Vector3d x = (Eigen::Vector3d::UnitX() - z.x() * z).normalized();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = z.cross(x);
  pose.linear().col(2) = z;
  pose.translation() =
      centre - pose.linear() * Eigen::Vector3d(size.x() / 2, size.y() / 2, 0);
  return pose;
}

bool InImage(const Camera& camera, const Eigen::Vector2d& p) {
  return p.x() >= 0 && p.y() >= 0 && p.x() <= camera.width - 1 &&
         p.y() <= camera.height - 1;
}

}  // namespace

MirrorRig MakeMirrorRig(int poses, bool mirror_target, int camera_scale) {
  MESO_CHECK(camera_scale >= 1);
  MESO_CHECK(poses >= 1 && poses <= 6);
  MirrorRig rig;
  Camera& c = rig.camera;
  c.width = 640 * camera_scale;
  c.height = 480 * camera_scale;
  c.K << 600 * camera_scale, 0, 321 * camera_scale, 0, 601 * camera_scale,
      238 * camera_scale, 0, 0, 1;
  c.distortion = {-0.05, 0.01, 0, 0, 0};
  Screen& s = rig.screen;
  s.name = "left";
  s.width_px = 1920;
  s.height_px = 1080;
  s.pixel_pitch_mm = {0.2745, 0.2745};
  Eigen::Matrix3d facing;
  facing << -1, 0, 0, 0, 1, 0, 0, 0, -1;
  s.camera_from_screen.linear() =
      (Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitX()))
          .toRotationMatrix() *
      facing;
  s.camera_from_screen.translation() = Eigen::Vector3d(567, -148, -12);
  rig.board = MakeScreenBoard(s);
  rig.screen_image = DrawScreenBoard(s, rig.board);
  const Eigen::Vector3d aim = s.PointInCamera(960, 540);
  const double tilts[][2] = {{0, 0},       {0.10, -0.06},  {-0.08, 0.09},
                             {0.06, 0.11}, {-0.11, -0.07}, {0.03, -0.12}};
  for (int i = 0; i < poses; ++i) {
    MirrorScene m;
    m.mirror_size_mm = {250, 180};
    m.camera_from_mirror =
        AimMirror(Eigen::Vector3d(60 + 5 * i, -4 * i, 300 + 6 * i), aim,
                  m.mirror_size_mm, tilts[i][0], tilts[i][1]);
    if (mirror_target) m.target = DefaultMirrorTarget();
    m.target_origin_mm = {20, 120};
    m.screen.screen = s;
    rig.scenes.push_back(m);
  }
  for (MirrorScene& m : rig.scenes) m.screen.pixels = &rig.screen_image;
  return rig;
}

std::vector<MirrorObservation> SimulateMirrorObservations(const MirrorRig& rig,
                                                          double noise_px,
                                                          uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, noise_px);
  auto noisy = [&](const Eigen::Vector2d& p) {
    return noise_px > 0
               ? Eigen::Vector2d(p.x() + noise(rng), p.y() + noise(rng))
               : p;
  };
  const std::vector<Eigen::Vector3d> screen_pts =
      ScreenBoardPoints(rig.screen, rig.board);
  std::vector<MirrorObservation> out;
  for (const MirrorScene& m : rig.scenes) {
    MirrorObservation o;
    const Eigen::AlignedBox2d sheet = m.Sheet();
    if (m.target) {
      o.mirror.emplace();
      const std::vector<Eigen::Vector3d> pts = TargetPoints(*m.target);
      for (std::size_t k = 0; k < pts.size(); ++k) {
        const Eigen::Vector3d p =
            pts[k] +
            Eigen::Vector3d(m.target_origin_mm.x(), m.target_origin_mm.y(), 0);
        const Eigen::Vector2d px = rig.camera.Project(m.camera_from_mirror * p);
        if (!InImage(rig.camera, px)) continue;
        o.mirror->image.push_back(noisy(px));
        o.mirror->index.push_back(static_cast<int>(k));
      }
    }
    const Eigen::Affine3d h =
        ReflectionAcrossFramePlane(m.camera_from_mirror, m.mirror_offset_mm);
    for (std::size_t k = 0; k < screen_pts.size(); ++k) {
      const Eigen::Vector3d v =
          h * (rig.screen.camera_from_screen * screen_pts[k]);
      const std::optional<Eigen::Vector2d> hit = m.MirrorPoint(v.normalized());
      if (!hit || sheet.contains(*hit)) continue;
      const Eigen::Vector2d px = rig.camera.Project(v);
      if (!InImage(rig.camera, px)) continue;
      o.screen.image.push_back(noisy(px));
      o.screen.index.push_back(static_cast<int>(k));
    }
    out.push_back(o);
  }
  return out;
}

std::vector<Plane<uint8_t>> RenderBallPhotos(
    const Camera& camera, const BallScene& scene,
    const std::vector<Plane<uint8_t>>& screen_images,
    const PhotoRenderOptions& o) {
  o.Check();
  const int n = o.supersample;
  // The ball's image, generously: centre +- 1.5 apparent radii + 4 px.
  const Eigen::Vector2d c = camera.Project(scene.centre_in_camera);
  const double r_px =
      1.5 * camera.K(0, 0) * scene.radius_mm / scene.centre_in_camera.norm() +
      4;
  const int x0 = std::max(0, static_cast<int>(c.x() - r_px)),
            x1 = std::min(camera.width, static_cast<int>(c.x() + r_px) + 1),
            y0 = std::max(0, static_cast<int>(c.y() - r_px)),
            y1 = std::min(camera.height, static_cast<int>(c.y() + r_px) + 1);
  // Per sub-sample: the screen pixel seen (index), or -1 room, -2 cloth.
  const int bw = std::max(0, x1 - x0), bh = std::max(0, y1 - y0);
  std::vector<long> hits(static_cast<std::size_t>(bw) * bh * n * n, -2);
  const cv::Mat k = CvCameraMatrix(camera), dist = CvDistortion(camera);
  ParallelFor(y0, y1, [&](long ya, long yb) {
    std::vector<Eigen::Vector3d> rays;
    for (long y = ya; y < yb; ++y) {
      SubsampleRays(k, dist, y, x0, x1, n, &rays);
      for (std::size_t i = 0; i < rays.size(); ++i) {
        const Eigen::Vector3d& ray = rays[i];
        long& hit = hits[(y - y0) * static_cast<std::size_t>(bw) * n * n + i];
        const std::optional<double> t =
            RaySphere(Eigen::Vector3d::Zero(), ray, scene.centre_in_camera,
                      scene.radius_mm);
        if (!t) continue;
        hit = -1;
        const Eigen::Vector3d p = *t * ray;
        const std::optional<Eigen::Vector2d> q = scene.screen.Trace(
            p, Reflect(ray, (p - scene.centre_in_camera).normalized()));
        if (q)
          hit = static_cast<long>(q->y()) * scene.screen.width_px +
                static_cast<long>(q->x());
      }
    }
  });
  std::vector<Plane<uint8_t>> photos;
  for (std::size_t image = 0; image < screen_images.size(); ++image) {
    const Plane<uint8_t>& screen = screen_images[image];
    MESO_CHECK(screen.width() == scene.screen.width_px &&
               screen.height() == scene.screen.height_px);
    cv::Mat shade(camera.height, camera.width, CV_64F, cv::Scalar(kCloth));
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        double sum = 0;
        const long* h =
            &hits[((y - y0) * static_cast<std::size_t>(bw) + (x - x0)) * n * n];
        for (int s = 0; s < n * n; ++s)
          sum += h[s] == -2   ? kCloth
                 : h[s] == -1 ? kMirror * kRoom
                              : kMirror * screen.data()[h[s]];
        shade.at<double>(y, x) = sum / (n * n);
      }
    Plane<uint8_t> photo = ToPhoto(shade, o, o.seed + 7919 * image);
    photos.push_back(std::move(photo));
  }
  return photos;
}

}  // namespace mesoscan
