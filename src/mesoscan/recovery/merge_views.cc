#include "mesoscan/recovery/merge_views.h"

#include <cmath>

#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/recovery/normals.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace fs = std::filesystem;

namespace {

// Throws InputError naming `view` when its camera is not the first view's.
void RequireSameCamera(const Setup& first, const Setup& other,
                       const std::string& view, double tol) {
  const Camera& a = first.camera;
  const Camera& b = other.camera;
  Require(a.width == b.width && a.height == b.height, view,
          "its camera is " + std::to_string(b.width) + "x" +
              std::to_string(b.height) + " but the first view's is " +
              std::to_string(a.width) + "x" + std::to_string(a.height));
  bool same = (a.K - b.K).norm() <= tol * a.K.norm();
  for (int i = 0; i < 5; ++i)
    same &= std::abs(a.distortion[i] - b.distortion[i]) <= tol;
  Require(same, view,
          "its camera's intrinsics differ from the first view's: the views "
          "must be taken with the same camera and lens setting");
}

bool SameSamplePlane(const Setup& a, const Setup& b, double tol) {
  const double scale = std::max(1.0, a.sample.point.norm());
  return (a.sample.point - b.sample.point).norm() <= tol * scale &&
         (a.sample.normal - b.sample.normal).norm() <= tol;
}

// Highlight level of a capture: (white - black) / full scale, per pixel.
Plane<float> LevelOf(const fs::path& capture) {
  const CaptureManifest m = ReadCaptureManifest(capture);
  if (m.white.empty()) return Plane<float>();
  const Plane<uint16_t> white = ReadIntensity(m.white);
  Plane<uint16_t> black;
  if (!m.black.empty()) black = ReadIntensity(m.black);
  Plane<float> level(white.width(), white.height());
  for (std::size_t i = 0; i < level.size(); ++i)
    level.data()[i] =
        (float(white.data()[i]) - (black.empty() ? 0.f : black.data()[i])) /
        65535.f;
  return level;
}

}  // namespace

ViewRegistration RegisterView(const Setup& first, const Setup& other,
                              const std::string& view, double tolerance) {
  ViewRegistration reg;
  if (SameSamplePlane(first, other, tolerance)) return reg;
  reg.identity = false;
  const Eigen::Matrix3d other_from_first =
      other.SampleFromCamera().transpose() * first.SampleFromCamera();
  reg.first_from_other = other_from_first.transpose().cast<float>();
  const int w = first.camera.width, h = first.camera.height;
  const SurfacePoints points(first);
  reg.source.assign(static_cast<std::size_t>(w) * h, -1);
  long overlap = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3f p = points(x, y);
      if (!p.allFinite()) continue;
      const Eigen::Vector3d q =
          other.sample.point +
          other_from_first * (p.cast<double>() - first.sample.point);
      if (q.z() <= 0) continue;
      const Eigen::Vector2d uv = other.camera.Project(q);
      const long u = std::lround(uv.x()), v = std::lround(uv.y());
      if (u < 0 || v < 0 || u >= w || v >= h) continue;
      reg.source[static_cast<std::size_t>(y) * w + x] =
          static_cast<int>(v * w + u);
      ++overlap;
    }
  Require(overlap > 0, view,
          "its sample plane puts none of the first view's sample in its "
          "image: the views must see the same sample");
  return reg;
}

void MergeOptions::Check() const {
  Require(tolerance >= 0 && std::isfinite(tolerance), "merge",
          "tolerance must be >= 0");
}

