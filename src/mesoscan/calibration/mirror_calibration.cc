#include "mesoscan/calibration/mirror_calibration.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>

#include "mesoscan/calibration/cv_helpers.h"
#include "mesoscan/calibration/reflection.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace fs = std::filesystem;
namespace {

// x -> -x: the left-handed reflected board becomes a right-handed one.
const Eigen::Matrix3d kFlip = Eigen::Vector3d(-1, 1, 1).asDiagonal();

// A reflecting plane n.x = d (n unit, away from the camera).
struct MirrorPlane {
  Eigen::Vector3d n;
  double d = 0;
};

// What is being solved for: the screen pose and one mirror per photo.
struct Unknowns {
  Eigen::Isometry3d camera_from_screen = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Isometry3d> camera_from_mirror;  // mirror board mode
  std::vector<MirrorPlane> planes;                    // bare mirror mode
};

Eigen::Vector2d Residual(const Camera& camera, const Eigen::Vector3d& x,
                         const Eigen::Vector2d& detected) {
  if (x.z() <= 1e-6) return {1e3, 1e3};  // behind the camera
  return camera.Project(x) - detected;
}

// Tangent basis of a unit vector.
void Tangents(const Eigen::Vector3d& n, Eigen::Vector3d* e1,
              Eigen::Vector3d* e2) {
  *e1 = n.unitOrthogonal();
  *e2 = n.cross(*e1);
}

class Problem {
 public:
  Problem(const Camera& camera, const std::vector<Eigen::Vector3d>& screen_pts,
          const std::vector<Eigen::Vector3d>& mirror_pts,
          const std::vector<MirrorObservation>& obs,
          const MirrorCalibrationOptions& o)
      : camera_(camera),
        screen_pts_(screen_pts),
        mirror_pts_(mirror_pts),
        obs_(obs),
        options_(o) {}

  int PerPhoto() const { return options_.mirror_target ? 6 : 3; }

  // The unknowns after moving `base` by parameters p.
  Unknowns Apply(const Unknowns& base, const Eigen::VectorXd& p) const {
    Unknowns u = base;
    u.camera_from_screen = PerturbPose(base.camera_from_screen, p.data());
    for (std::size_t i = 0; i < obs_.size(); ++i) {
      const double* q = p.data() + 6 + PerPhoto() * i;
      if (options_.mirror_target) {
        u.camera_from_mirror[i] = PerturbPose(base.camera_from_mirror[i], q);
      } else {
        Eigen::Vector3d e1, e2;
        Tangents(base.planes[i].n, &e1, &e2);
        u.planes[i].n = (base.planes[i].n + q[0] * e1 + q[1] * e2).normalized();
        u.planes[i].d = base.planes[i].d + q[2];
      }
    }
    return u;
  }

  MirrorPlane PlaneOf(const Unknowns& u, std::size_t i) const {
    if (!options_.mirror_target) return u.planes[i];
    const Eigen::Isometry3d& m = u.camera_from_mirror[i];
    const Eigen::Vector3d n = m.linear().col(2);
    return {n, n.dot(m.translation()) + options_.mirror_offset_mm};
  }

  // Residuals of photos [first, last), pixels.
  void Residuals(const Unknowns& u, std::size_t first, std::size_t last,
                 std::vector<double>* r) const {
    for (std::size_t i = first; i < last; ++i) {
      const MirrorPlane plane = PlaneOf(u, i);
      const Eigen::Affine3d h = ReflectionAcrossPlane(plane.n, plane.d);
      const Eigen::Affine3d virtual_screen = h * u.camera_from_screen;
      const TargetDetection& s = obs_[i].screen;
      for (std::size_t k = 0; k < s.index.size(); ++k) {
        const Eigen::Vector2d e = Residual(
            camera_, virtual_screen * screen_pts_[s.index[k]], s.image[k]);
        r->push_back(e.x());
        r->push_back(e.y());
      }
      if (options_.mirror_target) {
        const TargetDetection& m = *obs_[i].mirror;
        for (std::size_t k = 0; k < m.index.size(); ++k) {
          const Eigen::Vector2d e = Residual(
              camera_, u.camera_from_mirror[i] * mirror_pts_[m.index[k]],
              m.image[k]);
          r->push_back(e.x());
          r->push_back(e.y());
        }
      }
    }
  }