MergedViews MergeViews(const std::vector<View>& views,
                       const MergeOptions& options) {
  options.Check();
  Require(views.size() >= 2, "merge", "needs two or more views");
  const Recovery& first = views[0].recovery;
  const int w = first.normals.width(), h = first.normals.height();
  std::vector<ViewRegistration> regs;
  for (const View& v : views) {
    RequireSameCamera(first.setup, v.recovery.setup, v.name, options.tolerance);
    MESO_CHECK(v.recovery.normals.width() == w &&
               v.recovery.normals.height() == h);
    MESO_CHECK(v.level.empty() ||
               (v.level.width() == w && v.level.height() == h));
    regs.push_back(
        RegisterView(first.setup, v.recovery.setup, v.name, options.tolerance));
  }
  MergedViews out;
  out.count.assign(views.size(), 0);
  out.won.assign(views.size(), 0);
  out.view = Plane<uint8_t>(w, h, 0);
  Recovery& m = out.merged;
  m.setup = first.setup;
  m.model = first.model;
  m.method = first.method;
  m.normals = NormalMap(w, h, Eigen::Vector3f::Constant(NAN));
  m.confidence = Plane<float>(w, h, 0.f);
  m.screen_points = ScreenPointMap(w, h);
  bool gloss = false;
  for (const View& v : views) gloss |= !v.recovery.gloss.empty();
  if (gloss) m.gloss = Plane<float>(w, h, NAN);
  // Each merged normal keeps the error estimate of the view it came from.
  bool errors = false;
  for (const View& v : views) errors |= !v.recovery.errors.within.empty();
  if (errors) {
    m.errors.rms_deg = Plane<float>(w, h, NAN);
    m.errors.within = Plane<float>(w, h, 0.f);
  }
  for (std::size_t i = 0; i < m.normals.size(); ++i) {
    int best = -1;
    long best_j = -1;
    float best_score = -1;
    for (std::size_t k = 0; k < views.size(); ++k) {
      const Recovery& r = views[k].recovery;
      const long j =
          regs[k].identity ? static_cast<long>(i) : regs[k].source[i];
      if (j < 0 || !HasNormal(r.normals.data()[j])) continue;
      ++out.count[k];
      const float confidence =
          r.confidence.empty() ? 1.f : r.confidence.data()[j];
      const float level =
          views[k].level.empty() ? 1.f : views[k].level.data()[j];
      const float score = confidence * level;
      if (score > best_score) {
        best_score = score;
        best = static_cast<int>(k);
        best_j = j;
      }
    }
    if (best < 0) continue;
    const Recovery& r = views[best].recovery;
    const long j = best_j;
    ++out.won[best];
    ++out.merged_count;
    out.view.data()[i] = static_cast<uint8_t>(best + 1);
    m.normals.data()[i] = regs[best].identity
                              ? r.normals.data()[j]
                              : Eigen::Vector3f(regs[best].first_from_other *
                                                r.normals.data()[j]);
    m.confidence.data()[i] =
        r.confidence.empty() ? 1.f : r.confidence.data()[j];
    if (!r.screen_points.point.empty()) {
      m.screen_points.point.data()[i] = r.screen_points.point.data()[j];
      m.screen_points.screen.data()[i] = r.screen_points.screen.data()[j];
    }
    if (gloss && !r.gloss.empty()) m.gloss.data()[i] = r.gloss.data()[j];
    if (errors && !r.errors.within.empty()) {
      m.errors.rms_deg.data()[i] = r.errors.rms_deg.data()[j];
      m.errors.within.data()[i] = r.errors.within.data()[j];
    }
  }
  return out;
}

MergedViews MergeCaptures(const std::vector<fs::path>& captures,
                          const RecoverOptions& recover,
                          const MergeOptions& options) {
  options.Check();
  recover.Check();
  Require(captures.size() >= 2, "merge", "needs two or more captures");
  Require(captures.size() <= 254, "merge", "at most 254 views");
  std::vector<View> views;
  for (const fs::path& c : captures) {
    View v;
    v.name = c.string();
    v.recovery = RecoverCapture(c, recover);
    v.level = LevelOf(c);
    if (!views.empty())
      RequireSameCamera(views[0].recovery.setup, v.recovery.setup, v.name,
                        options.tolerance);
    views.push_back(std::move(v));
  }
  return MergeViews(views, options);
}

void WriteMergedViews(const fs::path& out_dir, const MergedViews& merged) {
  WriteFolderAtomically(out_dir, [&](const fs::path& stage) {
    WriteRecoveryFiles(stage, merged.merged);
    WriteGray8(stage / "view.png", merged.view);
  });
}

}  // namespace mesoscan