  Unknowns Refine(const Unknowns& start, double* rms) const {
    Eigen::VectorXd p = Eigen::VectorXd::Zero(6 + PerPhoto() * obs_.size());
    std::vector<double> r;
    SolveLeastSquares(
        [&](const Eigen::VectorXd& q, Eigen::VectorXd* out) {
          r.clear();
          Residuals(Apply(start, q), 0, obs_.size(), &r);
          *out = Eigen::Map<const Eigen::VectorXd>(r.data(), r.size());
        },
        &p, options_.solver);
    const Unknowns u = Apply(start, p);
    r.clear();
    Residuals(u, 0, obs_.size(), &r);
    *rms = RmsOfPairs(r);
    return u;
  }

  double PhotoRms(const Unknowns& u, std::size_t i) const {
    std::vector<double> r;
    Residuals(u, i, i + 1, &r);
    return RmsOfPairs(r);
  }

 private:
  static double RmsOfPairs(const std::vector<double>& r) {
    double sum = 0;
    for (double v : r) sum += v * v;
    return std::sqrt(sum / std::max<std::size_t>(1, r.size() / 2));
  }

  const Camera& camera_;
  const std::vector<Eigen::Vector3d>& screen_pts_;
  const std::vector<Eigen::Vector3d>& mirror_pts_;
  const std::vector<MirrorObservation>& obs_;
  const MirrorCalibrationOptions& options_;
};

// The virtual (reflected) screen H T_CS of a photo, an improper transform,
// by PnP on the x-mirrored board.
Eigen::Affine3d VirtualScreen(const Camera& camera,
                              const std::vector<Eigen::Vector3d>& screen_pts,
                              const TargetDetection& detection) {
  std::vector<Eigen::Vector3d> flipped;
  for (const Eigen::Vector3d& p : screen_pts) flipped.push_back(kFlip * p);
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  ToCv(detection, flipped, &object, &image);
  const Eigen::Isometry3d a = SolvePnP(camera, object, image, nullptr);
  Eigen::Affine3d v = Eigen::Affine3d::Identity();
  v.linear() = a.linear() * kFlip;
  v.translation() = a.translation();
  return v;
}

Eigen::Isometry3d ProperPose(const Eigen::Affine3d& a) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = NearestRotation(a.linear());
  p.translation() = a.translation();
  return p;
}

Eigen::Isometry3d MeanPose(const std::vector<Eigen::Isometry3d>& poses) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const Eigen::Isometry3d& p : poses) {
    sum += p.linear();
    t += p.translation() / poses.size();
  }
  Eigen::Isometry3d mean = Eigen::Isometry3d::Identity();
  mean.linear() = NearestRotation(sum);
  mean.translation() = t;
  return mean;
}

// Bare mirror: the mirror planes and the screen from the virtual screens
// V_i = H_i T_CS alone. V_i V_j^-1 = H_i H_j rotates about n_i x n_j, so each
// n_i is perpendicular to the axes of its pairs; the plane offsets then
// follow linearly from requiring one real screen for all photos.
Unknowns BareMirrorStart(const std::vector<Eigen::Affine3d>& virtual_screens,
                         const std::vector<Eigen::Vector3d>& screen_pts,
                         const std::vector<fs::path>& names,
                         const MirrorCalibrationOptions& o) {
  const std::size_t m = virtual_screens.size();
  std::vector<std::vector<Eigen::Vector3d>> axes(m);
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j) {
      const Eigen::Matrix3d r =
          virtual_screens[i].linear() * virtual_screens[j].linear().transpose();
      const Eigen::AngleAxisd aa(NearestRotation(r));
      // Twice the angle between the mirrors; below 2 x 1 degree the axis is
      // noise.
      if (std::abs(aa.angle()) < 2 * M_PI / 180) continue;
      axes[i].push_back(aa.axis());
      axes[j].push_back(aa.axis());
    }
  Unknowns u;
  const double min_sigma =
      std::sin(o.min_tilt_spread_deg * M_PI / 180) / std::sqrt(2.0);
  for (std::size_t i = 0; i < m; ++i) {
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& axis : axes[i]) a += axis * axis.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(a);
    // Eigenvalues ascending: the normal is the null direction; the middle
    // one measures how different the axes are (sigma^2).
    const double spread = std::sqrt(std::max(0.0, es.eigenvalues()[1]));
    Require(axes[i].size() >= 2 && spread >= min_sigma, names[i].string(),
            "degenerate set of mirror poses: this mirror tilt is not "
            "different enough from the others about two axes; take photos "
            "with the mirror tilted up/down and left/right (or fix a board to "
            "the mirror)");
    Eigen::Vector3d n = es.eigenvectors().col(0);
    if (n.z() < 0) n = -n;
    u.planes.push_back({n, 0});
  }
  // Offsets: V_i q - 2 (n_i.V_i q - d_i) n_i is the same point for every i.
  const int unknowns = static_cast<int>(m);
  std::vector<Eigen::Vector3d> corners = {screen_pts.front(),
                                          screen_pts.back()};
  corners.push_back(screen_pts[screen_pts.size() / 2]);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(0, unknowns);
  Eigen::VectorXd b(0);
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j)
      for (const Eigen::Vector3d& q : corners) {
        const Eigen::Vector3d vi = virtual_screens[i] * q,
                              vj = virtual_screens[j] * q;
        const Eigen::Vector3d& ni = u.planes[i].n;
        const Eigen::Vector3d& nj = u.planes[j].n;
        const long row = a.rows();
        a.conservativeResize(row + 3, Eigen::NoChange);
        b.conservativeResize(row + 3);
        a.block(row, 0, 3, unknowns).setZero();
        a.block<3, 1>(row, i) = 2 * ni;
        a.block<3, 1>(row, j) = -2 * nj;
        b.segment<3>(row) = vj - vi + 2 * ni.dot(vi) * ni - 2 * nj.dot(vj) * nj;
      }
  const Eigen::VectorXd d = a.colPivHouseholderQr().solve(b);
  for (std::size_t i = 0; i < m; ++i) u.planes[i].d = d[i];
  std::vector<Eigen::Vector3d> real;
  for (const Eigen::Vector3d& q : screen_pts) {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < m; ++i)
      x += ReflectionAcrossPlane(u.planes[i].n, u.planes[i].d) *
           (virtual_screens[i] * q) / m;
    real.push_back(x);
  }
  u.camera_from_screen = FitRigidTransform(screen_pts, real);
  return u;
}

}  // namespace

void ScreenBoardOptions::Check() const {
  Require(columns >= 3 && rows >= 3, "screen board",
          "needs at least 3 x 3 squares");
  Require(first_marker_id >= 0, "screen board", "marker ids must be >= 0");
}

ScreenBoard MakeScreenBoard(const Screen& screen, const ScreenBoardOptions& o) {
  o.Check();
  ScreenBoard b;
  const int square = std::min(screen.width_px / (o.columns + 1),
                              screen.height_px / (o.rows + 1));
  Require(square >= 14, "screen board",
          "the screen is too small for " + std::to_string(o.columns) + " x " +
              std::to_string(o.rows) + " squares of at least 14 pixels");
  b.target.type = TargetType::kCharuco;
  b.target.columns = o.columns;
  b.target.rows = o.rows;
  b.target.spacing_mm = square;
  b.target.first_marker_id = o.first_marker_id;
  b.target.Check();
  b.origin_x_px = (screen.width_px - o.columns * square) / 2;
  b.origin_y_px = (screen.height_px - o.rows * square) / 2;
  return b;
}

Plane<uint8_t> DrawScreenBoard(const Screen& screen, const ScreenBoard& b) {
  const Plane<uint8_t> board = DrawTarget(b.target, 1.0);
  Plane<uint8_t> image(screen.width_px, screen.height_px, 255);
  for (int y = 0; y < board.height(); ++y)
    for (int x = 0; x < board.width(); ++x) {
      const int sx = b.origin_x_px + x, sy = b.origin_y_px + y;
      if (sx >= 0 && sy >= 0 && sx < screen.width_px && sy < screen.height_px)
        image(sx, sy) = board(x, y);
    }
  return image;
}

std::vector<Eigen::Vector3d> ScreenBoardPoints(const Screen& screen,
                                               const ScreenBoard& b) {
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3d& p : TargetPoints(b.target))
    points.emplace_back((p.x() + b.origin_x_px) * screen.pixel_pitch_mm.x(),
                        (p.y() + b.origin_y_px) * screen.pixel_pitch_mm.y(), 0);
  return points;
}

TargetOptions DefaultMirrorTarget() {
  TargetOptions t;
  t.type = TargetType::kCharuco;
  t.columns = 9;
  t.rows = 4;
  t.spacing_mm = 14;
  t.first_marker_id = 0;
  return t;
}

void MirrorCalibrationOptions::Check() const {
  if (mirror_target) {
    target.Check();
    Require(target.type == TargetType::kCharuco, "mirror target",
            "the board on the mirror must be ChArUco (its ids tell it from "
            "the screen's)");
  }
  Require(std::isfinite(mirror_offset_mm) && mirror_offset_mm >= 0,
          "--mirror-offset-mm", "must be >= 0");
  Require(min_screen_points >= 6, "screen calibration",
          "min screen points must be >= 6");
  solver.Check();
}

void CheckPhotoCount(std::size_t m, const MirrorCalibrationOptions& o) {
  Require(m >= 1, "screen calibration", "no photos given");
  Require(o.mirror_target || m >= 3, "screen calibration",
          "a bare mirror needs 3 or more photos with different tilts, got " +
              std::to_string(m) + " (or fix a ChArUco board to the mirror)");
}

std::vector<MirrorObservation> DetectMirrorBoards(
    const Camera& camera, const ScreenBoard& board,
    const std::vector<Plane<uint8_t>>& photos,
    const std::vector<fs::path>& names, const MirrorCalibrationOptions& o) {
  o.Check();
  MESO_CHECK(photos.size() == names.size());
  CheckPhotoCount(photos.size(), o);
  Require(
      !o.mirror_target ||
          board.target.first_marker_id >=
              o.target.first_marker_id + o.target.columns * o.target.rows / 2 ||
          o.target.first_marker_id >=
              board.target.first_marker_id +
                  board.target.columns * board.target.rows / 2,
      "screen calibration",
      "the screen's and the mirror's boards must use different marker ids");
  std::vector<MirrorObservation> obs(photos.size());
  for (std::size_t i = 0; i < photos.size(); ++i) {
    RequireCameraSize(camera, photos[i].width(), photos[i].height(),
                      names[i].string());
    DetectionOptions reflected;
    reflected.mirrored = true;
    reflected.min_points = o.min_screen_points;
    const std::optional<TargetDetection> s =
        DetectTarget(photos[i], board.target, reflected);
    Require(s.has_value(), names[i].string(),
            "the screen's board was not found in the mirror (fewer than " +
                std::to_string(o.min_screen_points) +
                " corners): show `mesoscan calibrate screen-pattern` full "
                "screen and turn the mirror until the camera sees most of it, "
                "sharp");
    obs[i].screen = *s;
    if (o.mirror_target) {
      obs[i].mirror = DetectTarget(photos[i], o.target, DetectionOptions());
      Require(obs[i].mirror.has_value(), names[i].string(),
              "the mirror's board was not found: it must be ChArUco " +
                  std::to_string(o.target.columns) + " x " +
                  std::to_string(o.target.rows) +
                  " squares, in view and sharp (or use --bare-mirror with 3 "
                  "or more photos)");
    }
  }
  return obs;
}

MirrorCalibration CalibrateScreenWithMirror(
    const Camera& camera, const Screen& screen, const ScreenBoard& board,
    const std::vector<Plane<uint8_t>>& photos,
    const std::vector<fs::path>& names, const MirrorCalibrationOptions& o) {
  return SolveScreenFromMirror(
      camera, screen, board,
      DetectMirrorBoards(camera, board, photos, names, o), names, o);
}

MirrorCalibration SolveScreenFromMirror(
    const Camera& camera, const Screen& screen, const ScreenBoard& board,
    const std::vector<MirrorObservation>& obs,
    const std::vector<fs::path>& names, const MirrorCalibrationOptions& o) {
  o.Check();
  MESO_CHECK(obs.size() == names.size());
  const std::size_t m = obs.size();
  CheckPhotoCount(m, o);
  const std::vector<Eigen::Vector3d> screen_pts =
      ScreenBoardPoints(screen, board);
  const std::vector<Eigen::Vector3d> mirror_pts =
      o.mirror_target ? TargetPoints(o.target) : std::vector<Eigen::Vector3d>();
  MirrorCalibration result;
  for (std::size_t i = 0; i < m; ++i) {
    MESO_CHECK(!o.mirror_target || obs[i].mirror.has_value());
    MirrorPhotoResult p;
    p.path = names[i];
    p.screen_points = static_cast<int>(obs[i].screen.index.size());
    p.mirror_points =
        obs[i].mirror ? static_cast<int>(obs[i].mirror->index.size()) : 0;
    result.photos.push_back(p);
  }
  std::vector<Eigen::Affine3d> virtual_screens;
  for (std::size_t i = 0; i < m; ++i)
    virtual_screens.push_back(VirtualScreen(camera, screen_pts, obs[i].screen));

  const Problem problem(camera, screen_pts, mirror_pts, obs, o);
  Unknowns start;
  if (o.mirror_target) {
    std::vector<Eigen::Isometry3d> singles;
    for (std::size_t i = 0; i < m; ++i) {
      std::vector<cv::Point3f> object;
      std::vector<cv::Point2f> image;
      ToCv(*obs[i].mirror, mirror_pts, &object, &image);
      const Eigen::Isometry3d camera_from_mirror =
          SolvePnP(camera, object, image, nullptr);
      start.camera_from_mirror.push_back(camera_from_mirror);
      // Eq. 2.15: T_CS = (T_CM M T_CM^-1) T_CS'.
      const Eigen::Affine3d h =
          ReflectionAcrossFramePlane(camera_from_mirror, o.mirror_offset_mm);
      singles.push_back(ProperPose(h * virtual_screens[i]));
    }
    // Each photo alone, refined on its own two boards.
    for (std::size_t i = 0; i < m; ++i) {
      const std::vector<MirrorObservation> one = {obs[i]};
      const Problem single(camera, screen_pts, mirror_pts, one, o);
      Unknowns u;
      u.camera_from_screen = singles[i];
      u.camera_from_mirror = {start.camera_from_mirror[i]};
      double rms = 0;
      result.photos[i].camera_from_screen =
          single.Refine(u, &rms).camera_from_screen;
    }
    start.camera_from_screen = MeanPose(singles);
  } else {
    start = BareMirrorStart(virtual_screens, screen_pts, names, o);
  }
  Unknowns solved = problem.Refine(start, &result.rms_px);
  if (o.mirror_target && m >= 3) {
    // Single photos are fragile (thesis 6.3.2); with three or more tilts the
    // bare-mirror solution is a second start, kept when it fits better.
    try {
      Unknowns other = start;
      other.camera_from_screen =
          BareMirrorStart(virtual_screens, screen_pts, names, o)
              .camera_from_screen;
      double rms = 0;
      const Unknowns refined = problem.Refine(other, &rms);
      if (rms < result.rms_px) {
        solved = refined;
        result.rms_px = rms;
      }
    } catch (const InputError&) {
      // Degenerate tilts for the bare solution: the board start stands.
    }
  }
  result.camera_from_screen = solved.camera_from_screen;
  for (std::size_t i = 0; i < m; ++i) {
    const MirrorPlane plane = problem.PlaneOf(solved, i);
    result.photos[i].mirror_normal = plane.n;
    result.photos[i].mirror_distance_mm = plane.d;
    result.photos[i].rms_px = problem.PhotoRms(solved, i);
  }
  auto widen = [&](const Eigen::Isometry3d& other) {
    result.spread_deg =
        std::max(result.spread_deg,
                 RotationDifferenceDeg(other, solved.camera_from_screen));
    result.spread_mm =
        std::max(result.spread_mm,
                 TranslationDifference(other, solved.camera_from_screen));
  };
  if (o.mirror_target) {
    for (const MirrorPhotoResult& p : result.photos)
      widen(*p.camera_from_screen);
  } else if (m >= 4) {
    for (std::size_t leave = 0; leave < m; ++leave) {
      std::vector<MirrorObservation> rest;
      std::vector<Eigen::Affine3d> rest_virtual;
      std::vector<fs::path> rest_names;
      for (std::size_t i = 0; i < m; ++i)
        if (i != leave) {
          rest.push_back(obs[i]);
          rest_virtual.push_back(virtual_screens[i]);
          rest_names.push_back(names[i]);
        }
      const Problem sub(camera, screen_pts, mirror_pts, rest, o);
      double rms = 0;
      widen(sub.Refine(BareMirrorStart(rest_virtual, screen_pts, rest_names, o),
                       &rms)
                .camera_from_screen);
    }
  }
  return result;
}

}  // namespace mesoscan
